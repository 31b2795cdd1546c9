#!/usr/bin/env bash
# envmap batch under a real SLURM: a single-node cluster on localhost (munged, slurmctld,
# slurmd from Debian 12's packages, all state under one temporary folder, ports of its
# own), started here and stopped here on success and on failure. What it asserts:
#   1. --array=0-3 and --array=1-4 over 16 jobs with --shard /4: every job done exactly
#      once, every output there, each task's report naming its shard;
#   2. scancel of one task mid-write, then sbatch of that index alone: no partial file, and
#      the rerun does only what is missing;
#   3. scancel --signal=KILL of a task mid-write (no handler runs): its temporary stays,
#      and the rerun removes it and says so;
#   4. an afterany step merging the shards' reports: totals, the failed job with its input
#      and message, exit status 1 because a job failed;
#   5. two tasks on this node writing one output in one folder: the output is one complete
#      result, no temporary collides or stays.
# Usage: test_slurm.sh ENVMAP_EXECUTABLE. Exit 77 (skipped) when SLURM or root is missing,
# unless ENVMAP_REQUIRE_PEERS=1.
set -euo pipefail
envmap="$(realpath "$1")"

skip() {
    if [[ "${ENVMAP_REQUIRE_PEERS:-0}" == 1 ]]; then
        echo "FAIL: $* (ENVMAP_REQUIRE_PEERS=1)" >&2
        exit 1
    fi
    echo "SKIP: $*"
    exit 77
}
[[ $(id -u) -eq 0 ]] || skip "needs root to run slurmd"
for c in munged slurmctld slurmd sbatch squeue scancel scontrol sinfo; do
    command -v "$c" >/dev/null || skip "$c is not installed (scripts/install-deps.sh --tests)"
done

t0=$SECONDS
T="$(mktemp -d /tmp/envmap-slurm.XXXXXX)"
chmod 755 "$T"  # munged wants its socket folder's parents searchable
mkdir -p "$T"/{munge,run,state,spool,log,work}
chmod 700 "$T/munge"
host="$(hostname -s)"
port=$((20000 + ($$ % 10000) * 2))
export SLURM_CONF="$T/slurm.conf"

