#!/usr/bin/env bash
# ovallab against LAMMPS on this machine, side by side: the sheared 8192-grain packing of
# engine_bench, as disks in LAMMPS (gran/hooke/history, 1 and 2 MPI ranks) and as ovals
# (AR 1.43) and disks in ovallab (1 and 2 threads). The programs take turns, ROUNDS times,
# so the machine's drift hits all alike; prints each one's median particle-steps per second.
# Before and after a change, in the same run: OLD=an engine_bench built from the parent commit
# (bench/lammps/old_bench.sh REV builds one) adds its ovals and disks to every round.
# ovallab's rows are the engine as a scene runs it by default (energy budget on); one more row
# has it off (`[output] energy_budget = false`, OVALLAB_ENERGY_BUDGET=0).
#   apt-get install -y lammps    # Debian's LAMMPS, with the GRANULAR package and Open MPI
#   [OLD=/path/to/old/engine_bench] bash bench/lammps/compare.sh [ROUNDS [STEPS]]
set -euo pipefail
cd "$(dirname "$0")/../.."
source bench/lib.sh
rounds=${1:-5} steps=${2:-2000}
bench=build/bench/engine_bench
command -v lmp >/dev/null || { echo "LAMMPS is missing: apt-get install -y lammps" >&2; exit 2; }
[ -x "$bench" ] || { echo "$bench is missing: cmake --build build --target engine_bench" >&2; exit 2; }
# each binary keeps its prepared states in its own directory: checkpoint formats differ
# between versions (preparing is deterministic, so every binary times the same state)
cache_of() { echo "${TMPDIR:-/tmp}/ovallab_lammps_compare/$(md5sum "$1" | cut -c1-12)"; }
work=$(cache_of "$bench")
mkdir -p "$work"
"$bench" 10 1 1 "$work/disks" "$work/disks.data" >/dev/null   # prepares the packing once
"$bench" 10 1 1.43 "$work/ovals" >/dev/null
old=${OLD:-}
if [ -n "$old" ]; then
  [ -x "$old" ] || { echo "OLD=$old is not an engine_bench" >&2; exit 2; }
  mkdir -p "$(cache_of "$old")"
  ln -sfn "$(cache_of "$old")" "$work/old"
  "$old" 10 1 1 "$work/old/disks" >/dev/null
  "$old" 10 1 1.43 "$work/old/ovals" >/dev/null
fi
# the skin as ovallab's: 0.3 of the mean radius
skin=$(awk '/Atoms/ {on = 1; next} on && NF == 7 {s += $3 / 2; n++} END {printf "%.6g", 0.3 * s / n}' "$work/disks.data")

declare -A r
lammps() {  # ranks -> particle-steps/s
  local np=$1
  mpirun --allow-run-as-root --oversubscribe -np "$np" lmp -in bench/lammps/in.disk_shear \
    -var data "$work/disks.data" -var steps "$steps" -var skin "$skin" -log none 2>/dev/null |
    awk '/^Loop time of/ {printf "%.4g", $12 * $9 / $4}'
}
ovallab() {  # aspect cache [binary] -> "rate1 rate2"
  "${3:-$bench}" "$steps" 1 "$1" "$work/$2" | sed -n 's/^threads [12]: median \([^ ]*\).*/\1/p' | tr '\n' ' '
}
for ((k = 0; k < rounds; ++k)); do
  r[lmp1]+="$(lammps 1) "
  r[lmp2]+="$(lammps 2) "
  read -r a b <<<"$(ovallab 1.43 ovals)"; r[oval1]+="$a "; r[oval2]+="$b "
  read -r a b <<<"$(ovallab 1 disks)"; r[disk1]+="$a "; r[disk2]+="$b "
  read -r a b <<<"$(OVALLAB_ENERGY_BUDGET=0 ovallab 1.43 ovals)"; r[nob1]+="$a "; r[nob2]+="$b "
  if [ -n "$old" ]; then
    read -r a b <<<"$(ovallab 1.43 old/ovals "$old")"; r[old_oval1]+="$a "; r[old_oval2]+="$b "
    read -r a b <<<"$(ovallab 1 old/disks "$old")"; r[old_disk1]+="$a "; r[old_disk2]+="$b "
  fi
done
declare -A m
keys="lmp1 lmp2 oval1 oval2 disk1 disk2 nob1 nob2"
[ -n "$old" ] && keys+=" old_oval1 old_oval2 old_disk1 old_disk2"
for key in $keys; do m[$key]=$(echo "${r[$key]}" | median); done
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.2f", a / b}'; }
echo "8192 grains sheared, median of $rounds runs of $steps steps each, $(nproc) hardware threads"
printf '%-34s %12s %12s\n' "" "1 core" "2 cores"
printf '%-34s %12s %12s\n' "LAMMPS disks (MPI ranks)" "${m[lmp1]}" "${m[lmp2]}"
printf '%-34s %12s %12s\n' "ovallab ovals AR 1.43 (threads)" "${m[oval1]}" "${m[oval2]}"
printf '%-34s %12s %12s\n' "ovallab disks (threads)" "${m[disk1]}" "${m[disk2]}"
printf '%-34s %12s %12s\n' "ovallab ovals, no energy budget" "${m[nob1]}" "${m[nob2]}"
if [ -n "$old" ]; then
  printf '%-34s %12s %12s\n' "before: ovals (OLD)" "${m[old_oval1]}" "${m[old_oval2]}"
  printf '%-34s %12s %12s\n' "before: disks (OLD)" "${m[old_disk1]}" "${m[old_disk2]}"
fi
printf '%-34s %12s %12s\n' "ovallab ovals / LAMMPS disks" "$(ratio "${m[oval1]}" "${m[lmp1]}")" "$(ratio "${m[oval2]}" "${m[lmp2]}")"
printf '%-34s %12s %12s\n' "ovallab disks / LAMMPS disks" "$(ratio "${m[disk1]}" "${m[lmp1]}")" "$(ratio "${m[disk2]}" "${m[lmp2]}")"
printf '%-34s %12s %12s\n' "ovals, no budget / LAMMPS disks" "$(ratio "${m[nob1]}" "${m[lmp1]}")" "$(ratio "${m[nob2]}" "${m[lmp2]}")"
if [ -n "$old" ]; then
  printf '%-34s %12s %12s\n' "before: ovals / LAMMPS disks" "$(ratio "${m[old_oval1]}" "${m[lmp1]}")" "$(ratio "${m[old_oval2]}" "${m[lmp2]}")"
  printf '%-34s %12s %12s\n' "ovals after / before" "$(ratio "${m[oval1]}" "${m[old_oval1]}")" "$(ratio "${m[oval2]}" "${m[old_oval2]}")"
  printf '%-34s %12s %12s\n' "disks after / before" "$(ratio "${m[disk1]}" "${m[old_disk1]}")" "$(ratio "${m[disk2]}" "${m[old_disk2]}")"
fi
