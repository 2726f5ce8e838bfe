#!/bin/bash
# Queues a campaign of N shards and its merge:  examples/slurm/submit.sh N [SCENARIO [OUT]]
set -euo pipefail
N="${1:?usage: submit.sh N [SCENARIO [OUT]]}"
export SCENARIO="${2:-scenarios/gust_campaign_100k.toml}"
export OUT="${3:-logs/campaign}"
HERE="$(cd "$(dirname "$0")" && pwd)"
array=$(sbatch --parsable --export=ALL --array=0-$((N - 1)) "$HERE/shard.sbatch")
sbatch --export=ALL --dependency=afterok:"$array" "$HERE/merge.sbatch"
