# Application tests: the executable as a user runs it.
foreach(np 1 2)
  add_test(NAME app_bad_input_np${np} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh ${np})
  set_tests_properties(app_bad_input_np${np} PROPERTIES TIMEOUT 300 LABELS "app;np${np}"
    ENVIRONMENT "${FIBREPERM_TEST_ENV}")
endforeach()
foreach(np 1 2)
  add_test(NAME app_dem_scenes_np${np} COMMAND ${FIBREPERM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scenes.py ${np})
  set_tests_properties(app_dem_scenes_np${np} PROPERTIES TIMEOUT 300 LABELS "app;np${np}"
    ENVIRONMENT "${FIBREPERM_TEST_ENV}")
endforeach()
add_test(NAME app_permeability COMMAND ${FIBREPERM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/permeability.py)
set_tests_properties(app_permeability PROPERTIES TIMEOUT 300 LABELS "app;couple;np3" PROCESSORS 2
  ENVIRONMENT "${FIBREPERM_TEST_ENV}")
foreach(np 1 2)
  add_test(NAME app_bending_np${np} COMMAND ${FIBREPERM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bending.py ${np})
  set_tests_properties(app_bending_np${np} PROPERTIES TIMEOUT 600 LABELS "app;np${np}"
    ENVIRONMENT "${FIBREPERM_TEST_ENV}")
endforeach()
# Load balance (issue 6): -balance particles gives the default's K; K on 1, 2, 4, 8 ranks.
add_test(NAME app_balance COMMAND ${FIBREPERM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/balance.py)
set_tests_properties(app_balance PROPERTIES TIMEOUT 600 LABELS "app;np8" PROCESSORS 2
  ENVIRONMENT "${FIBREPERM_TEST_ENV}")
add_test(NAME app_accuracy_presets COMMAND ${FIBREPERM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_presets.py)
set_tests_properties(app_accuracy_presets PROPERTIES TIMEOUT 300 LABELS "app;np2" PROCESSORS 2
  ENVIRONMENT "${FIBREPERM_TEST_ENV}")
# Checkpoint/restart (issue 6): resume on another rank count = uninterrupted run; SIGKILL
# while checkpointing; last good state after a failed step; damaged/incompatible refused.
add_test(NAME app_restart COMMAND ${FIBREPERM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/restart.py)
set_tests_properties(app_restart PROPERTIES TIMEOUT 900 LABELS "app;np3;restart" PROCESSORS 2
  ENVIRONMENT "${FIBREPERM_TEST_ENV}")
# The fields file, written by rank 0, against PETSc's own viewer and read back by VecLoad.
add_executable(test_fields_file test_fields_file.cpp)
target_link_libraries(test_fields_file PRIVATE fibreperm_app)
fibreperm_add_mpi_test(NAME app_fields_file COMMAND test_fields_file RANKS 1 2 3 LABELS app)
# A full disk on any output or checkpoint (issue 18): every rank stops, one error line.
add_test(NAME app_io_failure_np2 COMMAND ${FIBREPERM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/io_failure.py)
set_tests_properties(app_io_failure_np2 PROPERTIES TIMEOUT 600 LABELS "app;np2" PROCESSORS 2
  ENVIRONMENT "${FIBREPERM_TEST_ENV}")
# Outputs a user opens (issue 22): series, per-particle forces, bonds, the Python module.
add_test(NAME app_outputs COMMAND ${FIBREPERM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/outputs.py)
set_tests_properties(app_outputs PROPERTIES TIMEOUT 300 LABELS "app;np2" PROCESSORS 2
  ENVIRONMENT "${FIBREPERM_TEST_ENV}")
# ParaView opens the series (skipped where pvbatch is not installed).
add_test(NAME app_paraview_series COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paraview_series.sh)
set_tests_properties(app_paraview_series PROPERTIES TIMEOUT 300 LABELS "app;np2;paraview" PROCESSORS 2
  SKIP_RETURN_CODE 77 ENVIRONMENT "${FIBREPERM_TEST_ENV}")
# The contact model chosen by -contact_model, against a linear spring-dashpot wall impact.
add_executable(test_contact_model test_contact_model.cpp)
target_link_libraries(test_contact_model PRIVATE fibreperm_app)
fibreperm_add_mpi_test(NAME app_contact_model COMMAND test_contact_model RANKS 1 LABELS app)
