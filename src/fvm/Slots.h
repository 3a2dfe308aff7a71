#pragma once
// The unknowns of a cell on the staggered DMDA, interleaved [u v w p] (dof 4): the
// velocities of the faces at the cell's low x, y and z sides, and its pressure. Every
// index into a state vector, a matrix row or column of the fluid goes through these.
#include <petscsys.h>

namespace fvm {

enum Slot : int { kSlotU = 0, kSlotV = 1, kSlotW = 2, kSlotP = 3 };
constexpr PetscInt kSlots = 4; // unknowns per cell

// The index of slot s (a velocity component 0-2, or kSlotP) of cell `cell`.
constexpr PetscInt slotIndex(PetscInt cell, int s) { return cell * kSlots + s; }
// The cell and the slot of an index (a rank's range starts at a cell).
constexpr PetscInt cellOf(PetscInt index) { return index / kSlots; }
constexpr int slotOf(PetscInt index) { return (int)(index % kSlots); }
constexpr bool isPressure(PetscInt index) { return slotOf(index) == kSlotP; }

} // namespace fvm
