# The installed package (issue 22): cmake --install into a prefix under the build
# directory, then a project outside the tree finds it (find_package(fibreperm)),
# builds against fibreperm::couple and runs. Needs the build done (ctest after it).
add_test(NAME install_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_package.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
          ${CMAKE_COMMAND} ${FIBREPERM_MPIEXEC} ${CMAKE_CXX_COMPILER} "${CMAKE_GENERATOR}")
set_tests_properties(install_package PROPERTIES TIMEOUT 300 LABELS "install" PROCESSORS 2
  ENVIRONMENT "${FIBREPERM_TEST_ENV}")
