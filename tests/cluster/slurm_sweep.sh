#!/usr/bin/env bash
# A sweep's Slurm script submitted to a real Slurm started here on localhost (munged, slurmctld,
# slurmd, all on a configuration in a temporary folder), cancelled in the middle of its runs as
# a time limit would stop it, and submitted again: every run must then finish, and every run's
# episodes.csv (all columns but wall_time) must equal a local `skygraph-run sweep` of the same
# file. Where Slurm cannot be started here (not installed, not root, a daemon that fails), it
# says why and does the same with each array task's command, as the array job would run it.
# The daemons are stopped on every way out.
#
#   bash tests/cluster/slurm_sweep.sh SKYGRAPH_RUN SOURCE_DIR
# SKYGRAPH_TEST_NO_SLURM=1 takes the second way on purpose.
set -euo pipefail

run_binary=$(realpath "$1")
source_dir=$(realpath "$2")
started=$(date +%s.%N)
# munged wants every folder above its socket searchable by all.
tmp=$(mktemp -d /tmp/skygraph-slurm.XXXXXX)
chmod 755 "$tmp"
export SLURM_CONF=$tmp/slurm.conf
job=""
task_pids=()

say() { printf '%s\n' "$*"; }
elapsed() { awk -v a="$started" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f s", b - a }'; }

# The daemon whose pid file is $1 and whose name starts with $2, stopped; nothing else is
# touched, also when its pid was reused.
stop_daemon() {
  local file=$1 name=$2 pid
  [ -s "$file" ] || return 0
  pid=$(cat "$file")
  [[ "$(cat "/proc/$pid/comm" 2>/dev/null)" == "$name"* ]] || return 0
  kill -TERM "$pid" 2>/dev/null || return 0
  for _ in $(seq 100); do
    # Gone, or a zombie that init has not reaped yet.
    [ "$(awk '{ print $3 }' "/proc/$pid/stat" 2>/dev/null)" = Z ] || [ ! -e "/proc/$pid" ] && return 0
    sleep 0.1
  done
  say "$name (pid $pid) did not stop on SIGTERM in 10 s: SIGKILL"
  kill -KILL "$pid" 2>/dev/null || true
}

cleanup() {
  local code=$?
  set +e
  for pid in "${task_pids[@]}"; do kill -TERM "$pid" 2>/dev/null && wait "$pid"; done
  if [ -n "$job" ]; then
    # Jobs first, so that no slurmstepd outlives its slurmd.
    scancel "$job" 2>/dev/null
    for _ in $(seq 100); do
      [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
      sleep 0.1
    done
  fi
  stop_daemon "$tmp/slurmd.pid" slurmd
  stop_daemon "$tmp/slurmctld.pid" slurmctld
  stop_daemon "$tmp/munge/munged.pid" munged
  [ -e "$SLURM_CONF" ] && say "daemons stopped ($(elapsed))"
  if [ "$code" -ne 0 ]; then
    for log in "$tmp"/log/*.log "$tmp"/munge/munged.log; do
      [ -s "$log" ] && { say "--- last lines of $log"; tail -n 15 "$log"; }
    done
    say "FAILED after $(elapsed); files kept in $tmp"
  else
    rm -rf "$tmp"
  fi
  exit "$code"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# A port nothing on this machine listens on.
free_port() {
  local port
  for _ in $(seq 50); do
    port=$((20000 + RANDOM % 20000))
    (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null || { echo "$port"; return 0; }
  done
  return 1
}

# Starts munged, slurmctld and slurmd; on failure prints why and returns 1.
start_slurm() {
  local cmd
  for cmd in munged slurmctld slurmd sbatch sinfo squeue scontrol scancel; do
    command -v "$cmd" > /dev/null || { say "$cmd is not installed (Debian: munge, slurm-wlm)"; return 1; }
  done
  [ "$(id -u)" -eq 0 ] || { say "not root: slurmd runs jobs as their users only as root"; return 1; }
  mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/log"
  head -c 1024 /dev/urandom > "$tmp/munge/munge.key"
  chmod 600 "$tmp/munge/munge.key"
  if ! munged --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
       --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" \
       --seed-file="$tmp/munge/munged.seed" < /dev/null > /dev/null 2>&1; then
    say "munged did not start: $(tail -n 1 "$tmp/munge/munged.log" 2>/dev/null)"
    return 1
  fi
  local ctld_port slurmd_port
  ctld_port=$(free_port) && slurmd_port=$(free_port) || { say "no free port"; return 1; }
  # One node of 2 CPUs; process tracking without cgroups (none to be had in a container), no
  # accounting; every file of the cluster in $tmp.
  cat > "$SLURM_CONF" <<EOF
ClusterName=skygraphtest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  slurmctld -f "$SLURM_CONF" < /dev/null > "$tmp/log/slurmctld.out" 2>&1 ||
    { say "slurmctld did not start: $(tail -n 1 "$tmp/log/slurmctld.out")"; return 1; }
  slurmd -f "$SLURM_CONF" -N localhost < /dev/null > "$tmp/log/slurmd.out" 2>&1 ||
    { say "slurmd did not start: $(tail -n 1 "$tmp/log/slurmd.out")"; return 1; }
  for _ in $(seq 200); do
    [ "$(sinfo -h -n localhost -o %t 2>/dev/null)" = "idle" ] && return 0
    sleep 0.1
  done
  say "the node is not idle after 20 s: sinfo says '$(sinfo -h -n localhost -o %t 2>&1)'; " \
      "$(tail -n 1 "$tmp/log/slurmd.log" 2>/dev/null)"
  return 1
}

# A file's rows without its wall_time column (the only one that differs between two machines).
without_wall_time() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_time") w = i
                     if (!w) { print "no wall_time column in " FILENAME > "/dev/stderr"; exit 1 } }
           { line = ""; for (i = 1; i <= NF; i++) if (i != w) line = line (line == "" ? "" : ",") $i
             print line }' "$1"
}

# Maze2D, 2 conditions x 2 seeds x 2000 episodes (a second or two a run), 2 runs a task: a
# 2-task array whose runs are long enough to be stopped in the middle and resumed.
episodes=2000
sweep=$tmp/maze.sweep.json
cat > "$sweep" <<EOF
{
  "skygraph_sweep": 1,
  "name": "maze2d on slurm",
  "conditions": [
    {"id": "dcob", "graph": "$source_dir/graphs/maze2d/dcob.json"},
    {"id": "r-16", "graph": "$source_dir/graphs/maze2d/radial.json", "set": {"directions": 16}}
  ],
  "seeds": [1, 2],
  "episodes": $episodes,
  "checkpoint_every": 100,
  "slurm": {"time": "00:05:00", "memory": "100M", "runs_per_task": 2}
}
EOF
cluster=$tmp/cluster
"$run_binary" sweep "$sweep" --out "$cluster" --slurm-script
script=$cluster/sweep.sbatch
tasks=2
grep -qx '#SBATCH --array=0-1' "$script"
grep -qx '#SBATCH --time=00:10:00' "$script"

last_checkpoint=$(printf 'episode-%08d.json' "$episodes")
runs_done() {
  local n=0 f
  for f in "$cluster"/*/seed-*/checkpoints/"$last_checkpoint"; do [ -e "$f" ] && n=$((n + 1)); done
  echo "$n"
}

# Until task 0's first run is past episode 100: the time to stop the job, as a time limit would.
wait_mid_run() {
  local csv=$cluster/dcob/seed-1/episodes.csv
  for _ in $(seq 600); do
    [ -e "$csv" ] && [ "$(wc -l < "$csv")" -gt 101 ] && return 0
    sleep 0.1
  done
  say "task 0's first run did not reach episode 100 in 60 s"
  return 1
}

stopped_with_runs_left() {
  local done_now
  done_now=$(runs_done)
  [ "$done_now" -lt 4 ] || { say "every run was done before the job was stopped"; return 1; }
  say "stopped after $(elapsed) with $done_now of 4 runs done; now again, to resume"
}

# Until the job has left the queue (at most 120 s).
wait_job() {
  for _ in $(seq 1200); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.1
  done
  say "job $1 still queued or running after 120 s"
  return 1
}

# Finished jobs stay in slurmctld's memory (MinJobAge, 300 s), so each task's end is known
# without accounting.
task_states() {
  scontrol -o show job "$1" | grep -o 'JobState=[A-Z_]* .*ExitCode=[0-9:]*' |
    sed 's/JobState=\([A-Z_]*\) .*ExitCode=\([0-9:]*\)/\1 \2/' | sort | uniq -c | xargs
}

why="SKYGRAPH_TEST_NO_SLURM=1"
if [ "${SKYGRAPH_TEST_NO_SLURM:-0}" != 1 ] && why=$(start_slurm); then
  say "Slurm is up on localhost after $(elapsed) ($(sinfo -V))"
  job=$(sbatch --parsable "$script")
  job=${job%%;*}
  say "submitted array job $job"
  wait_mid_run
  scancel "$job"
  wait_job "$job"
  say "job $job's tasks: $(task_states "$job")"
  stopped_with_runs_left
  job=$(sbatch --parsable "$script")
  job=${job%%;*}
  say "submitted array job $job"
  wait_job "$job"
  say "job $job's tasks after $(elapsed): $(task_states "$job")"
  [ "$(scontrol -o show job "$job" | grep -c 'JobState=COMPLETED .*ExitCode=0:0')" -eq "$tasks" ] ||
    { say "not every array task completed with exit 0:"; scontrol -o show job "$job"; exit 1; }
  for k in $(seq 0 $((tasks - 1))); do
    grep -q "array task $k of $tasks: runs" "$cluster/slurm-${job}_$k.out" ||
      { say "task $k's output:"; cat "$cluster/slurm-${job}_$k.out"; exit 1; }
  done
  say "REAL SLURM: the array job, stopped and submitted again, ran every task"
else
  say "Slurm cannot run here: $why"
  say "FALLBACK: each array task's command, as the array job would run it"
  for k in $(seq 0 $((tasks - 1))); do
    SLURM_ARRAY_TASK_ID=$k bash "$script" > "$cluster/slurm-local_$k.out" 2>&1 &
    task_pids+=($!)
  done
  wait_mid_run
  kill -TERM "${task_pids[@]}"
  for pid in "${task_pids[@]}"; do wait "$pid" || true; done
  task_pids=()
  stopped_with_runs_left
  for k in $(seq 0 $((tasks - 1))); do
    SLURM_ARRAY_TASK_ID=$k bash "$script" > "$cluster/slurm-local_$k.out" 2>&1 ||
      { say "task $k failed:"; cat "$cluster/slurm-local_$k.out"; exit 1; }
  done
fi

local_dir=$tmp/local
"$run_binary" sweep "$sweep" --out "$local_dir" --jobs 2 > /dev/null
runs=0
for cond in dcob r-16; do
  for seed in 1 2; do
    run=$cond/seed-$seed
    rows=$(($(wc -l < "$cluster/$run/episodes.csv") - 1))
    [ "$rows" -eq "$episodes" ] || { say "$run has $rows episodes, not $episodes"; exit 1; }
    cmp <(without_wall_time "$cluster/$run/episodes.csv") \
        <(without_wall_time "$local_dir/$run/episodes.csv") ||
      { say "$run differs from the local sweep's"; exit 1; }
    runs=$((runs + 1))
  done
done
# The sweep itself counts every run done, and the summary finds them all.
again=$("$run_binary" sweep "$sweep" --out "$cluster")
grep -q "4 runs (2 conditions x 2 seeds, $episodes episodes each), 4 done already" <<< "$again" ||
  { say "the sweep does not count every run done: $again"; exit 1; }
"$run_binary" summarize "$cluster" > /dev/null
say "$runs runs equal the local sweep's, all columns but wall_time ($(elapsed))"
