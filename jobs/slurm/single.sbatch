#!/bin/bash
# One fibreperm run under SLURM.
# Runs:   srun build/fibreperm -options_file input/$SCENE.opts [$EXTRA]   (SCENE default: permeability)
# Writes: output/$SCENE-$SLURM_JOB_ID/ : summary.json, history.csv, fields.h5 + fields.xmf
#         (particle scenes also particles.h5 + particles.xmf), log_view.txt (PETSc -log_view:
#         per-stage times and messages); stdout/stderr in fibreperm-<jobid>.out.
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
mkdir -p "$OUT"
# shellcheck disable=SC2086
srun build/fibreperm -options_file "input/$SCENE.opts" -output_dir "$OUT" -log_view ":$OUT/log_view.txt" ${EXTRA:-}
