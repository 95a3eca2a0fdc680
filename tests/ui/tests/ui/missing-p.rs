use ftofc_runtime::ftofc;

#[ftofc(float = f32)]
pub struct Loop;

fn main() {}
