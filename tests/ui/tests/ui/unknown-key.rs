use ftofc_runtime::ftofc;

#[ftofc(p = 2, gain = 3)]
pub struct Loop;

fn main() {}
