use ftofc_runtime::ftofc;

// The paper's printed gains L = (0.5, 25, 5) fail Remark 4.
#[ftofc(p = 2, spec = "specs/paper/example1-printed.toml")]
pub struct Loop;

fn main() {}
