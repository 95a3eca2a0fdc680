use ftofc_runtime::ftofc;

// specs/ui/tiny-phi.toml is written by tests/ui.rs: phi = 1e-39, so 1/phi = 1e39 would
// overflow f32. The spec rule (phi = 0 or phi >= 1e-12) refuses it on the attribute, for
// f32 and f64 alike; `new()` can never fall back to an inert controller.
#[ftofc(p = 2, float = f32, spec = "specs/ui/tiny-phi.toml")]
pub struct Loop;

fn main() {}
