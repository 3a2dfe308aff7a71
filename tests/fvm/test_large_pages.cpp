// PETSc's allocations through sys/LargePages (as fibreperm and the benchmarks run):
// zeroed blocks come from the zone untouched, freed ones are reused cleared, realloc
// keeps contents, pointers keep PETSc's alignment, blocks from outside the zone free
// as before; and vectors built and destroyed in a loop, as a coupled run does, come
// back zero and reuse freed blocks instead of carving new ones.
#include "../common/Checker.h"
#include "sys/LargePages.h"
#include <cstdint>
#include <cstring>
#include <petscvec.h>
#include <vector>

using testing_common::Checker;
using testing_common::say;

namespace {
bool allZero(const double *a, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (a[i] != 0.0) return false;
  return true;
}
} // namespace

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  sys::useLargePagesForPetsc();
  sys::useLargePagesForHeap(PETSC_COMM_WORLD);
  Checker ck;
  {
    const bool zone = sys::zeroedZoneReserved();
    say("zeroed zone %s\n", zone ? "reserved" : "not reserved (strict overcommit or no glibc): the heap serves all");
    const size_t n = 300000; // 2.4 MB: a zone block
    double *a = nullptr, *b = nullptr;
    PetscCalloc1(n, &a);
    ck.check(allZero(a, n), "a fresh zeroed block is zero (%g, %g)", 1, 1);
    ck.check(reinterpret_cast<std::uintptr_t>(a) % PETSC_MEMALIGN == 0, "aligned to PETSC_MEMALIGN (%g, %g)",
             (double)(reinterpret_cast<std::uintptr_t>(a) % 64), PETSC_MEMALIGN);
    const size_t carved = sys::zeroedZoneCarved();
    if (zone) ck.above("zone bytes carved after one zeroed block", (double)carved, (double)(n * sizeof(double)));
    for (size_t i = 0; i < n; ++i) a[i] = 1.0 + i;
    PetscFree(a);
    PetscCalloc1(n, &b); // the block just freed, dirty: must come back cleared
    ck.check(allZero(b, n), "a reused zeroed block is zero again (%g, %g)", 1, 1);
    if (zone) ck.equal("no new zone bytes for a reused block", (double)sys::zeroedZoneCarved(), (double)carved);
    for (size_t i = 0; i < n; ++i) b[i] = 2.0 * i;
    PetscRealloc(2 * n * sizeof(double), &b);
    bool kept = true;
    for (size_t i = 0; i < n; ++i) kept = kept && b[i] == 2.0 * i;
    ck.check(kept, "realloc of a zone block keeps its contents (%g, %g)", 1, 1);
    PetscFree(b);
    double *plain = nullptr; // not zeroed: the heap, freed through the same function
    PetscMalloc1(n, &plain);
    plain[0] = plain[n - 1] = 3.0;
    PetscRealloc(n / 2 * sizeof(double), &plain);
    ck.check(plain[0] == 3.0, "realloc of a heap block keeps its contents (%g, %g)", plain[0], 3.0);
    PetscFree(plain);
    // Vectors of two sizes, built and destroyed over and over: zero when new, and the zone
    // does not grow after the first round.
    size_t afterFirst = 0;
    bool zero = true;
    for (int round = 0; round < 20; ++round) {
      std::vector<Vec> v(6);
      for (size_t k = 0; k < v.size(); ++k) {
        VecCreateMPI(PETSC_COMM_WORLD, (k % 2 ? 150000 : 310000), PETSC_DETERMINE, &v[k]);
        PetscReal nrm;
        VecNorm(v[k], NORM_INFINITY, &nrm);
        zero = zero && nrm == 0.0;
        VecSet(v[k], 1.0 + round);
      }
      for (Vec &x : v) VecDestroy(&x);
      if (round == 0) afterFirst = sys::zeroedZoneCarved();
    }
    ck.check(zero, "every new vector is zero, 20 rounds of 6 (%g, %g)", 1, 1);
    if (zone) ck.equal("zone bytes carved after round 1 and after round 20", (double)sys::zeroedZoneCarved(), (double)afterFirst);
  }
  const int rc = ck.finish();
  PetscFinalize();
  return rc;
}
