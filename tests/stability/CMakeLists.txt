# Hard cases that stay stable (issue 5; docs/stability.md): application runs through mpirun.
foreach(group flow dem bending)
  add_test(NAME stability_${group} COMMAND ${FIBREPERM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/stability.py ${group})
  set_tests_properties(stability_${group} PROPERTIES TIMEOUT 600 LABELS "stability" PROCESSORS 2
    ENVIRONMENT "${FIBREPERM_TEST_ENV}")
endforeach()
