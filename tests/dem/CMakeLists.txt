# DEM verification tests (label dem). Each is a small MPI program asserting numbers.
function(dem_test name src)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fibreperm_dem)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

dem_test(test_dem_impact test_impact.cpp)
fibreperm_add_mpi_test(NAME dem_impact COMMAND test_dem_impact RANKS 1 LABELS dem TIMEOUT 120)
