//! A `#![no_std]` consumer of the generated code: proves `#[ftofc]` output builds without
//! `std` (the generated code names only `::core` and `::ftofc_runtime::__private`, and
//! `ftofc-runtime` is used without its `std` feature). Built by `cargo test --workspace`.
#![no_std]

use ftofc_runtime::{ftofc, Design, DesignError, DesignParts};

/// Example 1, designed and verified at compile time; `new()` takes no argument.
#[ftofc(p = 2, spec = "../../specs/example1.toml")]
pub struct Embedded;

/// A p = 3 single-precision loop whose gains come from a `const` design.
#[ftofc(p = 3, float = f32)]
pub struct Single;

/// Gains for [`Single`], validated during const evaluation (a bad value is a build error).
pub const SINGLE_DESIGN: Design = match Design::from_parts(DesignParts {
    p: 3,
    dt: 1e-3,
    t_o: 1.0,
    t_c: 1.0,
    l: &[4.0, 6.0, 4.0, 1.0],
    gain_polynomials: &[
        &[5.0, -1.0],
        &[6.0, 0.5, 0.1],
        &[4.0, 0.0, 0.2, 0.1],
        &[1.0, 0.1, 0.1, 0.1, 0.1],
    ],
    a: &[1.0, 2.0],
    u_min: Some(-10.0),
    u_max: Some(10.0),
    ..DesignParts::EMPTY
}) {
    Ok(d) => d,
    Err(_) => panic!("SINGLE_DESIGN is invalid"),
};

/// One control period of the Example 1 loop: measured `y` in, control out.
pub fn control(c: &mut Embedded, y: f64) -> f64 {
    c.step(y)
}

/// Builds the single-precision loop.
///
/// # Errors
/// Never for [`SINGLE_DESIGN`]; the `Result` is the generated API's.
pub fn single() -> Result<Single, DesignError> {
    Single::new(&SINGLE_DESIGN)
}

#[cfg(test)]
mod tests {
    extern crate std;

    #[test]
    fn runs() {
        let mut c = super::Embedded::new();
        assert!(super::control(&mut c, 1.0).is_finite());
        let mut s = super::single().unwrap();
        let u = s.step(0.5);
        assert!((-10.0..=10.0).contains(&u));
    }
}
