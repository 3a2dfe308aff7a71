# Install rules and the CMake package (issue 22). Included last from the top
# CMakeLists.txt, after every target exists.
#
#   cmake --install build --prefix P
#     P/bin/fibreperm
#     P/share/fibreperm/input/*.opts           the scenes' options files
#     P/share/doc/fibreperm/                   docs/
#     P/lib/libfibreperm_{sys,mesh,fvm,dem,couple,io}.a
#     P/include/fibreperm/<module>/...         src/<module>/**/*.h (+ couple/DragClosureStyles.h)
#     P/lib/cmake/fibreperm/                   fibrepermConfig.cmake, ...ConfigVersion.cmake,
#                                              fibrepermTargets.cmake (fibreperm::sys ... ::io)
#
# A project using it: find_package(fibreperm REQUIRED) and link fibreperm::couple (or
# any other); the includes keep the source tree's form, #include "mesh/Grid.h".
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(FIBREPERM_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/fibreperm)
set(FIBREPERM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/fibreperm)
# The libraries a project can link, in dependency order (sys <- mesh <- fvm, dem <- couple, io).
set(FIBREPERM_LIBRARY_MODULES sys mesh fvm dem couple io)

# Installed, every library finds the headers under include/fibreperm (the build tree's
# src/ and the generated folder are BUILD_INTERFACE only).
target_include_directories(fibreperm_deps INTERFACE $<INSTALL_INTERFACE:${FIBREPERM_INSTALL_INCLUDEDIR}>)
# The headers are C++17; a project using the package gets that from the targets (the
# build's own flags do not change: CMAKE_CXX_STANDARD is 17 already).
target_compile_features(fibreperm_deps INTERFACE cxx_std_17)

# Static libraries that link each other PUBLIC must all be in the export set,
# fibreperm_deps (PETSc, HDF5, MPI, Eigen) included.
set(FIBREPERM_EXPORTED_TARGETS fibreperm_deps)
set_target_properties(fibreperm_deps PROPERTIES EXPORT_NAME deps)
foreach(module ${FIBREPERM_LIBRARY_MODULES})
  set_target_properties(fibreperm_${module} PROPERTIES EXPORT_NAME ${module})
  list(APPEND FIBREPERM_EXPORTED_TARGETS fibreperm_${module})
endforeach()
install(TARGETS ${FIBREPERM_EXPORTED_TARGETS} EXPORT fibrepermTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Public headers, by glob so a new header is installed without editing this file.
foreach(module ${FIBREPERM_LIBRARY_MODULES})
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${module}/*.h)
  foreach(h ${headers})
    file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR}/src ${h})
    get_filename_component(dir ${rel} DIRECTORY)
    install(FILES ${h} DESTINATION ${FIBREPERM_INSTALL_INCLUDEDIR}/${dir})
  endforeach()
endforeach()
# The closure registry's generated header (src/couple/CMakeLists.txt writes it).
install(FILES ${CMAKE_BINARY_DIR}/src/couple/generated/couple/DragClosureStyles.h
  DESTINATION ${FIBREPERM_INSTALL_INCLUDEDIR}/couple)

# The executable, the scenes' inputs, the documentation.
install(TARGETS fibreperm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/input/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fibreperm/input
  FILES_MATCHING PATTERN "*.opts")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The package: targets file (namespace fibreperm::), config (finds the dependencies
# itself) and version file.
install(EXPORT fibrepermTargets NAMESPACE fibreperm:: FILE fibrepermTargets.cmake
  DESTINATION ${FIBREPERM_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/fibrepermConfig.cmake.in
  ${CMAKE_BINARY_DIR}/cmake/fibrepermConfig.cmake
  INSTALL_DESTINATION ${FIBREPERM_INSTALL_CMAKEDIR}
  PATH_VARS FIBREPERM_INSTALL_INCLUDEDIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/fibrepermConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/fibrepermConfig.cmake ${CMAKE_BINARY_DIR}/cmake/fibrepermConfigVersion.cmake
  DESTINATION ${FIBREPERM_INSTALL_CMAKEDIR})
