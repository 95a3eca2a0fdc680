# Shared by scripts/callgrind-step.sh and scripts/callgrind-steps.sh (sourced): instruction
# counts of an example binary under valgrind's callgrind. Deterministic: the count does not
# depend on the machine's load.

# ir BIN VARIANT STEPS: the program's total instructions (`Ir`) for `BIN VARIANT STEPS`.
ir() {
  local out; out=$(mktemp)
  valgrind --tool=callgrind --callgrind-out-file="$out" "$1" "$2" "$3" >/dev/null 2>&1
  callgrind_annotate "$out" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}'
  rm -f "$out"
}

# per_step BIN VARIANT N: instructions per step, (Ir(N steps) - Ir(0 steps)) / N, one decimal.
per_step() {
  local base full
  base=$(ir "$1" "$2" 0); full=$(ir "$1" "$2" "$3")
  awk -v a="$base" -v b="$full" -v n="$3" 'BEGIN { printf "%.1f", (b - a) / n }'
}
