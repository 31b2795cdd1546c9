#!/usr/bin/env bash
# Runs the README's two quick-start commands, read from README.md as written there, each
# in its own throwaway minimal Debian 12 (debootstrap --variant=minbase bookworm) that
# holds nothing but a fresh clone of this repository's HEAD (and, read-only, the shared
# test material beside the project root when there is one): what a newcomer's machine
# sees. Packages the developers' machines happen to have cannot hide a missing install
# step here. The test command runs the whole suite there.
#
#   fresh-machine-check.sh [--no-cache] [--quick-only] [--keep-log DIR]
#
# The debootstrap base is cached as a tarball in $ENVMAP_FRESH_CACHE (default
# /var/cache/envmap-fresh) and reused; --no-cache builds it from nothing (and refreshes
# the cache). The mirror and the apt sources are the host's own Debian entries. Needs
# root (chroot); mounts only /proc, /sys (with its cgroup mounts, as a booted machine has
# them) and the shared material in each chroot, and unmounts everything under its work
# folder before deleting it, never deleting across a mount point.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
use_cache=1
quick_only=0
logdir=""
while (($#)); do
    case "$1" in
        --no-cache) use_cache=0 ;;
        --quick-only) quick_only=1 ;;
        --keep-log) logdir="$2"; shift ;;
        *) echo "usage: $0 [--no-cache] [--quick-only] [--keep-log DIR]" >&2; exit 2 ;;
    esac
    shift
done
if [[ $(id -u) -ne 0 ]]; then
    echo "fresh-machine-check: needs root (it uses debootstrap and chroot)" >&2
    exit 2
fi

