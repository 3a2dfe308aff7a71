#pragma once
// The spatial decomposition shared by the fluid (DMDA) and the particles.
// It knows nothing about physics: a global box [0,L]^3, which directions are
// periodic, and where the rank boundaries ("cuts") lie. Rank numbering follows
// PETSc's DMDA: rank = cx + px*(cy + py*cz).
#include <mpi.h>
#include <petscdmda.h>
#include <array>
#include <vector>

namespace mesh {

using Vec3 = std::array<double, 3>;
using Int3 = std::array<int, 3>;

struct Box {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  bool contains(const double x[3]) const {
    for (int d = 0; d < 3; ++d)
      if (x[d] < lo[d] || x[d] >= hi[d]) return false;
    return true;
  }
};

class Decomposition {
public:
  Decomposition() = default;

  // From cell counts per direction and the number of cells each rank owns
  // (ownership[d] has procs[d] entries summing to cells[d]).
  static Decomposition fromOwnership(MPI_Comm comm, const Vec3 &length, const std::array<bool, 3> &periodic,
                                     const Int3 &cells, const std::array<std::vector<PetscInt>, 3> &ownership);
  // From an existing DMDA (the fluid's), so particles follow the fluid's ranges.
  // `comm` is the caller's communicator (the DMDA's own dies with the DMDA).
  static Decomposition fromDMDA(MPI_Comm comm, DM da, const Vec3 &length, const std::array<bool, 3> &periodic);
  // Without a fluid: split `cells` per direction as PETSc's DMDA would for this
  // communicator (procs[d] <= 0 lets PETSc choose, as -da_processors_* does).
  static Decomposition balanced(MPI_Comm comm, const Vec3 &length, const std::array<bool, 3> &periodic,
                                const Int3 &cells, Int3 procs = {PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE});

  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  const Vec3 &length() const { return length_; }
  bool periodic(int d) const { return periodic_[d]; }
  const Int3 &procs() const { return procs_; }
  const Int3 &coord() const { return coord_; }
  // procs[d]+1 increasing positions, cuts(d).front()==0, cuts(d).back()==length[d].
  const std::vector<double> &cuts(int d) const { return cuts_[d]; }
  const Int3 &cells() const { return cells_; }

  int rankOf(const Int3 &c) const { return c[0] + procs_[0] * (c[1] + procs_[1] * c[2]); }
  Int3 coordOf(int rank) const;
  // Wraps x into the box along periodic directions (in place).
  void wrap(double x[3]) const;
  // Owner rank of a point (after periodic wrap); points outside a non-periodic
  // side are clamped to the nearest rank (callers check containment themselves).
  int ownerOf(const double x[3]) const;
  Box ownedBox() const { return boxOf(coord_); }
  Box boxOf(const Int3 &c) const;
  // Neighbour rank at offset (-1,0,1)^3 from this rank, or -1 if none
  // (non-periodic side). With one rank in a periodic direction the neighbour is self.
  int neighbour(const Int3 &offset) const;

private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  Vec3 length_{1, 1, 1};
  std::array<bool, 3> periodic_{false, false, false};
  Int3 procs_{1, 1, 1}, coord_{0, 0, 0}, cells_{1, 1, 1};
  std::array<std::vector<double>, 3> cuts_;
};

} // namespace mesh
