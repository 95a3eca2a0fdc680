use ftofc_runtime::ftofc;

// specs/ui/broken.toml is written by tests/ui.rs: TOML without [observer].
#[ftofc(p = 2, spec = "specs/ui/broken.toml")]
pub struct Loop;

fn main() {}
