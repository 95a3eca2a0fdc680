#!/usr/bin/env bash
# Instructions per `step` (callgrind Ir) of the generated code vs hand-written scalar vs
# nalgebra DMatrix, p = 2 and p = 4. Per-step cost = (Ir(N steps) - Ir(0 steps)) / N.
# Usage: scripts/callgrind-step.sh [N=200000]
set -euo pipefail
N=${1:-200000}
cd "$(dirname "$0")/.."
cargo build --release -q -p ftofc-runtime --example callgrind_step
BIN="${CARGO_TARGET_DIR:-target}/release/examples/callgrind_step"
ir() {
  local out; out=$(mktemp)
  valgrind --tool=callgrind --callgrind-out-file="$out" "$BIN" "$1" "$2" >/dev/null 2>&1
  callgrind_annotate "$out" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}'
  rm -f "$out"
}
printf '%-10s %12s\n' variant "Ir/step"
for v in gen2 scalar2 nalgebra2 gen4 scalar4 nalgebra4; do
  base=$(ir "$v" 0); full=$(ir "$v" "$N")
  awk -v v="$v" -v a="$base" -v b="$full" -v n="$N" 'BEGIN { printf "%-10s %12.1f\n", v, (b - a) / n }'
done
