#!/usr/bin/env bash
# Runs the command when node and npm are installed; else skips (77), or fails when
# ENVMAP_REQUIRE_PEERS=1 (the test command installed them, so their absence is a bug).
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    if [[ "${ENVMAP_REQUIRE_PEERS:-0}" == 1 ]]; then
        echo "node and npm are required (ENVMAP_REQUIRE_PEERS=1) but missing" >&2
        exit 1
    fi
    echo "node or npm missing: skipped" >&2
    exit 77
fi
exec "$@"
