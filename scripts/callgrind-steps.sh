#!/usr/bin/env bash
# Instructions per step (valgrind callgrind `Ir`) of the setpoint and measured-period variants
# (issue 14): the generated code (f64 and f32, p = 2 and 4), the hand-written scalar reference
# (benches/support/impls.rs, fed y - r) and ladrc-no-std 0.2's second-order update,
# update_with_trajectory, update_with_period (f32), in one release build. Deterministic: the
# count does not depend on the machine's load. Per-step cost = (Ir(N steps) - Ir(0 steps)) / N;
# the `inputs/*` rows are the loop computing the inputs alone (included in the other rows).
# Usage: scripts/callgrind-steps.sh [N=200000] [VARIANT-REGEX]   (not part of .ci/run)
set -euo pipefail
N=${1:-200000}
ONLY=${2:-.}
cd "$(dirname "$0")/.."
# shellcheck source=scripts/lib/callgrind.sh
. scripts/lib/callgrind.sh
# shellcheck source=scripts/lib/target-dir.sh
. scripts/lib/target-dir.sh
command -v valgrind >/dev/null || { echo "valgrind not installed (apt-get install -y valgrind)" >&2; exit 2; }
# No `spec` feature: the designs are built from parts, so the design library is not built.
cargo build --release -q -p ftofc-runtime --no-default-features --example callgrind_setpoint
BIN="$(cargo_target_dir)/release/examples/callgrind_setpoint"
echo "valgrind $(valgrind --version | sed 's/valgrind-//'), N = $N, $(rustc --version)"
printf '| %s | %s |\n|---|---|\n' variant "Ir/step"
"$BIN" list | grep -E -- "$ONLY" | while IFS= read -r v; do
  printf '| %s | %s |\n' "$v" "$(per_step "$BIN" "$v" "$N")"
done
