use ftofc_runtime::ftofc;

#[ftofc(p = 9)]
pub struct Loop;

fn main() {}
