# Shell pieces the bench scripts share: source "$(dirname "$0")/lib.sh" (or bench/lib.sh from
# the checkout's root).

# the median of the numbers in a space-separated list on stdin
median() { tr ' ' '\n' | grep . | sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }

# write the paper's AR 1.43 scene cut to its first shear cycle, named NAME, to FILE (run from
# the checkout's root); stops if the cut did not take
ar143_one_cycle() {  # FILE NAME
  sed -e 's/^cycles = 3/cycles = 1/' -e "s/^name = \"AR 1.43\"/name = \"$2\"/" assets/scenes/paper_ar143.toml > "$1"
  grep -q '^cycles = 1' "$1"
}
