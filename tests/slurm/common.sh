# Sourced by tests/slurm/cluster.sh and cases.sh: their shared words. Expects T (the
# cluster's folder) and SLURM_CONF.
t0=$SECONDS
skip() {
    if [[ "${ENVMAP_REQUIRE_PEERS:-0}" == 1 ]]; then
        echo "FAIL: $* (ENVMAP_REQUIRE_PEERS=1)" >&2
        exit 1
    fi
    echo "SKIP: $*"
    exit 77
}
fail() { echo "FAIL: $*" >&2; exit 1; }
step() { printf '== %s (%d s)\n' "$*" $((SECONDS - t0)); }
