#!/usr/bin/env bash
# The HumanoidML-crawling learning-curve table of the README: mean return over 5 seeds per 100
# episodes for 3-DoF-Grid and 5-DoF-SprDmp with DCOB, WF-DCOB, Grid3 and WF3 (section 4.5.2).
#   tests/bench/humanoid_curves.sh [BUILD_DIR] [EPISODES] [CONDITION ...]
# (default conditions 3dof_grid 5dof_sprdmp; 200 episodes of one condition take about 20 min on
# 2 cores). Returns are printed per 50 episodes; the README's per-100 figures are pairs of them.
# Each graph runs in its own process, two at a time: ODE's quick stepper draws from one random
# stream per process, so seeds stepping in threads of one process would not repeat exactly.
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build}"
bin="$build/bin/learning_curves"
episodes="${2:-200}"
shift $(( $# < 2 ? $# : 2 ))
conditions=("$@")
(( ${#conditions[@]} )) || conditions=(3dof_grid 5dof_sprdmp)
windows=$(seq 0 50 $((episodes - 50)) | awk '{printf "%s%d-%d", (NR > 1 ? "," : ""), $1, $1 + 49}')
out=$(mktemp -d)
# Every return, seed,episode,return per graph, kept for the bounds of the learning tests.
csv_dir="$build/humanoid_curves"
mkdir -p "$csv_dir"
i=0
for cond in "${conditions[@]}"; do
  for method in dcob wf_dcob grid3 wf3; do
    i=$((i + 1))
    { echo "== $cond $method =="
      "$bin" "graphs/humanoid/crawl/${cond}_${method}.json" --seeds 5 --episodes "$episodes" \
        --windows "$windows" --jobs 1 --csv "$csv_dir/${cond}_${method}.csv"; } > "$out/$(printf %02d $i)" 2>&1 &
    (( i % 2 == 0 )) && wait
  done
done
wait
cat "$out"/*
rm -rf "$out"
