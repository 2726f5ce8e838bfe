#!/bin/bash
# Merges the shard summaries of a campaign into sweep_summary.json / .csv, the shards' results
# tables into results.csv / .arrow and, with load stations, writes the loads envelope (after
# every array task succeeded: submit.sh queues it with --dependency=afterok). It refuses
# missing shards or cases, and shards of another scenario text, sweep or doublet version.
#SBATCH --job-name=doublet-merge
#SBATCH --output=slurm-%j.out
set -euo pipefail
OUT="${OUT:-logs/campaign}"
DOUBLET="${DOUBLET:-doublet}"
"$DOUBLET" sweep-summary "$OUT"
