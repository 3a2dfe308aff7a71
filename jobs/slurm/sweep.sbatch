#!/bin/bash
# Permeability sweep (seed Fig. 3) as a SLURM job array: one array task per porosity.
# Runs:   task i: srun --mpi=$FIBREPERM_SRUN_MPI build/fibreperm -options_file input/permeability.opts
#         -fibre_porosity N_i -fibre_sphere_spacing $SPACING (default 1) [$EXTRA],
#         N_i = 0.35, 0.40, ..., 0.90 (12 tasks).
# Writes: output/sweep-$SLURM_ARRAY_JOB_ID/n<N_i>/summary.json (+ history.csv, fields.h5/xmf,
#         particles.h5/xmf) per task; stdout/stderr in sweep-<jobid>_<task>.out. A task that fails
#         before writing anything leaves no n<N_i>/ directory.
# FIBREPERM_SRUN_MPI: srun's --mpi plugin, default pmix (Debian's Open MPI supports only PMIx:
#         --mpi=pmi2 and --mpi=none die in MPI_Init); set it to what your MPI and cluster use.
# srun --kill-on-bad-exit=1: a rank that fails ends the step (as mpirun does), instead of the
#         others waiting in a collective until the time limit.
# Submit from the repository root:  sbatch jobs/slurm/sweep.sbatch
# Table after all tasks (one row per porosity: n, K, K/d^2):
#   python3 -c "import json,glob; [print(s['porosity'], s['permeability_m2'], s['dimensionless_permeability'])
#     for s in sorted((json.load(open(f)) for f in glob.glob('output/sweep-JOBID/n*/summary.json')), key=lambda s: s['porosity'])]"
# (jobs/permeability_sweep.py does the same sweep in one job and also draws the figure.)
#SBATCH --job-name=fibreperm-sweep
#SBATCH --array=0-11
#SBATCH --ntasks=2
#SBATCH --time=00:30:00
#SBATCH --output=sweep-%A_%a.out
set -euo pipefail
POROSITIES=(0.35 0.4 0.45 0.5 0.55 0.6 0.65 0.7 0.75 0.8 0.85 0.9)
N=${POROSITIES[$SLURM_ARRAY_TASK_ID]}
OUT=output/sweep-$SLURM_ARRAY_JOB_ID/n$N
# fibreperm creates OUT (and its parents); a failed task must not leave an empty one behind.
trap 'rmdir "$OUT" 2>/dev/null || true' EXIT
# shellcheck disable=SC2086
srun --mpi="${FIBREPERM_SRUN_MPI:-pmix}" --kill-on-bad-exit=1 \
  build/fibreperm -options_file input/permeability.opts -fibre_porosity "$N" \
  -fibre_sphere_spacing "${SPACING:-1}" -output_dir "$OUT" ${EXTRA:-}
