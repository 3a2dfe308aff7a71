#!/bin/bash
# One fibreperm run under SLURM.
# Runs:   srun --mpi=$FIBREPERM_SRUN_MPI build/fibreperm -options_file input/$SCENE.opts [$EXTRA]
#         (SCENE default: permeability)
# Writes: output/$SCENE-$SLURM_JOB_ID/ : summary.json, history.csv, fields.h5 + fields.xmf
#         (particle scenes also particles.h5 + particles.xmf), log_view.txt (PETSc -log_view:
#         per-stage times and messages); stdout/stderr in fibreperm-<jobid>.out. A run
#         that fails before writing anything leaves no directory.
# FIBREPERM_SRUN_MPI: srun's --mpi plugin, default pmix (Debian's Open MPI supports only PMIx:
#         --mpi=pmi2 and --mpi=none die in MPI_Init); set it to what your MPI and cluster use.
# srun --kill-on-bad-exit=1: a rank that fails ends the step (as mpirun does), instead of the
#         others waiting in a collective until the time limit.
# Submit from the repository root after building (cmake -S . -B build && cmake --build build):
#   sbatch jobs/slurm/single.sbatch
#   SCENE=bending EXTRA="-end_time 0.02" sbatch --ntasks=16 jobs/slurm/single.sbatch
#SBATCH --job-name=fibreperm
#SBATCH --ntasks=4
#SBATCH --time=01:00:00
#SBATCH --output=fibreperm-%j.out
set -euo pipefail
SCENE=${SCENE:-permeability}
OUT=output/$SCENE-$SLURM_JOB_ID
# -log_view writes into OUT when the run ends, also after a failure, so OUT is made here; a run
# that fails before writing anything else leaves no directory (nor a lone log_view.txt) behind.
mkdir -p "$OUT"
drop_empty_output() {
  [ "$(ls -A "$OUT" 2>/dev/null)" != log_view.txt ] || rm -f "$OUT/log_view.txt"
  rmdir "$OUT" 2>/dev/null || true
}
trap drop_empty_output EXIT
# shellcheck disable=SC2086
srun --mpi="${FIBREPERM_SRUN_MPI:-pmix}" --kill-on-bad-exit=1 \
  build/fibreperm -options_file "input/$SCENE.opts" -output_dir "$OUT" -log_view ":$OUT/log_view.txt" ${EXTRA:-}
