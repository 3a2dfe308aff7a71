#pragma once
// HDF5's automatic error printing (the stack trace it writes to stderr on a failed
// call) off while an object of this class lives: the caller reports the failure itself.
// The handler in place at construction is saved and put back by the destructor or, if
// earlier, by restore(). Not thread-safe (HDF5's default error stack is global).
// The header needs no hdf5.h: the saved handler is kept as an untyped function pointer.

namespace sys {

class Hdf5ErrorsOff {
public:
  Hdf5ErrorsOff();
  ~Hdf5ErrorsOff() { restore(); }
  Hdf5ErrorsOff(const Hdf5ErrorsOff &) = delete;
  Hdf5ErrorsOff &operator=(const Hdf5ErrorsOff &) = delete;
  // Puts the saved handler back; idempotent.
  void restore();

private:
  void (*func_)() = nullptr; // H5E_auto2_t
  void *data_ = nullptr;
  bool off_ = false;
};

} // namespace sys
