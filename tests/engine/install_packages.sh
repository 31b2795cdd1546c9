#!/usr/bin/env bash
# Installs the npm packages the engine tests use (package.json, versions pinned by
# package-lock.json) into JS_DIR, from the npm registry, once per lock file: a no-op when
# JS_DIR already holds this lock's packages. CTest runs it as the engine tests' fixture.
#   install_packages.sh JS_DIR
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
dir="$1"
mkdir -p "$dir"
if [[ -d "$dir/node_modules" ]] && cmp -s "$here/package-lock.json" "$dir/.installed-lock"; then
    exit 0
fi
# Node.js trusts only its own CA list; the system's bundle too when there is one (machines
# whose egress goes through a TLS proxy trust its CA there, as apt and curl do).
if [[ -z "${NODE_EXTRA_CA_CERTS:-}" && -f /etc/ssl/certs/ca-certificates.crt ]]; then
    export NODE_EXTRA_CA_CERTS=/etc/ssl/certs/ca-certificates.crt
fi
cp "$here/package.json" "$here/package-lock.json" "$dir/"
(cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
cp "$here/package-lock.json" "$dir/.installed-lock"
