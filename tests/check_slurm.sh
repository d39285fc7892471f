#!/usr/bin/env bash
# The sharding contract under a real scheduler (ctest slurm):
#   check_slurm.sh PBPR_BATCH SBATCH_SCRIPT WORK_DIR
# Starts a single-node Slurm of its own on localhost (munged, slurmctld and
# slurmd with a generated slurm.conf, key, sockets, state and logs under
# WORK_DIR, on free ports), renders one sequence without Slurm into
# WORK_DIR/single, then submits SBATCH_SCRIPT (the shipped
# examples/slurm/path.sbatch) as an array of 4 tasks into WORK_DIR/array,
# cancels task 2 while it runs, resubmits task 2 alone, and checks that the
# frames are the single run's bytes and that the manifests agree. The
# daemons are stopped on every exit. Exits 77 (ctest's skip) only when the
# Slurm or Munge programs are not installed (scripts/install-deps.sh
# installs them).
set -euo pipefail
batch=$(realpath "$1") sbatch_script=$(realpath "$2") work=$3

# The sequence every run renders: small frames, with enough of them a shard
# that the cancelled task is stopped before it has all of them (a frame
# after the first takes 50 to 100 ms here: 15 of them outlast the cancel's
# way through slurmctld and slurmd several times over).
shards=4
export RENDER_INPUT=builtin:scene RENDER_FRAMES=64 RENDER_WIDTH=128 RENDER_HEIGHT=128 \
  RENDER_STYLE=default RENDER_SEED=7 RENDER_SHARDS=$shards
export PBPR_BACKEND=osmesa LP_NUM_THREADS=1
single_pid=""

started=$(date +%s)
deadline=$((started + 150)) # inside ctest's TIMEOUT, so that the trap runs
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
elapsed() { echo "$(($(date +%s) - started)) s"; }

for program in munged slurmctld slurmd sbatch scontrol scancel srun; do
  if ! command -v "$program" > /dev/null; then
    echo "SKIP: $program is not installed (Debian: slurm-wlm and munge; scripts/install-deps.sh)"
    exit 77
  fi
done
for program in "$(command -v munged)" "$(command -v slurmd)"; do
  [[ -x $program ]] || fail "$program is not executable"
done

# Unix socket paths are limited to 108 bytes: munged's socket and slurmd's
# step sockets live in a short folder when WORK_DIR's path is long. Its
# name is kept in WORK_DIR/run-dir, so that a run killed before its trap
# (ctest's TIMEOUT) has its daemons stopped by the next.
mkdir -p "$work"
work=$(realpath "$work")

# The camera path every run renders (an orbit written by pbpr-batch paths),
# and the single run's sequence: the SEQUENCE line of the Slurm script.
export RENDER_CAMERA_PATH=$work/orbit.json
"$batch" paths turntable "$RENDER_INPUT" -o "$RENDER_CAMERA_PATH" ||
  fail "pbpr-batch paths could not write $RENDER_CAMERA_PATH"
sequence=(path --camera-path "$RENDER_CAMERA_PATH" --frames "$RENDER_FRAMES")

# Stops the daemons whose pid files are in $run_dir (this run's or a killed
# earlier run's), each only while its pid is still that program.
stop_daemons() {
  local name pid
  for name in slurmd slurmctld munged; do
    [[ -f $run_dir/$name.pid ]] || continue
    pid=$(< "$run_dir/$name.pid")
    if [[ $(cat "/proc/$pid/comm" 2> /dev/null) == "$name" ]]; then
      kill -TERM "$pid" 2> /dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
      kill -KILL "$pid" 2> /dev/null || true
    fi
    rm -f "$run_dir/$name.pid"
  done
}
if [[ -f $work/run-dir ]]; then
  run_dir=$(< "$work/run-dir")
  stop_daemons
  [[ $run_dir != /tmp/pbpr-slurm.* ]] || rm -rf "$run_dir"
