add_library(fibreperm_dem
  Particles.cpp BondStore.cpp ContactList.cpp Exchange.cpp TimeStep.cpp Walls.cpp Integrator.cpp
  DemSystem.cpp DemForces.cpp DemRebuild.cpp DemStateCodec.cpp DemDiagnostics.cpp FibreBuilder.cpp
  contacts/ContactModels.cpp)
target_link_libraries(fibreperm_dem PUBLIC fibreperm_mesh)
