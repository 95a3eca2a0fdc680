#!/usr/bin/env bash
# Cold release build cost of a minimal user crate of the runtime (`#[ftofc(p = 3)]` with feature
# `std`) against a crate depending only on syn (full), quote, proc-macro2, serde (derive) and
# serde_json: each built once with its own empty target directory, offline, from the local
# registry cache. Prints both wall times and their ratio (docs/PERFORMANCE.md).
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

build() {
    local dir="$1" start end
    start=$(date +%s.%N)
    (cd "$dir" && CARGO_TARGET_DIR="$dir/target" cargo build --release --offline --quiet)
    end=$(date +%s.%N)
    echo "$end - $start" | bc
}

user=$(build "$work/user")
baseline=$(build "$work/baseline")
printf 'user crate (#[ftofc(p = 3)], feature std): %6.1f s\n' "$user"
printf 'baseline (syn, quote, proc-macro2, serde, serde_json): %6.1f s\n' "$baseline"
printf 'ratio: %.2f\n' "$(echo "$user / $baseline" | bc -l)"
