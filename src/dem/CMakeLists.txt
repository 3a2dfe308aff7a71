add_library(fibreperm_dem
  Particles.cpp BondStore.cpp ContactList.cpp Exchange.cpp TimeStep.cpp DemSystem.cpp FibreBuilder.cpp)
target_link_libraries(fibreperm_dem PUBLIC fibreperm_mesh)
