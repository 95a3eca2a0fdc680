//! Helpers shared by the binary's integration tests: run `ftofc-design` from the workspace root.
// Each test crate uses a different subset of these helpers.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace root (specs are addressed relative to it).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("ftofc-design sits inside the workspace")
        .to_path_buf()
}

/// Runs the binary with `args` in the workspace root.
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ftofc-design"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("binary runs")
}

/// `(stdout, stderr)` as text.
pub fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A sweep CSV's table: its text after the identity line (`# ftofc-sweep ...`, docs/SWEEPS.md),
/// which must be there.
pub fn sweep_table(csv: &str) -> &str {
    let (id, table) = csv.split_once('\n').unwrap_or_default();
    assert!(id.starts_with("# ftofc-sweep format=1 "), "{id}");
    table
}
