#!/bin/bash
# One shard of a doublet load-case campaign per Slurm array task:
#
#   sbatch --array=0-15 examples/slurm/shard.sbatch          # 16 shards
#   (or examples/slurm/submit.sh, which also queues the merge after them)
#
# Each task runs the cases whose index is ≡ its task id (mod the array's task count) and writes
# sweep_summary.shard-i-of-n.json / .csv into the shared OUT folder, with the default scenario
# (scenarios/gust_campaign_100k.toml, 100 000 cases, `[output] files = ["table"]`) its results
# table results.shard-i-of-n.csv / .arrow and no case folders (other scenarios: the case
# folders `[output] files` asks for). SCENARIO, OUT and DOUBLET (the binary) may be set in the
# environment (sbatch --export=...).
#SBATCH --job-name=doublet-shard
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
SCENARIO="${SCENARIO:-scenarios/gust_campaign_100k.toml}"
OUT="${OUT:-logs/campaign}"
DOUBLET="${DOUBLET:-doublet}"
: "${SLURM_ARRAY_TASK_ID:?run as a Slurm job array (sbatch --array=0-N)}"
: "${SLURM_ARRAY_TASK_COUNT:?run as a Slurm job array (sbatch --array=0-N)}"
"$DOUBLET" run "$SCENARIO" --out "$OUT" --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT"