# --- the commands, from the README's quick start: its first ```sh block ---
mapfile -t commands < <(awk '
    /^## Quick start/ { inside = 1; next }
    inside && /^## / { exit }
    inside && /^```sh/ { block = 1; next }
    block && /^```/ { exit }
    block && NF && $1 !~ /^#/ { print }
' "$root/README.md")
if ((${#commands[@]} != 2)); then
    echo "fresh-machine-check: README.md's quick start should hold two commands in its first sh" \
         "block, found ${#commands[@]}" >&2
    exit 1
fi

# --- the host's Debian mirror (deb822 .sources or one-line .list entries) ---
mirror=$(awk '/^URIs:/ && !m { m = $2 } /^Suites:/ && $0 ~ /[ \t]bookworm([ \t]|$)/ && m { print m; exit }
              /^Types:/ { m = "" }' /etc/apt/sources.list.d/*.sources 2>/dev/null || true)
if [[ -z "$mirror" ]]; then
    mirror=$(awk '$1 == "deb" && $3 == "bookworm" { print $2; exit }' \
                 /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null || true)
fi
mirror=${mirror:-http://deb.debian.org/debian}

if ! command -v debootstrap >/dev/null; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap >/dev/null
fi

work=$(mktemp -d /var/tmp/envmap-fresh.XXXXXX)
cache="${ENVMAP_FRESH_CACHE:-/var/cache/envmap-fresh}"
base_tar="$cache/bookworm-minbase-$(printf '%s' "$mirror" | md5sum | cut -c1-8).tar"

package_totals() {  # "count MiB" of the packages installed in the chroot $1
    chroot "$1" dpkg-query -W -f='${Installed-Size}\n' |
        awk '{ n++; s += $1 } END { printf "%d %d\n", n, s / 1024 }'
}
mounts_under() {  # mount points at or below $1, deepest first
    awk -v p="$1" '$2 == p || index($2, p "/") == 1 { print $2 }' /proc/self/mounts | sort -r
}
stop_chroot() {  # kill what still runs inside the chroot $1, then unmount under it
    local dir="$1" pid round found
    for round in 1 2 3 4 5; do  # again, for children forked while the first were killed
        found=0
        for pid in /proc/[0-9]*; do
            if [[ "$(readlink "$pid/root" 2>/dev/null)" == "$dir" ]]; then
                kill -KILL "${pid#/proc/}" 2>/dev/null && found=1
            fi
        done
        ((found)) || break
        sleep 1
    done
    local m
    for m in $(mounts_under "$dir"); do
        umount "$m" 2>/dev/null || umount -l "$m"
    done
}
pids=()
cleanup() {
    local status=$?
    local d pid
    for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
    for d in "$work"/machine-*; do
        [[ -d "$d" ]] && stop_chroot "$d"
    done
    if [[ -n "$(mounts_under "$work")" ]]; then
        echo "fresh-machine-check: still mounted under $work, not deleting it:" $(mounts_under "$work") >&2
        exit 1
    fi
    rm -rf --one-file-system "$work"
    exit "$status"
}
trap cleanup EXIT
# set -e stops on any failing step; say which, so the check never fails without a word.
trap 'echo "fresh-machine-check: stopped at line $LINENO: $BASH_COMMAND" >&2' ERR
trap 'exit 130' INT TERM

started=$SECONDS
if ((use_cache)) && [[ -f "$base_tar" ]]; then
    echo "fresh-machine-check: debootstrap base from the cache ($base_tar)"
else
    echo "fresh-machine-check: debootstrap --variant=minbase bookworm from $mirror"
    t=$SECONDS
    debootstrap --variant=minbase bookworm "$work/base" "$mirror" >"$work/debootstrap.log" 2>&1 || {
        tail -20 "$work/debootstrap.log" >&2
        exit 1
    }
    mkdir -p "$cache"
    tar -C "$work/base" -cf "$base_tar.tmp.$$" . && mv "$base_tar.tmp.$$" "$base_tar"
    rm -rf --one-file-system "$work/base"
    echo "fresh-machine-check: base made in $((SECONDS - t)) s"
fi

# One machine per command, both at once: each must stand alone on a new machine, and their
# first minutes are apt (network and disk) while the other compiles.
# --quick-only: the quick start's machine alone (a few minutes: a change to the set-up).
run_machine() {
    local i="$1" cmd="${commands[$1]}" dir="$work/machine-$1"
    mkdir "$dir"
    tar -C "$dir" -xf "$base_tar"
    # The host's Debian sources (main, updates, security), as a fresh install has them.
    rm -f "$dir/etc/apt/sources.list"
    local f
    for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.sources /etc/apt/sources.list.d/*.list; do
        [[ -f "$f" ]] && grep -q "debian" "$f" && cp "$f" "$dir$f"
    done
    cp /etc/resolv.conf "$dir/etc/resolv.conf" 2>/dev/null || true
    # The machine's network trust, as its resolver: where egress goes through a TLS proxy,
    # every machine of the kind trusts its CA (the system bundle; Node.js reads it through
    # NODE_EXTRA_CA_CERTS). Not a package: a fresh Debian without such a proxy needs none.
    # Its local CAs too, which update-ca-certificates adds back when a package rebuilds it.
    if [[ -f /etc/ssl/certs/ca-certificates.crt ]]; then
        mkdir -p "$dir/etc/ssl/certs" "$dir/usr/local/share/ca-certificates"
        cp /etc/ssl/certs/ca-certificates.crt "$dir/etc/ssl/certs/"
        cp -r /usr/local/share/ca-certificates/. "$dir/usr/local/share/ca-certificates/" 2>/dev/null || true
    fi
    git clone -q "$root" "$dir/root/envmap"
    mount -t proc proc "$dir/proc"
    # /sys with its cgroup mounts, as every booted machine has them (slurmd will not start
    # without a cgroup filesystem). A slave copy: unmounting it never touches the host's.
    mount --rbind /sys "$dir/sys"
    mount --make-rslave "$dir/sys"
    # The shared test material beside the project root (real maps, bad inputs), read-only,
    # where the host's CI has it: without it the tests that read it skip.
    if [[ -d "$root/../shared" ]]; then
        mkdir -p "$dir/root/shared"
        mount --bind "$root/../shared" "$dir/root/shared"
        mount -o remount,bind,ro "$dir/root/shared"
    fi
    local n_base mib_base n_after mib_after
    read -r n_base mib_base < <(package_totals "$dir")
    local log="$work/command-$i.log"
    echo "fresh-machine-check: [$((i + 1))/2] $cmd"
    local t=$SECONDS rc=0
    chroot "$dir" /usr/bin/env -i HOME=/root LANG=C.UTF-8 TERM=dumb \
        PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
        /bin/bash -c "cd /root/envmap && $cmd" >"$log" 2>&1 || rc=$?
    local elapsed=$((SECONDS - t))
    # What the command cost the machine: packages (apt keeps the .debs it fetched), the
    # space they take once installed (dpkg's Installed-Size), and the build folder.
    read -r n_after mib_after < <(package_totals "$dir")
    local fetched build_mib
    fetched=$(du -sm "$dir/var/cache/apt/archives" | cut -f1)
    build_mib=$(du -sm "$dir/root/envmap/build" 2>/dev/null | cut -f1 || echo 0)
    local cost="$((n_after - n_base)) packages, ${fetched} MiB fetched, $((mib_after - mib_base)) MiB installed, build folder ${build_mib} MiB"
    if ((rc == 0)); then
        echo "fresh-machine-check: [$((i + 1))/2] passed in ${elapsed} s ($cost)"
        # The test command's pass count, the tests that did not run (skipped: something
        # this machine lacks) and the slowest, for the budget (docs/testing.md).
        if ((i == 1)); then
            awk '/tests passed/ { print } /^The following tests did not run/ { list = 1; print; next }
                 list && /^[ \t]+[0-9]+ - / { print; next } { list = 0 }' "$log" |
                sed 's/^/fresh-machine-check:     /'
            { grep -E "^ *[0-9]+/[0-9]+ Test +#" "$log" || true; } |
                sed -E 's/.*Test +#[0-9]+: ([^ ]+) .* ([0-9.]+) sec$/\2 s  \1/' | sort -rn |
                head -5 | sed 's/^/fresh-machine-check:     slowest: /'
        fi
    else
        echo "fresh-machine-check: [$((i + 1))/2] FAILED (exit $rc) after ${elapsed} s; its last lines:" >&2
        tail -40 "$log" >&2
    fi
    [[ -n "$logdir" ]] && mkdir -p "$logdir" && cp "$log" "$logdir/"
    stop_chroot "$dir"
    if [[ -n "$(mounts_under "$dir")" ]]; then
        echo "fresh-machine-check: still mounted under $dir, not deleting it" >&2
        return 1
    fi
    rm -rf --one-file-system "$dir"
    return "$rc"
}

for i in "${!commands[@]}"; do
    ((quick_only && i > 0)) && break
    run_machine "$i" &
    pids+=($!)
done
failed=0
for pid in "${pids[@]}"; do
    wait "$pid" || failed=1
done
echo "fresh-machine-check: done in $((SECONDS - started)) s"
exit "$failed"
