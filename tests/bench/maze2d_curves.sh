#!/usr/bin/env bash
# The Maze2D learning-curve table of the README: mean return over 25 seeds at episodes 0-99,
# 100-199, 200-299 and 900-999 on layout 0, for each graph of thesis figure 4.4.
#   tests/bench/maze2d_curves.sh [BUILD_DIR]      (about a minute on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/../.."
bin="${1:-build}/bin/learning_curves"
skyai=(--set max_time=100 --set alpha0=0.7 --set terminal_value=bootstrap --set value_timing=at_selection)
run() { "$bin" "graphs/maze2d/$1" --seeds 25 --episodes 1000 --jobs 2 "${@:2}"; }
echo "== the thesis's settings (section 4.5.1), 12 s episodes =="
run dcob.json
run wf_dcob.json
for n in 16 64; do
  run radial.json --set directions=$n
  run wf_radial.json --set directions=$n
done
echo "== SkyAI's agents' settings: 100 s episodes, alpha0 0.7, bootstrapped ends, cached values =="
run dcob.json "${skyai[@]}"
run wf_dcob.json "${skyai[@]}"
run radial.json --set directions=16 "${skyai[@]}"
