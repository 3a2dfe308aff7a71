add_library(fibreperm_fvm Medium.cpp MatrixStorage.cpp Boundary.cpp StaggeredAssembler.cpp FlowSolver.cpp FlowDiagnostics.cpp BrinkmanSchur.cpp SchurUpperJacobi.cpp DarcyStart.cpp)
target_link_libraries(fibreperm_fvm PUBLIC fibreperm_mesh)
# The Picard driver (FlowPicard), the PC types brinkmanschur and schurupperjacobi
# (FlowPreconditioners) and hypre's tuned defaults (HypreDefaults).
target_sources(fibreperm_fvm PRIVATE FlowPicard.cpp FlowPreconditioners.cpp HypreDefaults.cpp)
