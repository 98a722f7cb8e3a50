#!/usr/bin/env bash
# The first start on a fresh Debian 12, timed: a debootstrap chroot of bookworm with what a new
# build machine has (g++, cmake, git, python3), a clean clone of this checkout's HEAD, then the
# quick start's steps timed apart (apt, build, run), and with --tests the test command after it.
#   sudo bash bench/fresh_quickstart.sh [--tests] [ROOT]      (ROOT: default /tmp/ovallab_fresh)
# Needs root, debootstrap and a Debian mirror. BASE_TAR=file reuses (or, if missing, saves) the
# debootstrapped base, so that only the project's own packages are timed on a rerun.
set -euo pipefail
tests=0
[ "${1:-}" = --tests ] && { tests=1; shift; }
root=${1:-/tmp/ovallab_fresh}
repo=$(cd "$(dirname "$0")/.." && pwd)
mirror=${MIRROR:-http://deb.debian.org/debian}
rm -rf "$root" && mkdir -p "$root"
if [ -n "${BASE_TAR:-}" ] && [ -f "$BASE_TAR" ]; then
  tar -xf "$BASE_TAR" -C "$root"
else
  debootstrap --variant=minbase bookworm "$root" "$mirror"
  chroot "$root" bash -c 'apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q g++ cmake git python3 ca-certificates && apt-get clean'
  [ -n "${BASE_TAR:-}" ] && tar -cf "$BASE_TAR" -C "$root" .
fi
mount -t proc proc "$root/proc"; mount --bind /dev "$root/dev"
trap 'umount "$root/proc" "$root/dev" 2>/dev/null || true' EXIT
git clone -q "$repo" "$root/root/ovallab"
cp /etc/resolv.conf "$root/etc/resolv.conf"
chroot "$root" env TESTS="$tests" bash -c '
set -euo pipefail
cd /root/ovallab
now() { date +%s; }
t0=$(now); bash tools/install-deps.sh > /tmp/apt.log 2>&1
t1=$(now)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOVALLAB_TESTS=OFF > /tmp/build.log
cmake --build build -j"$(nproc)" --target lab >> /tmp/build.log 2>&1
t2=$(now); build/app/ovallab run assets/scenes/quick.toml --out out/quick --quiet
t3=$(now)
echo "quick start on $(nproc) cores: apt $((t1 - t0)) s, build $((t2 - t1)) s, run $((t3 - t2)) s, total $((t3 - t0)) s"
ls out/quick/figures | tr "\n" " "; echo
if [ "$TESTS" = 1 ]; then
  t4=$(now); rc=0; bash tools/test.sh > /tmp/test.log 2>&1 || rc=$?
  t5=$(now); tail -20 /tmp/test.log
  echo "test command: $((t5 - t4)) s, exit $rc"
fi
'
