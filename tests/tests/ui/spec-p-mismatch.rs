use ftofc_runtime::ftofc;

#[ftofc(p = 3, spec = "specs/example1.toml")]
pub struct Loop;

fn main() {}
