#!/usr/bin/env bash
# Instructions per `step` (callgrind Ir) of the generated code vs hand-written scalar vs
# nalgebra DMatrix, p = 2 and p = 4. Per-step cost = (Ir(N steps) - Ir(0 steps)) / N.
# Usage: scripts/callgrind-step.sh [N=200000]
set -euo pipefail
N=${1:-200000}
cd "$(dirname "$0")/.."
# shellcheck source=scripts/lib/callgrind.sh
. scripts/lib/callgrind.sh
# shellcheck source=scripts/lib/target-dir.sh
. scripts/lib/target-dir.sh
# No `spec` feature: the bench needs no compile-time design, so the design library is not built.
cargo build --release -q -p ftofc-runtime --no-default-features --example callgrind_step --example step_probe
BIN="$(cargo_target_dir)/release/examples/callgrind_step"
# No panic path in the generated step: the release machine code of `Gen2::step`, `Gen4::step`
# (p = 1, 2, 4, 8, f32; out-of-line copies in examples/step_probe.rs) contains no call or jump into a panic function (the
# optimizer keeps every reachable panic as such a call).
dis=$(mktemp)
objdump -d --no-show-raw-insn -C "${BIN%/*}/step_probe" > "$dis"
found=0
while IFS= read -r name; do
  found=$((found + 1))
  body=$(awk -v h="$name" 'substr($0, length($0) - length(h) + 1) == h { on = 1; next }
    on && /^$/ { exit } on { print }' "$dis")
  calls=$(printf '%s\n' "$body" | grep -E '\s(call|jmp)\s.*<' | sed 's/.*</</' \
    | grep -v -F "${name%>:}+" | sort -u || true)
  if printf '%s\n' "$calls" | grep -qi panic; then
    echo "panic path in $name:" >&2; printf '%s\n' "$calls" >&2; exit 1
  fi
  printf 'no panic: %s (%d instructions; calls/jumps out of it: %s)\n' "$name" \
    "$(printf '%s\n' "$body" | grep -c .)" "$(printf '%s' "$calls" | tr '\n' ' ')"
done < <(grep -E '^[0-9a-f]+ <(step_probe::generated_step_p[0-9f]+|.*step_probe::Probe[0-9f]+>::step)>:$' "$dis" | sed 's/^[0-9a-f]* //')
rm -f "$dis"
[ "$found" -ge 5 ] || { echo "step symbols not found" >&2; exit 1; }
printf '%-10s %12s\n' variant "Ir/step"
for v in gen2 scalar2 nalgebra2 gen4 scalar4 nalgebra4; do
  printf '%-10s %12s\n' "$v" "$(per_step "$BIN" "$v" "$N")"
done
