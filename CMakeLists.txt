cmake_minimum_required(VERSION 3.18)
project(fibreperm VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -march=x86-64-v2 -DNDEBUG")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
pkg_check_modules(HDF5MPI REQUIRED IMPORTED_TARGET hdf5-openmpi)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# One interface target that every fibreperm library links: PETSc + MPI + Eigen.
add_library(fibreperm_deps INTERFACE)
target_link_libraries(fibreperm_deps INTERFACE PkgConfig::PETSC PkgConfig::HDF5MPI MPI::MPI_CXX Eigen3::Eigen)
# Build tree: src/; installed: include/fibreperm (cmake/FibrepermInstall.cmake). The
# warnings are the project's own, not passed on to a project using the installed package.
target_include_directories(fibreperm_deps INTERFACE $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/src>)
target_compile_options(fibreperm_deps INTERFACE $<BUILD_INTERFACE:-Wall -Wextra -Wno-unused-parameter>)

include(cmake/FibrepermTesting.cmake)

# Dependencies run one way: sys <- mesh <- fvm, mesh <- dem, (fvm, dem) <- couple, (fvm, dem) <- io,
# (couple, io) <- app.
add_subdirectory(src/sys)
add_subdirectory(src/mesh)
add_subdirectory(src/fvm)
add_subdirectory(src/dem)
if(EXISTS ${CMAKE_SOURCE_DIR}/src/couple/CMakeLists.txt)
  add_subdirectory(src/couple)
endif()
add_subdirectory(src/io)
add_subdirectory(src/app)

enable_testing()
add_subdirectory(tests)
add_subdirectory(benchmarks)

# cmake --install: the executable, inputs, docs, the libraries and headers, and the
# CMake package fibreperm (find_package(fibreperm), targets fibreperm::mesh ... ::io).
include(cmake/FibrepermInstall.cmake)
