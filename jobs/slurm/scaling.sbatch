#!/bin/bash
# Strong and weak scaling of the permeability and bending scenes, and the load-balance
# comparison (-balance none vs particles), inside one SLURM allocation.
# Runs:   jobs/scaling_study.py with srun as the launcher, every rank count in $RANKS as a timing
#         (default 1,2,4,...,$SLURM_NTASKS), the scenes in $SCENES (default permeability,bending);
#         each run is fibreperm with -log_view (see the script). The balance study runs at 3 and 4
#         ranks, capped to $SLURM_NTASKS (2 in a 2-task allocation), and is skipped with 1 task.
# Writes: output/scaling-$SLURM_JOB_ID.csv (one row per run: ranks, wall time, speed-up,
#         efficiency, stage shares, messages and bytes per rank per step, particles per rank),
#         ...._balance.csv, ...._tables.md (markdown tables), ....png (needs python3-matplotlib);
#         nothing (no output/ either) if the study fails. Its temporary files are removed.
# FIBREPERM_SRUN_MPI: srun's --mpi plugin, default pmix (Debian's Open MPI supports only PMIx:
#         --mpi=pmi2 and --mpi=none die in MPI_Init); set it to what your MPI and cluster use.
# srun --kill-on-bad-exit=1: a rank that fails ends the step (as mpirun does), instead of the
#         others waiting in a collective until the time limit.
# Submit from the repository root:  sbatch --ntasks=64 jobs/slurm/scaling.sbatch
#   RANKS=1,2 SCENES=permeability sbatch --ntasks=2 jobs/slurm/scaling.sbatch   (a short one)
#SBATCH --job-name=fibreperm-scaling
#SBATCH --ntasks=16
#SBATCH --time=02:00:00
#SBATCH --exclusive
#SBATCH --output=scaling-%j.out
set -euo pipefail
if [ -z "${RANKS:-}" ]; then
  RANKS=1; p=2
  while [ "$p" -le "$SLURM_NTASKS" ]; do RANKS="$RANKS,$p"; p=$((p * 2)); done
fi
python3 jobs/scaling_study.py --exe build/fibreperm \
  --mpirun "srun --exclusive --kill-on-bad-exit=1 --mpi=${FIBREPERM_SRUN_MPI:-pmix}" \
  --timing-ranks "$RANKS" --check-ranks "" --scenes "${SCENES:-permeability,bending}" \
  --lock "/tmp/fibreperm-timing-$SLURM_JOB_ID.lock" --out "output/scaling-$SLURM_JOB_ID"
