use ftofc_runtime::ftofc;

#[ftofc(p = 2, float = f16)]
pub struct Loop;

fn main() {}
