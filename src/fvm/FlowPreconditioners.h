#pragma once
// The flow solver's own preconditioners as PETSc PC types, registered by name
// (PCRegister), so -ksp_view names them and shows their inner solve:
//   brinkmanschur     the Brinkman (Cahouet-Chabard) Schur block (BrinkmanSchur), the
//                     field split's Schur-complement PC;
//   schurupperjacobi  the whole block preconditioner applied directly
//                     (SchurUpperJacobi), the outer KSP's PC.
// Each applies an operator the flow solver owns and hands over after PCSetType.
#include <petscpc.h>

namespace fvm {

class BrinkmanSchur;
class SchurUpperJacobi;

inline constexpr char PCBRINKMANSCHUR[] = "brinkmanschur";
inline constexpr char PCSCHURUPPERJACOBI[] = "schurupperjacobi";

// PCRegister both types; again after a new PetscInitialize, or twice, is harmless.
PetscErrorCode registerFlowPreconditioners();

// The operator a PC of that type applies (not owned: it must outlive the PC's use).
// Setting up or applying the PC without it is a PETSc error.
PetscErrorCode PCBrinkmanSchurSetOperator(PC pc, BrinkmanSchur *schur);
PetscErrorCode PCSchurUpperJacobiSetOperator(PC pc, SchurUpperJacobi *op);

} // namespace fvm
