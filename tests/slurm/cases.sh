#!/usr/bin/env bash
# envmap batch under a real SLURM (the cluster of tests/slurm/cluster.sh, started by the
# ctest fixture). One case per run:
#   arrays  --array=0-3 and --array=1-4 over 16 jobs with --shard /4: every job done exactly
#           once, every output there, each task's report naming its shard;
#   cancel  scancel of one task mid-write, then sbatch of that index alone: no partial file,
#           and the rerun does only what is missing;
#   kill    scancel --signal=KILL of a task mid-write (no handler runs): its temporary stays,
#           and the rerun removes it and says so;
#   merge   an afterany step merging the shards' reports: totals, the failed job with its
#           input and message, exit status 1 because a job failed;
#   shared  two tasks on this node writing one output in one folder: the output is one
#           complete result, no temporary collides or stays.
# Usage: cases.sh CASE DIR ENVMAP. Exit 77 (skipped) when the cluster is not up because
# SLURM is missing, unless ENVMAP_REQUIRE_PEERS=1.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
case_name="${1:?usage: cases.sh CASE DIR ENVMAP}"
T="${2:?usage: cases.sh CASE DIR ENVMAP}"
envmap="$(realpath "${3:?usage: cases.sh CASE DIR ENVMAP}")"
export SLURM_CONF="$T/slurm.conf"
# shellcheck source=tests/slurm/common.sh
source "$here/common.sh"
[[ -f "$T/envmap" ]] || skip "no cluster in $T (Slurm.ClusterStart skipped or failed)"
[[ "$(sinfo -h -N -o %T 2>/dev/null)" == idle ]] || fail "the node is not idle: $(sinfo -N 2>&1)"

W="$T/work"
cd "$W"
on_exit() {
    local rc=$?
    if ((rc != 0)); then
        echo "--- slurmctld.log (tail)"; tail -20 "$T/log/slurmctld.log" 2>/dev/null
        echo "--- slurmd.log (tail)"; tail -20 "$T/log/slurmd.log" 2>/dev/null
        for f in "$T/log/$case_name"-*.out; do [[ -s "$f" ]] && { echo "--- $f"; cat "$f"; }; done
        # A failed case leaves no job behind for the next one.
        scancel --quiet --user=root 2>/dev/null || true
    fi
    exit $rc
}
trap on_exit EXIT

# One task per CPU: two tasks of an array run at once on this node, in one folder.
submit() {
    sbatch --parsable --chdir="$W" --cpus-per-task=1 -o "$T/log/$case_name-%A_%a.out" "$@"
}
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
# Waits until task ARRAY_TASK (e.g. 12_2) of an array is writing: a temporary in DIR belongs
# to one of its processes. Prints that temporary.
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

case_arrays() {  # indices from 0 and from 1
    local first out reports id r f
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
}

case_cancel() {  # SIGTERM one task mid-write, then resubmit that index
    local out=out_cancel reports=reports_cancel job before r done_again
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
}

case_kill() {  # SIGKILL a task mid-write: the temporary stays, the rerun removes it and says so
    local out=out_kill reports=reports_kill job tmp
    rm -rf "$out" "$reports"
    mkdir -p "$out" "$reports"
    # 1024-px faces: their write (about 0.5 s) is wider than the time from seeing the
    # temporary to the SIGKILL arriving (squeue, scontrol listpids, scancel: 0.1-0.3 s, more
    # on a loaded machine); at 384 px the write sometimes finished first. Only task 1 of the
    # four runs: the others would only add time.
    manifest m_kill.json "big/*.exr" "$out/{stem}.exr" 1024
    job=$(submit --array=1 --export=ALL,ENVMAP="$envmap",MANIFEST=m_kill.json,REPORTS="$reports" shard.sh)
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
    local jobs
    jobs=$(json_count "$reports/shard-1.json" '"status": ')
    ((jobs > 0)) || fail "the rerun's report lists no job"
    [[ $(complete_outputs "$out") == "$jobs" ]] || fail "not shard 1's $jobs outputs after the rerun"
    grep -q "removed a temporary left by a process that no longer exists" "$reports/shard-1.json" \
        || fail "the rerun's report does not say it removed the stale temporary"
    grep -q "$(basename "$tmp")" "$reports/shard-1.json" || fail "the report does not name $tmp"
    step "resubmitted --array=1: removed the stale temporary and said so"
}

case_merge() {  # a merge step after the array, with one bad input among good ones
    local out=out_merge reports=reports_merge job merge merge_status s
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
}

case_shared() {  # two tasks on one node writing one output in one folder
    local round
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
}

case "$case_name" in
    arrays | cancel | kill | merge | shared) "case_$case_name" ;;
    *) echo "cases.sh: unknown case $case_name" >&2; exit 2 ;;
esac
echo "PASS: SLURM $case_name in $((SECONDS - t0)) s"
