#!/usr/bin/env bash
# Runs each fuzz target for a bounded time (default 60 s) on its seeds: the shipped graphs and
# the bad-input files for the loader, the checkpoints in seeds/ for the checkpoint reader. First
# every file in regressions/ (inputs that once crashed) must pass. A crash found is written to
# regressions/ and fails the script; commit it with the fix. The targets run side by side.
#   [FUZZ_SEED=S] tests/fuzz/run_fuzz.sh [SECONDS]      (build: see SKYGRAPH_FUZZ in CMakeLists.txt)
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
# A fixed seed by default, so that a CI run can be replayed; FUZZ_SEED=0 lets libFuzzer pick.
seed=${FUZZ_SEED:-1}
bin=${FUZZ_BUILD:-build-fuzz}/bin
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run() {
  local target=$1
  shift
  mkdir -p "$work/$target"
  local old=(tests/fuzz/regressions/"$target"-*)
  if [ -e "${old[0]}" ]; then "$bin/$target" -runs=0 "${old[@]}"; fi
  "$bin/$target" -seed="$seed" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="tests/fuzz/regressions/$target-" -print_final_stats=1 \
    "$work/$target" "$@"
}

# The targets run side by side, one per core; each one's output is printed when it ends.
targets=(graph_loader_fuzz checkpoint_fuzz)
run graph_loader_fuzz graphs tests/engine/bad_graphs tests/engine/graphs > "$work/graph_loader_fuzz.log" 2>&1 &
pids=($!)
run checkpoint_fuzz tests/fuzz/seeds/checkpoint > "$work/checkpoint_fuzz.log" 2>&1 &
pids+=($!)
status=0
for i in "${!pids[@]}"; do
  if wait "${pids[$i]}"; then
    echo "${targets[$i]}: no crash"; grep -E "^(stat::|Done)" "$work/${targets[$i]}.log" || true
  else
    status=1
    echo "${targets[$i]} failed:"; tail -n 80 "$work/${targets[$i]}.log"
  fi
done
exit $status
