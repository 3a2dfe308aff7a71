# Coupling: void fraction, interpolation, fluid-particle forces, exchange deposition.
add_library(fibreperm_couple SphereBox.cpp Footprint.cpp GhostDeposit.cpp VoidFraction.cpp Interpolation.cpp
  FluidForces.cpp Exchange.cpp)
target_link_libraries(fibreperm_couple PUBLIC fibreperm_fvm fibreperm_dem)
