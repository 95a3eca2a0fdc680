#!/usr/bin/env bash
# Behaviour snapshot: every CLI output that a refactoring must keep byte-identical.
# Runs design (report, JSON; both searches), check, simulate (metrics + CSV) and a small sweep
# over every spec in specs/ (invalid ones: stderr and exit code) and over generated variants
# (p = 1..8, m = 0/2, rk4, noise), writing one file per command into OUT.
# Usage: scripts/golden.sh OUT [BIN]   then   diff -r OUT_before OUT_after
set -uo pipefail
OUT=${1:?usage: scripts/golden.sh OUT [BIN]}
cd "$(dirname "$0")/.."
# shellcheck source=scripts/lib/target-dir.sh
. scripts/lib/target-dir.sh
BIN=${2:-}
if [ -z "$BIN" ]; then
  cargo build --release -q -p ftofc-design || exit 2
  TARGET_DIR=$(cargo_target_dir) || exit 2
  BIN="$TARGET_DIR/release/ftofc-design"
fi
BIN=$(realpath "$BIN")
mkdir -p "$OUT"; OUT=$(realpath "$OUT")
ROOT=$(pwd)
rm -rf "$OUT/var"; mkdir -p "$OUT/var"; ln -sfn "$ROOT/specs" "$OUT/specs"
VAR="$OUT/var"
for p in 1 2 3 4 5 6 8; do
  for m in 0 2; do
    x0=$(python3 -c "print(', '.join(['0.5']*$p))")
    cat > "$VAR/var-p$p-m$m.toml" <<T
name = "var-p$p-m$m"
p = $p
m = $m
dt = 1e-4
[observer]
T = 1.0
bandwidth = $((4 + p))
sigma_S = 0.5
[controller]
T = 2.0
bandwidth = 2.0
k2 = 1.5
theta = 30.0
phi = 0.01
u_min = -80.0
u_max = 80.0
[plant]
model = "chain"
x0 = [$x0]
t_final = 1.0
integrator = "$( [ $m = 2 ] && echo rk4 || echo euler )"
disturbance = { kind = "sine", amplitude = 0.5, frequency = 2.0, phase = 0.3 }
noise = { kind = "band_limited_white", power = 1e-8, sample_time = 1e-3, seed = 7 }
[sweep]
x0_spread = [$x0]
gain_range = [0.9, 1.1]
T
  done
done
run() { # name, command...
  local name=$1; shift
  ( cd "$OUT" && "$@" >"$name.out" 2>"$name.err"; echo $? >"$name.rc" )
}
cd "$OUT"
# Relative spec paths (run from OUT): the reports echo the path, which must not differ.
specs=$(ls specs/*.toml specs/paper/*.toml var/*.toml)
for s in $specs; do
  n=$(basename "$s" .toml)
  run "$n.design" "$BIN" design "$s"
  run "$n.json" "$BIN" design "$s" --json
  run "$n.sdp" "$BIN" design "$s" --json --search sdp
  run "$n.sim" "$BIN" simulate "$s" --csv "$n.sim.csv" --every 50 --allow-invalid
  case $n in var-p[1248]-m0|example1-sweep|example1-jitter)
    run "$n.sweep" "$BIN" sweep "$s" --runs 6 --seed 3 --threads 2 --csv "$n.sweep.csv";;
  esac
done
for s in specs/invalid/*.toml; do
  n=invalid-$(basename "$s" .toml)
  run "$n.check" "$BIN" check "$s"
  run "$n.json" "$BIN" design "$s" --json
done
# Design documents: one written by `design --out` re-checked, and the bad ones (tampered,
# wrong digest, wrong lengths), each with its stdout and exit code.
run "document-example1.design" "$BIN" design specs/example1.toml --out var/example1.json
run "document-example1.check" "$BIN" check var/example1.json
for s in specs/invalid/documents/*.json; do
  run "invalid-document-$(basename "$s" .json).check" "$BIN" check "$s"
done
run "check-all" "$BIN" check specs
run "default" "$BIN"
rm -f "$OUT/specs"
echo "snapshot in $OUT: $(ls "$OUT" | wc -l) files"
