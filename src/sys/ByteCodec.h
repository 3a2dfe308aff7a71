#pragma once
// Trivially copyable values packed into a byte buffer in the machine's own layout, and
// read back in the same order: the particle, contact and bond records that DEM sends
// between ranks and keeps in checkpoints. No padding, no byte-order conversion (the
// buffers never leave the machine's own format).
#include <cstring>
#include <vector>

namespace sys {

// Appends the bytes of v to b.
template <class T> void put(std::vector<char> &b, const T &v) {
  const size_t n = b.size();
  b.resize(n + sizeof(T));
  std::memcpy(b.data() + n, &v, sizeof(T));
}

// Reads a T at p and moves p past it.
template <class T> T get(const char *&p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  p += sizeof(T);
  return v;
}

} // namespace sys
