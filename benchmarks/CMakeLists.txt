if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dem/CMakeLists.txt)
  add_subdirectory(dem)
endif()
# Fluid assembly throughput (prints figures; not registered as a test).
add_executable(assembly_bench fluid/assembly_bench.cpp)
target_link_libraries(assembly_bench PRIVATE fibreperm_fvm)
