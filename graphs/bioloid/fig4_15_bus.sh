#!/usr/bin/env bash
# Figure 4.15's DCOB runs through the servo bus: each seed's graph runs on the Bioloid node's
# connection "port" against a skygraph-busim of its own (the ODE King Spider in lockstep), so
# that positions and the IR reading pass through the AX-12's and AX-S1's quantisation. A sweep
# file cannot start a simulator per run, hence this script.
#   graphs/bioloid/fig4_15_bus.sh OUT [GRAPH] [SEEDS] [EPISODES]
# OUT/seed-<s>/ holds each run directory; two seeds run at a time. The reply timeout is 1 s
# (REPLY_TIMEOUT, ms): at nice 19 on a busy machine the lockstep simulator may wait long for a
# core, and in lockstep no cycle is late.
set -euo pipefail
out=${1:?usage: fig4_15_bus.sh OUT [GRAPH] [SEEDS] [EPISODES]}
here=$(cd "$(dirname "$0")" && pwd)
graph=${2:-$here/crawl_dcob.json}
seeds=${3:-1 2 3 4}
episodes=${4:-80}
bin=${SKYGRAPH_BIN:-$here/../../build/bin}
mkdir -p "$out"

one() {
  local seed=$1 dir=$out/seed-$1
  rm -f "$dir.pty"
  "$bin/skygraph-busim" --backend spider --clock lockstep --path-file "$dir.pty" 2>"$dir.busim.log" &
  local sim=$!
  for _ in $(seq 100); do [ -s "$dir.pty" ] && break; sleep 0.05; done
  local code=0
  "$bin/skygraph-run" run "$graph" --seed "$seed" --episodes "$episodes" --out "$dir" \
      --set connection=port --set port="$(cat "$dir.pty")" --set pace=false \
      --set reply_timeout="${REPLY_TIMEOUT:-1000}" \
      >"$dir.log" 2>&1 || code=$?
  kill "$sim"; wait "$sim" || true
  echo "seed $seed: exit $code ($(tail -1 "$dir.log"))"
}

set -- $seeds
while [ $# -gt 0 ]; do
  if [ $# -gt 1 ]; then
    one "$1" & a=$!
    one "$2" & b=$!
    wait $a $b
    shift 2
  else
    one "$1"
    shift
  fi
done
