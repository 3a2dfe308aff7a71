# The cluster job scripts (jobs/slurm/) under a real one-node Slurm started by the test itself
# (issue 22). Needs root and Debian's slurmctld slurmd slurm-client munge, which
# scripts/fibreperm.sh test installs; without them it fails and says so. FIBREPERM_SKIP_SLURM=1
# skips it (exit 77). About 20 s here; the jobs run 2 ranks.
add_test(NAME jobs_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster.sh)
set_tests_properties(jobs_slurm PROPERTIES TIMEOUT 300 LABELS "slurm;jobs;np2" PROCESSORS 2
  SKIP_RETURN_CODE 77 ENVIRONMENT "${FIBREPERM_TEST_ENV}")
