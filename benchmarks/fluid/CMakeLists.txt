# Fluid assembly throughput (prints figures; not registered as a test).
add_executable(assembly_bench assembly_bench.cpp)
target_link_libraries(assembly_bench PRIVATE fibreperm_fvm)
