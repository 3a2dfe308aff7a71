#!/bin/bash
# Strong and weak scaling of the permeability and bending scenes, and the load-balance
# comparison (-balance none vs particles), inside one SLURM allocation.
# Runs:   jobs/scaling_study.py with srun as the launcher, every rank count in $RANKS as a timing
#         (default 1,2,4,...,$SLURM_NTASKS); each run is fibreperm with -log_view (see the script).
# Writes: output/scaling-$SLURM_JOB_ID.csv (one row per run: ranks, wall time, speed-up,
#         efficiency, stage shares, messages and bytes per rank per step, particles per rank),
#         ...._balance.csv, ...._tables.md (markdown tables), ....png (needs python3-matplotlib).
# Submit:  sbatch --ntasks=64 jobs/slurm/scaling.sbatch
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
mkdir -p output
python3 jobs/scaling_study.py --exe build/fibreperm --mpirun "srun --exclusive" --timing-ranks "$RANKS" \
  --check-ranks "" --lock "/tmp/fibreperm-timing-$SLURM_JOB_ID.lock" --out "output/scaling-$SLURM_JOB_ID"
