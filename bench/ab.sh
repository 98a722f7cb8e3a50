#!/usr/bin/env bash
# Side-by-side speed of two builds of engine_bench on one prepared state: the binaries take
# turns, ROUNDS times, so that the machine's drift hits both alike. Prints each build's
# median over all rounds, for 1 and 2 threads, and the ratio B/A.
#   bench/ab.sh A/engine_bench B/engine_bench [ROUNDS [STEPS [AR]]]
set -euo pipefail
source "$(dirname "$0")/lib.sh"
a=$1 b=$2 rounds=${3:-6} steps=${4:-1000} ar=${5:-1.43}
# each build keeps its own prepared state (checkpoint formats may differ); preparing is
# deterministic, so both time the same state
cache_of() { echo "${TMPDIR:-/tmp}/ovallab_bench_ar${ar}_$(md5sum "$1" | cut -c1-12)"; }
for bin in "$a" "$b"; do "$bin" 10 1 "$ar" "$(cache_of "$bin")" >/dev/null; done
declare -A r
for ((k = 0; k < rounds; ++k)); do
  for who in a b; do
    bin=${!who}
    while read -r t rate; do r[$who$t]+="$rate "; done < <(
      "$bin" "$steps" 1 "$ar" "$(cache_of "$bin")" | sed -n 's/^threads \([12]\): median \([^ ]*\).*/\1 \2/p')
  done
done
for t in 1 2; do
  ma=$(echo "${r[a$t]}" | median) mb=$(echo "${r[b$t]}" | median)
  echo "threads $t: A $ma  B $mb  B/A $(awk -v a="$ma" -v b="$mb" 'BEGIN {printf "%.3f", b / a}') particle-steps/s, median of $rounds runs of $steps steps, AR $ar"
done
