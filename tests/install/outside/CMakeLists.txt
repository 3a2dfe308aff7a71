# A project outside fibreperm's tree that uses the installed package
# (tests/install/install_package.sh configures it with -DCMAKE_PREFIX_PATH=<prefix>).
cmake_minimum_required(VERSION 3.18)
project(fibreperm_outside LANGUAGES CXX)
# No CMAKE_CXX_STANDARD: the package's targets ask for C++17 themselves.

find_package(fibreperm REQUIRED)
message(STATUS "fibreperm ${fibreperm_VERSION} from ${fibreperm_DIR}")

# One translation unit that includes every installed header: a header that needs one
# that was not installed fails here.
file(GLOB_RECURSE installed_headers RELATIVE ${fibreperm_INCLUDE_DIR} ${fibreperm_INCLUDE_DIR}/*.h)
list(SORT installed_headers)
set(all_headers "// Generated: every header of the installed fibreperm package.\n")
foreach(h ${installed_headers})
  string(APPEND all_headers "#include \"${h}\"\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp CONTENT "${all_headers}")

add_executable(fibreperm_outside main.cpp ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp)
# couple brings fvm, dem, mesh and PETSc/HDF5/MPI/Eigen with it.
target_link_libraries(fibreperm_outside PRIVATE fibreperm::couple)
