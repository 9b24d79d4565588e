#!/usr/bin/env bash
# lanemap's regions as a Slurm job array (deploy/README.md), one region per array task, on a shared
# file system. The plan first (one task), then the regions, then the merge, chained by dependencies:
#   plan=$(sbatch --parsable --job-name=lanemap-plan --mem=16G --wrap "deploy/regions.sh plan INPUT.osm.pbf RUN --grid 8x4")
#   regions=$(sbatch --parsable --dependency=afterok:$plan --array=0-31 deploy/slurm/regions.sbatch RUN)
#   sbatch --dependency=afterok:$regions --mem=4G --wrap "deploy/regions.sh merge RUN -o lanemap.sqlite"
# --array must cover the grid's cells (8x4: 0-31); memory per region from bench/scale.
#SBATCH --job-name=lanemap-regions
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=04:00:00
#SBATCH --output=lanemap-region-%a.log
set -euo pipefail
RUN=${1:?usage: sbatch --array=0-N deploy/slurm/regions.sbatch RUN_DIR}
: "${SLURM_ARRAY_TASK_ID:?run this as a job array (sbatch --array=0-N)}"
exec "${SLURM_SUBMIT_DIR:-.}/deploy/regions.sh" region "$RUN" "$SLURM_ARRAY_TASK_ID"
