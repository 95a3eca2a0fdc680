//! The constants of the C code, read from the `#[ftofc]` generated Rust itself: for each
//! `p` and float type this module instantiates the macro, builds the controller with its own
//! `from_design` (the conversions of the macro's `converted::SCALARS`, the runtime's
//! `Design::from_parts` growth factors and sample counts) and reads the converted members.
//!
//! So the C constants are not computed a second time: they are the generated Rust's
//! members, bit for bit, and a member the macro renames is a compile error here.
#![allow(dead_code)] // the generated types' unused methods

use crate::CFloat;
use ftofc_runtime::{ftofc, Design, DesignError};

/// The members of a generated controller that `from_design` sets and `step` only reads, as
/// `f64` holding the float type's value exactly (an `f32` widened).
#[derive(Clone, Debug, PartialEq)]
pub struct Constants {
    /// Relative degree `p`.
    pub p: usize,
    /// Observer gains after the schedule (`L`, or `g(0)` when unbounded).
    pub l: Vec<f64>,
    /// `polys[i]`: the coefficients `c_0..c_{i+1}` of `g_{i+1}(x)`.
    pub polys: Vec<Vec<f64>>,
    /// Sliding-surface coefficients `a_1..a_{p-1}`.
    pub a: Vec<f64>,
    /// The scalar members by name (`dt`, `k2`, ..., `du_max`), in the generated order.
    pub scalars: Vec<(&'static str, f64)>,
    /// Samples of the observer's `mu` schedule (`n_o` after a reset).
    pub n_o0: u64,
    /// Samples of the controller's `mu` schedule.
    pub n_c0: u64,
    /// `b0 == 1`: the law skips `v * (1/b0)` and the observer `u * b0`.
    pub unit_b0: bool,
    /// `u_min` or `u_max` given.
    pub limited: bool,
    /// `du_max` given.
    pub slew: bool,
}

impl Constants {
    /// The scalar member `name` (one of the generated `__name`s without the `__`; NaN for
    /// another name).
    pub fn get(&self, name: &str) -> f64 {
        self.scalars
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(f64::NAN, |(_, v)| *v)
    }
}

/// The constants of the `p`, `float` generated controller built from `design`.
///
/// # Errors
/// The generated `from_design`'s [`DesignError`] (a value that does not fit the float type).
pub fn constants(design: &Design, float: CFloat) -> Result<Constants, DesignError> {
    match float {
        CFloat::F32 => f32s::constants(design),
        CFloat::F64 => f64s::constants(design),
    }
}

/// A converted member as `f64` (exact: an `f32` widens without rounding).
fn widen<F: Into<f64>>(v: F) -> f64 {
    v.into()
}

/// One generated type per `p` for the float `$f`, and the dispatch on `design.p()`.
macro_rules! instances {
    ($f:ident; $($name:ident = $p:tt [$($g:ident),*]),* $(,)?) => {
        $(
            #[ftofc(p = $p, float = $f)]
            struct $name;

            impl $name {
                fn constants(design: &Design) -> Result<Constants, DesignError> {
                    let c = $name::from_design(design)?;
                    let w = widen::<$f>;
                    Ok(Constants {
                        p: $p,
                        l: c.__l.iter().map(|v| w(*v)).collect(),
                        polys: vec![$(c.$g.iter().map(|v| w(*v)).collect()),*],
                        a: c.__a.iter().map(|v| w(*v)).collect(),
                        scalars: vec![
                            ("dt", w(c.__dt)),
                            ("k2", w(c.__k2)),
                            ("theta", w(c.__theta)),
                            ("inv_phi", w(c.__inv_phi)),
                            ("b0", w(c.__b0)),
                            ("inv_b0", w(c.__inv_b0)),
                            ("u_min", w(c.__u_min)),
                            ("u_max", w(c.__u_max)),
                            ("inv_tc", w(c.__inv_tc)),
                            ("em1_o", w(c.__em1_o)),
                            ("em1_c", w(c.__em1_c)),
                            ("inv_to", w(c.__inv_to)),
                            ("t_o", w(c.__t_o)),
                            ("t_c", w(c.__t_c)),
                            ("rho_sat", w(c.__rho_sat)),
                            ("dt_min", w(c.__dt_min)),
                            ("dt_max", w(c.__dt_max)),
                            ("du_max", w(c.__du_max)),
                        ],
                        n_o0: c.__n_o0,
                        n_c0: c.__n_c0,
                        unit_b0: c.__unit_b0,
                        limited: c.__limited,
                        slew: c.__slew,
                    })
                }
            }
        )*

        pub(crate) fn constants(design: &Design) -> Result<Constants, DesignError> {
            match design.p() {
                $($p => $name::constants(design),)*
                found => Err(DesignError::WrongP { expected: 8, found }),
            }
        }
    };
}

mod f32s {
    use super::{ftofc, widen, Constants, Design, DesignError};
    instances!(f32;
        P1 = 1 [__g1, __g2],
        P2 = 2 [__g1, __g2, __g3],
        P3 = 3 [__g1, __g2, __g3, __g4],
        P4 = 4 [__g1, __g2, __g3, __g4, __g5],
        P5 = 5 [__g1, __g2, __g3, __g4, __g5, __g6],
        P6 = 6 [__g1, __g2, __g3, __g4, __g5, __g6, __g7],
        P7 = 7 [__g1, __g2, __g3, __g4, __g5, __g6, __g7, __g8],
        P8 = 8 [__g1, __g2, __g3, __g4, __g5, __g6, __g7, __g8, __g9],
    );
}

mod f64s {
    use super::{ftofc, widen, Constants, Design, DesignError};
    instances!(f64;
        P1 = 1 [__g1, __g2],
        P2 = 2 [__g1, __g2, __g3],
        P3 = 3 [__g1, __g2, __g3, __g4],
        P4 = 4 [__g1, __g2, __g3, __g4, __g5],
        P5 = 5 [__g1, __g2, __g3, __g4, __g5, __g6],
        P6 = 6 [__g1, __g2, __g3, __g4, __g5, __g6, __g7],
        P7 = 7 [__g1, __g2, __g3, __g4, __g5, __g6, __g7, __g8],
        P8 = 8 [__g1, __g2, __g3, __g4, __g5, __g6, __g7, __g8, __g9],
    );
}
