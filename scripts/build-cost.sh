#!/usr/bin/env bash
# Cold release build cost of a minimal user crate of the runtime (`#[ftofc(p = 3)]` with feature
# `std`) against a crate depending only on syn (full), quote, proc-macro2, serde (derive) and
# serde_json: each built once with its own empty target directory, offline, from the local
# registry cache. Prints wall and CPU times and their ratios (docs/PERFORMANCE.md).
#
#   scripts/build-cost.sh            # uses a fresh temporary directory, removed afterwards
set -euo pipefail

repo="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

mkdir -p "$work/user/src" "$work/baseline/src"
cat >"$work/user/Cargo.toml" <<TOML
[package]
name = "user"
version = "0.0.0"
edition = "2021"
publish = false

[dependencies]
ftofc-runtime = { path = "$repo/ftofc-runtime", features = ["std"] }

[workspace]
TOML
cat >"$work/user/src/lib.rs" <<'RS'
//! A minimal user of the runtime.
use ftofc_runtime::{ftofc, Design};

/// The generated observer/controller.
#[ftofc(p = 3)]
pub struct Loop;

/// Reads a design document and runs one step.
pub fn one_step(json: &str) -> Option<f64> {
    let design = Design::from_json(json).ok()?;
    Some(Loop::new(&design).ok()?.step(0.0))
}
RS
cat >"$work/baseline/Cargo.toml" <<'TOML'
[package]
name = "baseline"
version = "0.0.0"
edition = "2021"
publish = false

[dependencies]
syn = { version = "2", features = ["full"] }
quote = "1"
proc-macro2 = "1"
serde = { version = "1", features = ["derive"] }
serde_json = "1"

[workspace]
TOML
cat >"$work/baseline/src/lib.rs" <<'RS'
//! Uses each dependency once so that none is pruned.
use serde::{Deserialize, Serialize};

/// A document.
#[derive(Serialize, Deserialize)]
pub struct Doc {
    /// A number.
    pub x: f64,
}

/// Parses, quotes and re-serializes.
pub fn touch(src: &str) -> String {
    let ts: proc_macro2::TokenStream = src.parse().unwrap_or_default();
    let file = syn::parse2::<syn::File>(quote::quote!(#ts)).is_ok();
    serde_json::to_string(&Doc { x: f64::from(u8::from(file)) }).unwrap_or_default()
}
RS

# Same lockfile versions as the workspace where they overlap.
cp "$repo/Cargo.lock" "$work/user/Cargo.lock"
cp "$repo/Cargo.lock" "$work/baseline/Cargo.lock"

# Prints "wall cpu" in seconds (cpu = user + sys of cargo and everything it ran; on a shared
# machine the cpu time is the steadier of the two).
build() {
    local dir="$1"
    local TIMEFORMAT='%R %U %S'
    { time (cd "$dir" && CARGO_TARGET_DIR="$dir/target" cargo build --release --offline --quiet) ; } 2>&1 |
        tail -1 | awk '{ printf "%.1f %.1f\n", $1, $2 + $3 }'
}

read -r user_wall user_cpu < <(build "$work/user")
read -r base_wall base_cpu < <(build "$work/baseline")
printf 'user crate (#[ftofc(p = 3)], feature std):              wall %6.1f s, cpu %6.1f s\n' "$user_wall" "$user_cpu"
printf 'baseline (syn, quote, proc-macro2, serde, serde_json): wall %6.1f s, cpu %6.1f s\n' "$base_wall" "$base_cpu"
printf 'ratio user/baseline: wall %.2f, cpu %.2f\n' \
    "$(echo "$user_wall / $base_wall" | bc -l)" "$(echo "$user_cpu / $base_cpu" | bc -l)"
