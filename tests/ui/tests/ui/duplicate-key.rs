use ftofc_runtime::ftofc;

#[ftofc(p = 2, p = 3)]
pub struct Loop;

fn main() {}
