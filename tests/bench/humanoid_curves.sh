#!/usr/bin/env bash
# The HumanoidML-crawling learning-curve table of the README: mean return over 5 seeds per 100
# episodes for 3-DoF-Grid and 5-DoF-SprDmp with DCOB, WF-DCOB, Grid3 and WF3 (section 4.5.2).
#   tests/bench/humanoid_curves.sh [BUILD_DIR] [EPISODES]     (about 20 min on 2 cores at 200)
# Each graph runs in its own process, two at a time: ODE's quick stepper draws from one random
# stream per process, so seeds stepping in threads of one process would not repeat exactly.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin="${1:-build}/bin/learning_curves"
episodes="${2:-200}"
windows=$(seq 0 100 $((episodes - 100)) | awk '{printf "%s%d-%d", (NR > 1 ? "," : ""), $1, $1 + 99}')
out=$(mktemp -d)
i=0
for cond in 3dof_grid 5dof_sprdmp; do
  for method in dcob wf_dcob grid3 wf3; do
    i=$((i + 1))
    { echo "== $cond $method =="
      "$bin" "graphs/humanoid/crawl/${cond}_${method}.json" --seeds 5 --episodes "$episodes" \
        --windows "$windows" --jobs 1; } > "$out/$(printf %02d $i)" 2>&1 &
    (( i % 2 == 0 )) && wait
  done
done
wait
cat "$out"/*
rm -rf "$out"
