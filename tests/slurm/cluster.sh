#!/usr/bin/env bash
# A single-node SLURM on localhost for the batch tests (tests/slurm/cases.sh): munged,
# slurmctld and slurmd from Debian 12's packages, all state under DIR, ports of its own.
#
#   cluster.sh start DIR ENVMAP   start it and make the inputs the cases share
#   cluster.sh stop DIR           stop it and delete DIR
#
# ctest runs `start` as the fixture that every Slurm.* case requires and `stop` as its
# cleanup. A watchdog started with the cluster stops it after 30 minutes if `stop` never
# comes (an interrupted ctest). Exit 77 (skipped) when SLURM or root is missing, unless
# ENVMAP_REQUIRE_PEERS=1.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
action="${1:?usage: cluster.sh start|stop DIR [ENVMAP]}"
T="${2:?usage: cluster.sh start|stop DIR [ENVMAP]}"
export SLURM_CONF="$T/slurm.conf"

stop_cluster() {
    set +e
    if [[ -f "$T/watchdog.pid" ]]; then
        kill "$(cat "$T/watchdog.pid")" 2>/dev/null
        rm -f "$T/watchdog.pid"
    fi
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
    return 0
}

if [[ "$action" == stop ]]; then
    [[ -d "$T" ]] || exit 0
    stop_cluster
    rm -rf --one-file-system "$T"
    exit 0
fi
[[ "$action" == start ]] || { echo "usage: cluster.sh start|stop DIR [ENVMAP]" >&2; exit 2; }
envmap="$(realpath "${3:?cluster.sh start needs the envmap executable}")"

# shellcheck source=tests/slurm/common.sh
source "$here/common.sh"
[[ $(id -u) -eq 0 ]] || skip "needs root to run slurmd"
for c in munged slurmctld slurmd sbatch squeue scancel scontrol sinfo srun; do
    command -v "$c" >/dev/null || skip "$c is not installed (scripts/install-deps.sh --tests)"
done

# A cluster left by an interrupted run is stopped first.
[[ -d "$T" ]] && "$0" stop "$T"
started=0
on_exit() {
    local rc=$?
    if ((rc != 0)); then
        echo "--- slurmctld.log (tail)"; tail -20 "$T/log/slurmctld.log" 2>/dev/null
        echo "--- slurmd.log (tail)"; tail -20 "$T/log/slurmd.log" 2>/dev/null
        ((started)) && "$0" stop "$T"
    fi
    exit $rc
}
trap on_exit EXIT
mkdir -p "$T"/{munge,run,state,spool,log,work}
chmod 755 "$T"  # munged wants its socket folder's parents searchable
chmod 700 "$T/munge"
started=1
host="$(hostname -s)"
port=$((20000 + ($$ % 10000) * 2))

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
# The watchdog: its own session, so that ctest does not wait for it.
setsid bash -c "sleep 1800; '$0' stop '$T'" </dev/null >/dev/null 2>&1 &
echo $! >"$T/watchdog.pid"
for _ in $(seq 150); do
    [[ "$(sinfo -h -N -o %T 2>/dev/null)" == idle ]] && break
    sleep 0.2
done
[[ "$(sinfo -h -N -o %T)" == idle ]] || fail "the node did not come up: $(sinfo -N 2>&1)"
step "cluster up: $host, ports $port-$((port + 1))"

# The inputs the cases share: small ones for the coverage runs, larger ones where a task
# must be caught mid-write.
W="$T/work"
mkdir -p "$W/small" "$W/big"
"$envmap" generate "$W/big/sky_0.exr" --size 512 --supersample 1 -q
for k in $(seq 0 15); do
    "$envmap" generate "$W/small/sky_$k.exr" --size 32 --supersample 1 --sun-azimuth $((k * 22)) -q
    ((k == 0)) || cp "$W/big/sky_0.exr" "$W/big/sky_$k.exr"
done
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
echo "$envmap" >"$T/envmap"
step "inputs made"
