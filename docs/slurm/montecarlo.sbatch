#!/bin/bash
# A Monte Carlo study as a Slurm array job: one shard per array task, joined afterwards with
# `kinecal merge`. Submit with
#   sbatch --array=0-15 docs/slurm/montecarlo.sbatch
# then, when all tasks are done (or chain it: sbatch --dependency=afterok:<jobid> ...):
#   kinecal merge study/shard-* --out study/merged
# Every shard is resumable: resubmitting a failed task continues where it stopped.
#SBATCH --job-name=kinecal-mc
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --mem=4G
#SBATCH --output=logs/kinecal-mc-%A_%a.out

set -euo pipefail
SCENARIO=${SCENARIO:-scenarios/paper_ur10_pair.yaml}
TRIALS=${TRIALS:-1000}
OUT=${OUT:-study}
N=${SLURM_ARRAY_TASK_COUNT:?run as an array job (sbatch --array=0-N)}
I=${SLURM_ARRAY_TASK_ID:?}

# Progress goes to the log as plain lines (stderr is not a terminal under Slurm).
kinecal montecarlo "$SCENARIO" --trials "$TRIALS" \
  --sweep 'robots.*.sampling.encoder_noise_rad=0,2e-5,1e-4' \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$I/$N" --no-plots \
  --out "$OUT/shard-$I"
