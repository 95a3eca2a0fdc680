use ftofc_runtime::ftofc;

#[ftofc(p = 2)]
pub struct Loop {
    x: f64,
}

fn main() {}
