#!/usr/bin/env bash
# The paper's study on a cluster: one SLURM array task per shard.
#
#   sbatch --array=1-32 examples/slurm_sweep.sh
#
# Every task runs its deterministic 1/32 of the plan into its own folder;
# afterwards merge the run folders and analyse:
#
#   mkdir -p study/runs && mv study-shard-*/runs/* study/runs/
#   cp study-shard-1/plan.toml study/   # every shard writes the whole plan
#   cat study-shard-*/fingerprint.toml | sort -u   # one arithmetic: one build
#   cp study-shard-1/fingerprint.toml study/
#   brittle analyze study        # rebuilds runs.csv from the run folders
#
# --lean keeps only what the analysis reads (~50 kB a run instead of ~2 MB);
# drop it to keep every run's CSVs and pictures.
#
# A task that dies can simply be resubmitted: finished runs are kept, half-
# written ones are discarded and run again.
#SBATCH --job-name=brittle-paper
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --mem=2G
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?run with sbatch --array=1-N}"
N="${SLURM_ARRAY_TASK_COUNT:-32}"
BRITTLE="${BRITTLE:-./target/release/brittle}"
"$BRITTLE" sweep --preset paper --jobs 1 \
    --shard "${SLURM_ARRAY_TASK_ID}/${N}" --lean \
    --out "study-shard-${SLURM_ARRAY_TASK_ID}"
