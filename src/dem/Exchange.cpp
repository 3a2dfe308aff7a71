#include "dem/Exchange.h"
#include "dem/Check.h"
#include <algorithm>
#include <stdexcept>

namespace dem {

namespace {
constexpr int kTagSparse = 7001, kTagCount = 7100, kTagStatic = 7200, kTagDynamic = 7300;
int offIdx(const mesh::Int3 &o) { return (o[0] + 1) + 3 * (o[1] + 1) + 9 * (o[2] + 1); }
} // namespace

std::vector<std::pair<int, std::vector<char>>> Exchange::sparse(std::map<int, std::vector<char>> &out) const {
  MPI_Comm comm = dec_.comm();
  const int me = dec_.rank();
  std::vector<std::pair<int, std::vector<char>>> in;
  std::vector<MPI_Request> reqs;
  for (auto &kv : out) {
    if (kv.first == me) { in.emplace_back(me, std::move(kv.second)); continue; }
    reqs.emplace_back();
    DEM_CHECK(MPI_Issend(kv.second.data(), (int)kv.second.size(), MPI_BYTE, kv.first, kTagSparse, comm, &reqs.back()));
  }
  MPI_Request barrier = MPI_REQUEST_NULL;
  bool inBarrier = false;
  for (;;) {
    int flag = 0;
    MPI_Status st;
    DEM_CHECK(MPI_Iprobe(MPI_ANY_SOURCE, kTagSparse, comm, &flag, &st));
    if (flag) {
      int count = 0;
      DEM_CHECK(MPI_Get_count(&st, MPI_BYTE, &count));
      std::vector<char> buf(count);
      DEM_CHECK(MPI_Recv(buf.data(), count, MPI_BYTE, st.MPI_SOURCE, kTagSparse, comm, MPI_STATUS_IGNORE));
      in.emplace_back(st.MPI_SOURCE, std::move(buf));
    }
    if (!inBarrier) {
      int done = 0;
      DEM_CHECK(MPI_Testall((int)reqs.size(), reqs.data(), &done, MPI_STATUSES_IGNORE));
      if (done) { DEM_CHECK(MPI_Ibarrier(comm, &barrier)); inBarrier = true; }
    } else {
      int done = 0;
      DEM_CHECK(MPI_Test(&barrier, &done, MPI_STATUS_IGNORE));
      if (done) break;
    }
  }
  std::stable_sort(in.begin(), in.end(), [](const auto &x, const auto &y) { return x.first < y.first; });
  return in;
}

int Exchange::linkOf(int idx) const {
  for (size_t l = 0; l < links_.size(); ++l)
    if (links_[l].idx == idx) return (int)l;
  return -1;
}

void Exchange::buildHalo(Particles &P, double h) {
  P.clearGhosts();
  links_.clear();
  for (int i = 0; i < P.nlocal; ++i) { P.xbin[i] = P.x[i]; P.origin[i] = -1; }
  if (h <= 0) return;
  const mesh::Box box = dec_.ownedBox();
  const auto &pr = dec_.procs();
  const auto &co = dec_.coord();
  for (int oz = -1; oz <= 1; ++oz)
    for (int oy = -1; oy <= 1; ++oy)
      for (int ox = -1; ox <= 1; ++ox) {
        const mesh::Int3 o{ox, oy, oz};
        if (ox == 0 && oy == 0 && oz == 0) continue;
        const int nb = dec_.neighbour(o);
        if (nb < 0) continue;
        Link L;
        L.idx = offIdx(o);
        L.rank = nb;
        L.off = o;
        for (int d = 0; d < 3; ++d) {
          const int c = co[d] + o[d];
          L.shift[d] = c < 0 ? -dec_.length()[d] : (c >= pr[d] ? dec_.length()[d] : 0.0);
        }
        for (int i = 0; i < P.nlocal; ++i) {
          bool in = true;
          for (int d = 0; d < 3 && in; ++d) {
            if (o[d] < 0) in = P.x[i][d] < box.lo[d] + h;
            else if (o[d] > 0) in = P.x[i][d] >= box.hi[d] - h;
          }
          if (in) L.send.push_back(i);
        }
        links_.push_back(std::move(L));
      }
  exchange(P, P.ghostDoubles(true), true);
}

void Exchange::forward(Particles &P) {
  if (!links_.empty()) exchange(P, P.ghostDoubles(false), false);
}

long Exchange::ghostsSent() const {
  long s = 0;
  for (const auto &L : links_) s += (long)L.send.size();
  return s;
}

// One exchange over all links. With statics the counts are exchanged first and
// the ghost arrays (re)allocated; otherwise the pattern of the last rebuild is reused.
void Exchange::exchange(Particles &P, int width, bool statics) {
  MPI_Comm comm = dec_.comm();
  const int me = dec_.rank();
  const int nl = (int)links_.size();
  // Receive on link l from links_[l].rank what it sent toward the opposite offset.
  auto oppositeIdx = [](int idx) { return 26 - idx; };
  if (statics) {
    std::vector<int> counts(nl, 0);
    std::vector<MPI_Request> reqs;
    reqs.reserve(2 * nl);
    std::vector<int> sendCounts(nl);
    for (int l = 0; l < nl; ++l) sendCounts[l] = (int)links_[l].send.size();
    for (int l = 0; l < nl; ++l) {
      if (links_[l].rank == me) {
        counts[l] = sendCounts[linkOf(oppositeIdx(links_[l].idx))];
        continue;
      }
      reqs.emplace_back();
      DEM_CHECK(MPI_Irecv(&counts[l], 1, MPI_INT, links_[l].rank, kTagCount + oppositeIdx(links_[l].idx), comm, &reqs.back()));
    }
    for (int l = 0; l < nl; ++l) {
      if (links_[l].rank == me) continue;
      reqs.emplace_back();
      DEM_CHECK(MPI_Isend(&sendCounts[l], 1, MPI_INT, links_[l].rank, kTagCount + links_[l].idx, comm, &reqs.back()));
    }
    DEM_CHECK(MPI_Waitall((int)reqs.size(), reqs.data(), MPI_STATUSES_IGNORE));
    int ng = 0;
    for (int l = 0; l < nl; ++l) { links_[l].recvStart = P.nlocal + ng; links_[l].recvCount = counts[l]; ng += counts[l]; }
    P.resizeGhosts(ng);
  }
  // Pack.
  soff_.assign(nl + 1, 0);
  roff_.assign(nl + 1, 0);
  for (int l = 0; l < nl; ++l) {
    soff_[l + 1] = soff_[l] + links_[l].send.size() * width;
    roff_[l + 1] = roff_[l] + (size_t)links_[l].recvCount * width;
  }
  sbuf_.resize(soff_[nl]);
  rbuf_.resize(roff_[nl]);
  for (int l = 0; l < nl; ++l) P.packGhosts(links_[l].send, sbuf_.data() + soff_[l], statics);
  std::vector<MPI_Request> reqs;
  reqs.reserve(2 * nl);
  const int tag = statics ? kTagStatic : kTagDynamic;
  for (int l = 0; l < nl; ++l) {
    if (links_[l].rank == me || links_[l].recvCount == 0) continue;
    reqs.emplace_back();
    DEM_CHECK(MPI_Irecv(rbuf_.data() + roff_[l], links_[l].recvCount * width, MPI_DOUBLE, links_[l].rank,
              tag + oppositeIdx(links_[l].idx), comm, &reqs.back()));
  }
  for (int l = 0; l < nl; ++l) {
    if (links_[l].rank == me || links_[l].send.empty()) continue;
    reqs.emplace_back();
    DEM_CHECK(MPI_Isend(sbuf_.data() + soff_[l], (int)links_[l].send.size() * width, MPI_DOUBLE, links_[l].rank,
              tag + links_[l].idx, comm, &reqs.back()));
  }
  // Self-images: copy directly from the opposite link's send buffer.
  for (int l = 0; l < nl; ++l) {
    if (links_[l].rank != me) continue;
    const int src = linkOf(oppositeIdx(links_[l].idx));
    std::copy(sbuf_.begin() + soff_[src], sbuf_.begin() + soff_[src + 1], rbuf_.begin() + roff_[l]);
  }
  DEM_CHECK(MPI_Waitall((int)reqs.size(), reqs.data(), MPI_STATUSES_IGNORE));
  for (int l = 0; l < nl; ++l) {
    const Link &L = links_[l];
    P.unpackGhosts(L.recvStart, L.recvCount, rbuf_.data() + roff_[l], statics);
    if (!statics) continue;
    for (int k = 0; k < L.recvCount; ++k) {
      const int g = L.recvStart + k;
      P.xbin[g] = P.x[g] + L.shift;
      P.origin[g] = L.rank == me ? links_[linkOf(oppositeIdx(L.idx))].send[k] : -1;
    }
  }
}

} // namespace dem
