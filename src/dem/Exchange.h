#pragma once
// Particle communication on the shared Decomposition, plain MPI:
//  - sparse(): any-to-any byte messages for migration (a particle goes to its
//    owner whatever the distance). Non-blocking consensus (Hoefler's NBX:
//    Issend + Ibarrier), so no rank learns more than its own partners: no
//    size-P collectives, no global gather.
//  - buildHalo()/forward(): ghost halo from the 26 neighbours (a neighbour that
//    is this rank, with one rank in a periodic direction, gives self-images by
//    direct copy), then per-step refresh of ghost x, v, w in the same pattern.
#include "dem/Particles.h"
#include "mesh/Decomposition.h"
#include <map>
#include <vector>

namespace dem {

class Exchange {
public:
  explicit Exchange(const mesh::Decomposition &d) : dec_(d) {}
  // Returns (source rank, buffer) pairs ordered by source rank.
  std::vector<std::pair<int, std::vector<char>>> sparse(std::map<int, std::vector<char>> &out) const;
  // Rebuilds the ghosts of P for a halo of width h from its (owned-box) locals.
  void buildHalo(Particles &P, double h);
  void forward(Particles &P);
  long ghostsSent() const;

private:
  struct Link {
    int idx;       // offset index (ox+1) + 3(oy+1) + 9(oz+1)
    int rank;      // neighbour at that offset
    mesh::Int3 off;
    V3 shift;      // added to received raw positions for binning
    std::vector<int> send; // local indices sent toward this offset
    int recvStart = 0, recvCount = 0;
  };
  const mesh::Decomposition &dec_;
  std::vector<Link> links_;
  std::vector<double> sbuf_, rbuf_;
  std::vector<size_t> soff_, roff_;
  void exchange(Particles &P, int width, bool statics);
  int linkOf(int idx) const;
};

} // namespace dem
