# DEM throughput benchmark (prints figures; not registered as a test).
add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE fibreperm_dem)
target_compile_definitions(dem_bench PRIVATE FIBREPERM_BUILT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
