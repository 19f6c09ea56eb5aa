#!/usr/bin/env bash
# The HumanoidML-crawling learning-curve table of the README: mean return over 5 seeds per 100
# episodes for 3-DoF-Grid and 5-DoF-SprDmp with DCOB, WF-DCOB, Grid3 and WF3 (section 4.5.2).
#   tests/bench/humanoid_curves.sh [BUILD_DIR] [EPISODES]     (about 30 min on 2 cores at 300)
set -euo pipefail
cd "$(dirname "$0")/../.."
bin="${1:-build}/bin/learning_curves"
episodes="${2:-300}"
windows=$(seq -s, 0 100 $((episodes - 100)) | sed -E 's/([0-9]+)/\1-X/g')
windows=$(echo "$windows" | awk -F, '{for (i = 1; i <= NF; i++) {split($i, a, "-"); printf "%s%d-%d", (i > 1 ? "," : ""), a[1], a[1] + 99}}')
for cond in 3dof_grid 5dof_sprdmp; do
  for method in dcob wf_dcob grid3 wf3; do
    echo "== $cond $method =="
    "$bin" "graphs/humanoid/crawl/${cond}_${method}.json" --seeds 5 --episodes "$episodes" \
      --windows "$windows" --jobs 2
  done
done