cleanup() {
    local rc=$?
    set +e
    if [[ -f "$SLURM_CONF" ]]; then
        scancel --quiet --user=root 2>/dev/null
        for d in slurmd slurmctld; do
            [[ -f "$T/run/$d.pid" ]] && kill "$(cat "$T/run/$d.pid")" 2>/dev/null
        done
        for _ in $(seq 50); do
            pgrep -f "$SLURM_CONF" >/dev/null || break
            sleep 0.2
        done
        pkill -KILL -f "$SLURM_CONF" 2>/dev/null
    fi
    [[ -S "$T/run/munge.sock" ]] && munged --stop --socket="$T/run/munge.sock" >/dev/null 2>&1
    if ((rc != 0)); then
        echo "--- slurmctld.log (tail)"; tail -20 "$T/log/slurmctld.log" 2>/dev/null
        echo "--- slurmd.log (tail)"; tail -20 "$T/log/slurmd.log" 2>/dev/null
        for f in "$T"/log/job-*.out; do [[ -s "$f" ]] && { echo "--- $f"; cat "$f"; }; done
    fi
    rm -rf --one-file-system "$T"
    exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

fail() { echo "FAIL: $*" >&2; exit 1; }
step() { printf '== %s (%d s)\n' "$*" $((SECONDS - t0)); }

# --- the cluster ----------------------------------------------------------------------
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
munged --socket="$T/run/munge.sock" --key-file="$T/munge/munge.key" \
    --pid-file="$T/run/munged.pid" --seed-file="$T/munge/seed" --log-file="$T/log/munged.log"

cat >"$SLURM_CONF" <<CONF
ClusterName=envmaptest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/run/munge.sock
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/run/slurmctld.pid
SlurmdPidFile=$T/run/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
# SIGTERM, then SIGKILL 2 s later: what preemption and time limits do.
KillWait=2
# A step still not gone 60 s (the default) after its SIGKILL drains the node, and every
# later job waits for ever: under a full ctest -j2 on the 2-core VM slurmd once reported
# the SIGKILLed step "not ending with signals" after 60 s (the test passed alone).
UnkillableStepTimeout=300
MinJobAge=600
JobRequeue=1
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=envmap Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF" -i
slurmd -f "$SLURM_CONF" -N "$host"
for _ in $(seq 150); do
    [[ "$(sinfo -h -N -o %T 2>/dev/null)" == idle ]] && break
    sleep 0.2
done
[[ "$(sinfo -h -N -o %T)" == idle ]] || fail "the node did not come up: $(sinfo -N 2>&1)"
step "cluster up: $host, ports $port-$((port + 1))"

W="$T/work"
cd "$W"
# One task per CPU: two tasks of an array run at once on this node, in one folder.
submit() { sbatch --parsable --chdir="$W" --cpus-per-task=1 -o "$T/log/job-%A_%a.out" "$@"; }

# envmap runs as job step 0 (srun), as farm scripts run their work: scancel then signals
# it directly, and `scancel --signal=KILL JOB.0` delivers a real SIGKILL (a whole-job
# scancel --signal=KILL is a cancellation: SIGTERM first, SIGKILL after KillWait).
cat >"$W/shard.sh" <<'SH'
#!/bin/bash
srun "$ENVMAP" batch "$MANIFEST" --shard /4 -j 1 -q --report "$REPORTS/shard-$SLURM_ARRAY_TASK_ID.json"
SH
cat >"$W/merge.sh" <<'SH'
#!/bin/bash
srun "$ENVMAP" batch --merge-reports "$REPORTS"/shard-*.json --report "$REPORTS/summary.json"
SH

# Small inputs for the coverage runs, larger ones where a task must be caught mid-write.
mkdir -p small big
step "making inputs"
"$envmap" generate big/sky_0.exr --size 512 --supersample 1 -q
for k in $(seq 0 15); do
    "$envmap" generate "small/sky_$k.exr" --size 32 --supersample 1 --sun-azimuth $((k * 22)) -q
    ((k == 0)) || cp big/sky_0.exr "big/sky_$k.exr"
done
step "inputs made"
manifest() {  # manifest FILE INPUT_GLOB OUTPUT_TEMPLATE SIZE
    printf '{"defaults": {"to": "cube", "size": %d, "format": "float", "compression": "zip"},\n "jobs": [{"input": "%s", "output": "%s"}]}\n' \
        "$4" "$2" "$3" >"$1"
}
# Waits until no task of job or array $1 is pending or running (sbatch --wait polls every
# few seconds; this every 0.1 s).
wait_array() {
    for _ in $(seq 3000); do
        [[ -z "$(squeue -h -j "$1" 2>/dev/null)" ]] && return 0
        sleep 0.1
    done
    fail "job $1 did not finish"
}
# Exit codes of the tasks of job or array $1, one per line ("0:0" = status 0, no signal).
exit_codes() { scontrol -o show job "$1" | grep -o 'ExitCode=[0-9:]*' | cut -d= -f2; }
all_succeeded() { [[ -z "$(exit_codes "$1" | grep -v '^0:0$')" ]]; }
# run_array SBATCH_ARGS...: submits, waits, fails unless every task exited 0.
run_array() {
    local job
    job=$(submit "$@")
    wait_array "$job"
    all_succeeded "$job" || fail "sbatch $*: exit codes $(exit_codes "$job" | tr '\n' ' ')"
}
temporaries() { find "$1" -name '.*.envmap-tmp-*' | sort; }
json_count() { grep -c "$2" "$1" || true; }  # lines of a pretty-printed JSON file matching

# --- 1. arrays over 16 jobs, indices from 0 and from 1 ---------------------------------
for first in 0 1; do
    out="out_array$first" reports="reports_array$first"
    mkdir -p "$out" "$reports"
    manifest "m_array$first.json" "small/*.exr" "$out/{stem}.exr" 16
    run_array --array=$first-$((first + 3)) \
        --export=ALL,ENVMAP="$envmap",MANIFEST="m_array$first.json",REPORTS="$reports" shard.sh
    for id in $(seq $first $((first + 3))); do
        r="$reports/shard-$id.json"
        [[ -f "$r" ]] || fail "task $id wrote no report"
        grep -q "\"index\": $((id % 4))," "$r" || fail "$r does not name shard $((id % 4))"
        grep -q "\"SLURM_ARRAY_TASK_ID\": \"$id\"" "$r" || fail "$r does not name its task"
    done
    "$envmap" batch --merge-reports "$reports"/shard-*.json --report "$reports/summary.json" -q \
        || fail "merge of --array=$first-$((first + 3)): $(cat "$reports/summary.json")"
    [[ $(json_count "$reports/summary.json" '"status": "done"') == 16 ]] \
        || fail "--array=$first-$((first + 3)): not 16 jobs done"
    grep -q '"ran_twice": \[\]' "$reports/summary.json" || fail "a job ran twice"
    [[ $(find "$out" -name '*.exr' | wc -l) == 16 ]] || fail "not 16 outputs in $out"
    [[ -z "$(temporaries "$out")" ]] || fail "temporaries left in $out"
    for f in "$out"/*.exr; do "$envmap" info "$f" >/dev/null || fail "$f is not readable"; done
    step "--array=$first-$((first + 3)): 16 jobs done once each, reports name their shards"
done

# Waits until task ARRAY_TASK (e.g. 12_2) of an array is writing: a temporary in DIR belongs to one of
# its processes. Prints that temporary.
caught_writing() {
    local task="$1" dir="$2" id pids f pid
    for _ in $(seq 600); do
        # listpids wants the task's own numeric job id, not ARRAY_TASK.
        id=$(squeue -h -j "$task" -o %A 2>/dev/null)
        pids=" $( [[ -n "$id" ]] && scontrol listpids "$id" 2>/dev/null | awk 'NR > 1 {print $1}' | tr '\n' ' ') "
        while read -r f; do
            [[ -n "$f" ]] || continue
            pid="${f%-*}"
            pid="${pid##*-}"
            if [[ "$pids" == *" $pid "* ]] && [[ -s "$f" ]]; then
                echo "$f"
                return 0
            fi
        done < <(temporaries "$dir")
        sleep 0.05
    done
    return 1
}
complete_outputs() {  # every .exr in DIR reads back; prints how many
    local n=0
    for f in "$1"/*.exr; do
        [[ -e "$f" ]] || continue
        "$envmap" info "$f" >/dev/null || fail "$f is partial or corrupt"
        n=$((n + 1))
    done
    echo $n
}

# --- 2. scancel one task mid-write (SIGTERM), then resubmit that index --------------------
out=out_cancel reports=reports_cancel
mkdir -p "$out" "$reports"
manifest m_cancel.json "big/*.exr" "$out/{stem}.exr" 384
job=$(submit --array=0-3 --export=ALL,ENVMAP="$envmap",MANIFEST=m_cancel.json,REPORTS="$reports" shard.sh)
caught_writing "${job}_2" "$out" >/dev/null || fail "task 2 was never caught writing"
scancel "${job}_2"
wait_array "$job"
[[ -z "$(temporaries "$out")" ]] || fail "the cancelled task left $(temporaries "$out")"
before=$(complete_outputs "$out")
((before < 16)) || fail "task 2 finished before it was cancelled"
step "scancel of task 2 mid-write: $before of 16 outputs, all complete, no temporary"
run_array --array=2 --export=ALL,ENVMAP="$envmap",MANIFEST=m_cancel.json,REPORTS="$reports" shard.sh
[[ $(complete_outputs "$out") == 16 ]] || fail "not 16 outputs after the rerun"
r="$reports/shard-2.json"
grep -q '"index": 2,' "$r" || fail "the rerun of task 2 did not run shard 2"
done_again=$(json_count "$r" '"status": "done"')
((done_again == 16 - before)) || fail "the rerun did $done_again jobs; $((16 - before)) were missing"
step "resubmitted --array=2: did the $done_again missing jobs, skipped the rest"

# --- 3. SIGKILL a task mid-write: the temporary stays, the rerun removes it and says so ----
out=out_kill reports=reports_kill
mkdir -p "$out" "$reports"
# 1024-px faces: their write (about 0.5 s) is wider than the time from seeing the
# temporary to the SIGKILL arriving (squeue, scontrol listpids, scancel: 0.1-0.3 s, more on
# a loaded machine); at 384 px the write sometimes finished first.
manifest m_kill.json "big/*.exr" "$out/{stem}.exr" 1024
job=$(submit --array=0-3 --export=ALL,ENVMAP="$envmap",MANIFEST=m_kill.json,REPORTS="$reports" shard.sh)
tmp=$(caught_writing "${job}_1" "$out") || fail "task 1 was never caught writing"
scancel --signal=KILL "$(squeue -h -j "${job}_1" -o %A).0"
wait_array "$job"
[[ -f "$tmp" ]] || fail "the killed task's temporary $tmp is gone: was it really killed mid-write?"
[[ "$(temporaries "$out")" == "$tmp" ]] || fail "unexpected temporaries: $(temporaries "$out")"
complete_outputs "$out" >/dev/null
step "scancel --signal=KILL of task 1 mid-write: $(basename "$tmp") left behind"
exit_codes "${job}_1" | grep -q ':9$\|^137:' || fail "task 1 did not die of SIGKILL: $(exit_codes "${job}_1")"
run_array --array=1 --export=ALL,ENVMAP="$envmap",MANIFEST=m_kill.json,REPORTS="$reports" shard.sh
[[ -z "$(temporaries "$out")" ]] || fail "the rerun left $(temporaries "$out")"
[[ $(complete_outputs "$out") == 16 ]] || fail "not 16 outputs after the rerun"
grep -q "removed a temporary left by a process that no longer exists" "$reports/shard-1.json" \
    || fail "the rerun's report does not say it removed the stale temporary"
grep -q "$(basename "$tmp")" "$reports/shard-1.json" || fail "the report does not name $tmp"
step "resubmitted --array=1: removed the stale temporary and said so"

# --- 4. a merge step after the array, with one bad input among good ones ------------------
out=out_merge reports=reports_merge
mkdir -p "$out" "$reports" merge_in
cp small/sky_{0..7}.exr merge_in/
head -c 3000 small/sky_8.exr >merge_in/truncated.exr
manifest m_merge.json "merge_in/*.exr" "$out/{stem}.exr" 16
job=$(submit --array=0-3 --export=ALL,ENVMAP="$envmap",MANIFEST=m_merge.json,REPORTS="$reports" shard.sh)
merge=$(submit --dependency=afterany:"$job" --export=ALL,ENVMAP="$envmap",REPORTS="$reports" merge.sh)
wait_array "$merge"
merge_status=$(exit_codes "$merge")
[[ "$merge_status" == 1:0 ]] || fail "the merge step exited $merge_status, not 1, although a job failed"
s="$reports/summary.json"
[[ -f "$s" ]] || fail "the merge step wrote no summary"
grep -q '"jobs": 9,' "$s" || fail "the summary does not count 9 jobs"
grep -q '"done": 8,' "$s" || fail "the summary does not count 8 done"
grep -q '"failed": 1,' "$s" || fail "the summary does not count 1 failed"
grep -q '"input": "merge_in/truncated.exr"' "$s" || fail "the failure does not name its input"
grep -q '"error": "merge_in/truncated.exr: ' "$s" || fail "the failure has no message"
grep -q '"missing": \[\]' "$s" || fail "a shard's report is missing"
[[ $(json_count "$s" '"seconds":') == 9 ]] || fail "not every job has its time"
step "afterany merge step: 9 jobs, 8 done, the truncated input named, exit $merge_status"

# --- 5. two tasks on one node writing one output in one folder ----------------------------
mkdir -p shared refs
"$envmap" to-cube big/sky_3.exr refs/e0.exr --size 256 --exposure 0 -q
"$envmap" to-cube big/sky_3.exr refs/e1.exr --size 256 --exposure 1 -q
cat >"$W/same.sh" <<'SH'
#!/bin/bash
exec "$ENVMAP" to-cube big/sky_3.exr shared/out.exr --size 256 --force -q --exposure "$SLURM_ARRAY_TASK_ID"
SH
for round in 1 2 3; do
    run_array --array=0-1 --export=ALL,ENVMAP="$envmap" same.sh
    cmp -s shared/out.exr refs/e0.exr || cmp -s shared/out.exr refs/e1.exr \
        || fail "round $round: shared/out.exr is neither complete result"
    [[ -z "$(temporaries shared)" ]] || fail "round $round: left $(temporaries shared)"
done
step "two tasks writing one output, 3 rounds: always one complete result, no temporary"
echo "PASS: SLURM in $((SECONDS - t0)) s"