fi
run_dir=$work/run
if ((${#run_dir} > 60)); then
  run_dir=$(mktemp -d /tmp/pbpr-slurm.XXXXXX)
fi
echo "$run_dir" > "$work/run-dir"
rm -rf "$work/run" "$work/single" "$work/array" "$work/logs"
mkdir -p "$run_dir"/{state,spool} "$work/logs"
chmod 700 "$run_dir"

cleanup() {
  local rc=$?
  # Jobs still running are cancelled first, so that no slurmstepd outlives
  # slurmd (10 s at most).
  if [[ -f $run_dir/slurmctld.pid ]]; then
    scancel --quiet "--user=$(id -un)" 2> /dev/null || true
    for _ in $(seq 50); do
      scontrol -o show jobs 2> /dev/null |
        grep -Eq 'JobState=(PENDING|RUNNING|CONFIGURING|COMPLETING|SUSPENDED) ' || break
      sleep 0.2
    done
  fi
  if [[ -n $single_pid ]] && kill -TERM "$single_pid" 2> /dev/null; then
    wait "$single_pid" 2> /dev/null || true
  fi
  stop_daemons
  if ((rc != 0 && rc != 77)); then
    for log in "$run_dir"/*.log "$work"/logs/*.log; do
      [[ -f $log ]] || continue
      echo "---- $log (last lines)" >&2
      tail -n 15 "$log" >&2
    done
  fi
  [[ $run_dir != /tmp/pbpr-slurm.* ]] || rm -rf "$run_dir"
  echo "slurm test: $(elapsed)" >&2
}
trap cleanup EXIT
trap 'exit 143' TERM
trap 'exit 130' INT

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

start_munge() {
  dd if=/dev/urandom of="$run_dir/munge.key" bs=1024 count=1 status=none
  chmod 400 "$run_dir/munge.key"
  munged --force --socket="$run_dir/munge.socket" --key-file="$run_dir/munge.key" \
    --pid-file="$run_dir/munged.pid" --log-file="$run_dir/munged.log" \
    --seed-file="$run_dir/munged.seed" || fail "munged did not start"
}

write_slurm_conf() {
  local user ctld_port slurmd_port
  user=$(id -un)
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  while [[ $slurmd_port == "$ctld_port" ]]; do slurmd_port=$(free_port); done
  : > "$run_dir/plugstack.conf"
  cat > "$run_dir/slurm.conf" << CONF
ClusterName=pbpr-test
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$run_dir/munge.socket
StateSaveLocation=$run_dir/state
SlurmdSpoolDir=$run_dir/spool
SlurmctldPidFile=$run_dir/slurmctld.pid
SlurmdPidFile=$run_dir/slurmd.pid
SlurmctldLogFile=$run_dir/slurmctld.log
SlurmdLogFile=$run_dir/slurmd.log
PlugStackConfig=$run_dir/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SlurmdParameters=config_overrides
ReturnToService=2
KillWait=20
MinJobAge=600
SchedulerParameters=sched_interval=1
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=1024 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$run_dir/slurm.conf
}

start_slurm() {
  slurmctld -i -f "$SLURM_CONF" || fail "slurmctld did not start"
  slurmd -N localhost -f "$SLURM_CONF" || fail "slurmd did not start"
  local state=""
  while (($(date +%s) < deadline)); do
    state=$(scontrol -o show node localhost 2> /dev/null | grep -o 'State=[A-Z+_]*' || true)
    [[ $state == State=IDLE* ]] && return 0
    sleep 0.2
  done
  fail "the node did not become idle ($state)"
}

# One line a task of array JOB: "TASK STATE EXIT", for every task.
array_tasks() {
  scontrol -o show job "$1" | sed -n 's/.*ArrayTaskId=\([0-9-]*\) .*JobState=\([A-Z_]*\) .*ExitCode=\([0-9:]*\) .*/\1 \2 \3/p' | sort -n
}

wait_for_array() {
  while (($(date +%s) < deadline)); do
    if ! array_tasks "$1" | grep -Eq ' (PENDING|RUNNING|CONFIGURING|COMPLETING|SUSPENDED) '; then
      return 0
    fi
    sleep 0.2
  done
  fail "array job $1 still runs after $(elapsed): $(array_tasks "$1" | tr '\n' ';')"
}

submit() {
  sbatch --parsable --cpus-per-task=1 --mem=200M "--output=$work/logs/%A_%a.log" \
    "--export=ALL,PBPR_BATCH=$batch,RENDER_OUT=$work/array" "$@" "$sbatch_script"
}

start_munge
write_slurm_conf
start_slurm
echo "slurm: up in $(elapsed) (munged, slurmctld, slurmd on $(grep -o 'SlurmctldPort=.*' "$SLURM_CONF"))"

# 1. The array, with task 2 cancelled once it has started rendering.
job=$(submit "--array=0-$((shards - 1))")
# The same sequence without Slurm, beside the array on the machine's other
# CPUs (its pid is pbpr-batch's, which the trap stops).
"$batch" "${sequence[@]}" "$RENDER_INPUT" -o "$work/single" \
  --width "$RENDER_WIDTH" --height "$RENDER_HEIGHT" --style "$RENDER_STYLE" \
  --seed "$RENDER_SEED" --quiet &
single_pid=$!
# pbpr-batch stops between frames on SIGTERM once it renders; task 2 is
# cancelled after its first frame, so that it stops part-way.
first2=$work/array/frame_0002.png
manifest2=$work/array/run-2-of-$shards.json
while [[ ! -f $first2 ]]; do
  (($(date +%s) < deadline)) || fail "task 2 of job $job rendered nothing: $(array_tasks "$job" | tr '\n' ';')"
  sleep 0.05
done
scancel "${job}_2"
wait_for_array "$job"
rc=0
wait "$single_pid" || rc=$?
single_pid=""
((rc == 0)) || fail "the single run exited $rc"
echo "slurm: array job $job done in $(elapsed):"
array_tasks "$job" | sed 's/^/  task /'
for ((i = 0; i < shards; i++)); do
  expected="COMPLETED 0:0"
  ((i == 2)) && expected="CANCELLED"
  array_tasks "$job" | grep -q "^$i $expected" ||
    fail "task $i of job $job: $(array_tasks "$job" | grep "^$i " || echo none), expected $expected"
done

python3 - "$manifest2" << 'PY' || fail "task 2 did not stop part-way with its manifest interrupted (done before the cancel reached it, or killed)"
import json, sys
m = json.load(open(sys.argv[1]))
frames = len(m["frames_of_this_run"])
print(f"slurm: cancelled task 2: status {m['status']}, {m['complete']} of {frames} frames")
sys.exit(0 if m["status"] == "interrupted" and m["complete"] < frames else 1)
PY

# 2. Task 2 again, alone: it renders what it had not finished and leaves the
# frames it had (the same files, not rewritten).
shard2_frames() {
  find "$work/array" -name 'frame_*.png' -printf '%f\n' | sort | while read -r name; do
    f=${name#frame_}
    if ((10#${f%.png} % shards == 2)); then stat -c '%n %i %y' "$work/array/$name"; fi
  done
}
before=$(shard2_frames)
rc=0
job2=$(submit --array=2 --wait) || rc=$?
((rc == 0)) || fail "the resubmitted task 2 exited $rc: $(array_tasks "${job2%%;*}" | tr '\n' ';')"
echo "slurm: task 2 resubmitted as job $job2, done in $(elapsed)"
kept=$(shard2_frames | grep -cxF -f <(echo "$before") || true)
((kept == $(echo "$before" | wc -l))) ||
  fail "the resubmitted task 2 rewrote frames it had finished (--resume): kept $kept of: $before"

# 3. The union of the shards against the single run.
for ((f = 0; f < RENDER_FRAMES; f++)); do
  name=$(printf 'frame_%04d.png' "$f")
  [[ -f $work/array/$name ]] || fail "$work/array/$name is missing"
  cmp -s "$work/single/$name" "$work/array/$name" ||
    fail "$name: the shards' bytes differ from the single run's"
done
extra=$(cd "$work/array" && find . -mindepth 1 ! -name 'frame_*.png' ! -name "run-*-of-$shards.json")
[[ -z $extra ]] || fail "the array's folder holds more than frames and manifests: $extra"
[[ $(find "$work/array" -name 'frame_*.png' | wc -l) -eq $RENDER_FRAMES ]] ||
  fail "the array's folder holds another number of frames than $RENDER_FRAMES"

python3 - "$work/single/run.json" "$work/array" "$shards" << 'PY' || fail "the manifests disagree"
import json, sys
single = json.load(open(sys.argv[1]))
shards = int(sys.argv[3])
frames = single["settings"]["frames"]
covered = []
for i in range(shards):
    path = f"{sys.argv[2]}/run-{i}-of-{shards}.json"
    m = json.load(open(path))
    own = [f for f in range(frames) if f % shards == i]
    checks = {
        "status": (m["status"], "complete"),
        "shard": ((m["shard"]["index"], m["shard"]["count"]), (i, shards)),
        "frames_of_this_run": (m["frames_of_this_run"], own),
        "complete": (m["complete"], len(own)),
        "settings_hash": (m["settings_hash"], single["settings_hash"]),
        "settings": (m["settings"], single["settings"]),
        "seed": (m["seed"], single["seed"]),
        "program": (m["program"], single["program"]),
        "renderer": (m["renderer"], single["renderer"]),
    }
    for key, (got, want) in checks.items():
        if got != want:
            sys.exit(f"{path}: {key} is {got}, the single run's {want}")
    covered += m["frames_of_this_run"]
if sorted(covered) != list(range(frames)):
    sys.exit(f"the shards' frames {sorted(covered)} are not 0 to {frames - 1} once each")
PY
echo "slurm: the $shards shards' $RENDER_FRAMES frames are the single run's bytes; manifests agree ($(elapsed))"
