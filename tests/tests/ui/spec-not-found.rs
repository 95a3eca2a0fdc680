use ftofc_runtime::ftofc;

#[ftofc(p = 2, spec = "specs/does-not-exist.toml")]
pub struct Loop;

fn main() {}
