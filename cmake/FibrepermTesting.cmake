# fibreperm_add_mpi_test(NAME <name> COMMAND <target-or-exe> [ARGS ...] RANKS 1 2 3 [LABELS ...] [TIMEOUT s])
# Registers one ctest per rank count, named <name>_np<r>. Open MPI as root and
# oversubscription are handled here so every MPI test runs the same way in CI.
# OMPI_MCA_pml=ob1: the tests run on one node, and Open MPI's default probing of the
# UCX and MTL network layers, which it then does not use here, costs 0.2 s per launch
# (MPI_Init 0.26 -> 0.06 s on this machine).
set(FIBREPERM_MPIEXEC ${MPIEXEC_EXECUTABLE})
# The environment of every test, MPI or script (ENVIRONMENT "${FIBREPERM_TEST_ENV}").
# odls_base_sigkill_timeout=0: a job whose rank exited non-zero ends at once (mpirun
# otherwise waits 1 s before its SIGKILL, and the refusal tests run about 200 such jobs).
# The Python the tests and job scripts run: the first python3 that imports numpy, h5py and
# matplotlib, from PATH and then Debian's own (/usr/bin/python3, the one apt's python3-numpy,
# python3-h5py and python3-matplotlib install into), since a PATH may put a pyenv or venv
# python3 without them first. Tests see it as `python3` first on their PATH, so the scripts
# they start (job scripts under Slurm too) run it as well.
find_program(FIBREPERM_PATH_PYTHON NAMES python3)
set(FIBREPERM_PYTHON "")
foreach(candidate ${FIBREPERM_PATH_PYTHON} /usr/bin/python3)
  if(NOT FIBREPERM_PYTHON AND EXISTS "${candidate}")
    execute_process(COMMAND "${candidate}" -c "import numpy, h5py, matplotlib"
      RESULT_VARIABLE has_modules OUTPUT_QUIET ERROR_QUIET)
    if(has_modules EQUAL 0)
      set(FIBREPERM_PYTHON "${candidate}")
    endif()
  endif()
endforeach()
if(NOT FIBREPERM_PYTHON)
  message(WARNING "no python3 imports numpy, h5py and matplotlib (Debian: apt-get install "
    "python3-numpy python3-h5py python3-matplotlib); the Python tests will fail")
  set(FIBREPERM_PYTHON python3)
else()
  message(STATUS "tests run Python ${FIBREPERM_PYTHON}")
endif()
set(FIBREPERM_TEST_BIN ${CMAKE_BINARY_DIR}/test-bin)
file(MAKE_DIRECTORY ${FIBREPERM_TEST_BIN})
if(IS_ABSOLUTE "${FIBREPERM_PYTHON}")
  file(CREATE_LINK "${FIBREPERM_PYTHON}" ${FIBREPERM_TEST_BIN}/python3 SYMBOLIC)
endif()
set(FIBREPERM_TEST_ENV "PATH=${FIBREPERM_TEST_BIN}:$ENV{PATH};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_pml=ob1;OMPI_MCA_odls_base_sigkill_timeout=0;FIBREPERM_SOURCE_DIR=${CMAKE_SOURCE_DIR};FIBREPERM_EXE=${CMAKE_BINARY_DIR}/fibreperm")
if(NOT FIBREPERM_MPIEXEC)
  set(FIBREPERM_MPIEXEC mpirun)
endif()
function(fibreperm_add_mpi_test)
  cmake_parse_arguments(T "" "NAME;COMMAND;TIMEOUT" "ARGS;RANKS;LABELS" ${ARGN})
  if(NOT T_RANKS)
    set(T_RANKS 1)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(TARGET ${T_COMMAND})
    set(exe $<TARGET_FILE:${T_COMMAND}>)
  else()
    set(exe ${T_COMMAND})
  endif()
  foreach(r ${T_RANKS})
    set(tname ${T_NAME}_np${r})
    add_test(NAME ${tname}
             COMMAND ${FIBREPERM_MPIEXEC} --oversubscribe -n ${r} ${exe} ${T_ARGS}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(${tname} PROPERTIES
      TIMEOUT ${T_TIMEOUT}
      LABELS "${T_LABELS};np${r}"
      PROCESSORS ${r}
      ENVIRONMENT "${FIBREPERM_TEST_ENV}")
  endforeach()
endfunction()
