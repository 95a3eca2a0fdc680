//! The values the generated `from_design` converts to the float type, listed once: the emitter
//! (`expand::construct::from_design`) writes one conversion per row, in this order, and the
//! compile-time float check of `spec = "..."` (`spec::check_float`) computes the same rows from
//! the embedded design, so the two cannot drift apart.

use crate::valid::Embedded;
use proc_macro2::TokenStream;
use quote::quote;

/// The field a `NonFinite` error names for the observer's steady-state gains `L`.
pub(crate) const L_FIELD: &str = "observer.L";
/// The field a `NonFinite` error names for the observer's gain polynomials.
pub(crate) const POLYS_FIELD: &str = "observer.gain_polynomials";
/// The field a `NonFinite` error names for the sliding-surface coefficients.
pub(crate) const A_FIELD: &str = "controller.a";

/// How the generated `from_design` converts a scalar.
#[derive(Clone, Copy)]
pub(crate) enum Conversion {
    /// `cvt(value, field)?`: refused if not finite in the float type.
    Checked,
    /// Converted (and checked) only when the guard holds, else `0.0`; emitted as a `let`
    /// (named as the member without its leading `__`) before the struct literal.
    Guarded(fn() -> TokenStream),
    /// `Float::lossy(value)`: never refused (the output limits, infinite when absent).
    Lossy,
}

/// One scalar the generated `from_design` converts.
#[cfg_attr(not(feature = "spec"), allow(dead_code))]
pub(crate) struct Scalar {
    /// The generated struct's member it initialises (`__dt`).
    pub member: &'static str,
    /// The spec field a run-time `NonFinite` error names.
    pub field: &'static str,
    /// How the compile-time check names it (the field, and how the value derives from it).
    pub shown: &'static str,
    /// Must stay positive: a step, rate or growth that `f32` would flush to zero.
    pub positive: bool,
    /// How it is converted.
    pub conversion: Conversion,
    /// Its value from the embedded design, `None` if the generated code would not convert it
    /// (a guard that fails, or a lossy conversion, which is never refused).
    pub value: fn(&Embedded) -> Option<f64>,
    /// Its expression in the generated code, reading `design: &Design`.
    pub expr: fn() -> TokenStream,
}

/// Every scalar `from_design` converts, in the order the generated struct literal has them:
/// the design's numbers and the derived `1/phi` (when `phi > 0`), `1/b0`, `1/T_c` and the
/// per-sample growth factors `e^{dt/T} - 1` (as `Design::from_parts` computes them, to within a
/// few ulp).
pub(crate) const SCALARS: &[Scalar] = &[
    Scalar {
        member: "__dt",
        field: "dt",
        shown: "dt",
        positive: true,
        conversion: Conversion::Checked,
        value: |e| Some(e.dt),
        expr: || quote!(design.dt()),
    },
    Scalar {
        member: "__k2",
        field: "controller.k2",
        shown: "controller.k2",
        positive: false,
        conversion: Conversion::Checked,
        value: |e| Some(e.k2),
        expr: || quote!(design.k2()),
    },
    Scalar {
        member: "__theta",
        field: "controller.theta",
        shown: "controller.theta",
        positive: false,
        conversion: Conversion::Checked,
        value: |e| Some(e.theta),
        expr: || quote!(design.theta()),
    },
    Scalar {
        member: "__inv_phi",
        field: "controller.phi",
        shown: "controller.phi (as 1/phi)",
        positive: false,
        conversion: Conversion::Guarded(|| quote!(design.phi() > 0.0)),
        value: |e| (e.phi > 0.0).then(|| 1.0 / e.phi),
        expr: || quote!(1.0 / design.phi()),
    },
    Scalar {
        member: "__b0",
        field: "controller.b0",
        shown: "controller.b0",
        positive: false,
        conversion: Conversion::Checked,
        value: |e| Some(e.b0),
        expr: || quote!(design.b0()),
    },
    Scalar {
        member: "__inv_b0",
        field: "controller.b0",
        shown: "controller.b0 (as 1/b0)",
        positive: false,
        conversion: Conversion::Checked,
        value: |e| Some(1.0 / e.b0),
        expr: || quote!(1.0 / design.b0()),
    },
    Scalar {
        member: "__u_min",
        field: "controller.u_min",
        shown: "controller.u_min",
        positive: false,
        conversion: Conversion::Lossy,
        value: |_| None,
        expr: || quote!(design.u_min().unwrap_or(f64::NEG_INFINITY)),
    },
    Scalar {
        member: "__u_max",
        field: "controller.u_max",
        shown: "controller.u_max",
        positive: false,
        conversion: Conversion::Lossy,
        value: |_| None,
        expr: || quote!(design.u_max().unwrap_or(f64::INFINITY)),
    },
    Scalar {
        member: "__inv_tc",
        field: "controller.T",
        shown: "controller.T (as 1/T_c)",
        positive: true,
        conversion: Conversion::Checked,
        value: |e| Some(1.0 / e.t_c),
        expr: || quote!(1.0 / design.t_c()),
    },
    Scalar {
        member: "__em1_o",
        field: "observer.T",
        shown: "observer.T (as the growth e^(dt/T_o) - 1)",
        positive: true,
        conversion: Conversion::Checked,
        value: |e| Some((e.dt / e.t_o).exp_m1()),
        expr: || quote!(design.growth_o()),
    },
    Scalar {
        member: "__em1_c",
        field: "controller.T",
        shown: "controller.T (as the growth e^(dt/T_c) - 1)",
        positive: true,
        conversion: Conversion::Checked,
        value: |e| Some((e.dt / e.t_c).exp_m1()),
        expr: || quote!(design.growth_c()),
    },
    Scalar {
        member: "__inv_to",
        field: "observer.T",
        shown: "observer.T (as 1/T_o)",
        positive: true,
        conversion: Conversion::Checked,
        value: |e| Some(1.0 / e.t_o),
        expr: || quote!(1.0 / design.t_o()),
    },
    Scalar {
        member: "__t_o",
        field: "observer.T",
        shown: "observer.T",
        positive: true,
        conversion: Conversion::Checked,
        value: |e| Some(e.schedule_end_o()),
        expr: || quote!(design.observer_schedule_end()),
    },
    Scalar {
        member: "__t_c",
        field: "controller.T",
        shown: "controller.T",
        positive: true,
        conversion: Conversion::Checked,
        value: |e| Some(e.schedule_end_c()),
        expr: || quote!(design.controller_schedule_end()),
    },
    Scalar {
        member: "__rho_sat",
        field: "controller.profile",
        shown: "controller.profile (as rho_c after the schedule)",
        positive: false,
        conversion: Conversion::Checked,
        value: |e| Some(e.steady_rate_c()),
        expr: || quote!(design.steady_rate_c()),
    },
    Scalar {
        member: "__dt_min",
        field: "dt_range",
        shown: "dt_range[0]",
        positive: true,
        conversion: Conversion::Checked,
        value: |e| Some(e.dt_range.map_or(e.dt, |r| r[0])),
        expr: || quote!(design.dt_range()[0]),
    },
    Scalar {
        member: "__dt_max",
        field: "dt_range",
        shown: "dt_range[1]",
        positive: true,
        conversion: Conversion::Checked,
        value: |e| Some(e.dt_range.map_or(e.dt, |r| r[1])),
        expr: || quote!(design.dt_range()[1]),
    },
    Scalar {
        member: "__du_max",
        field: "controller.du_max",
        shown: "controller.du_max",
        positive: true,
        conversion: Conversion::Guarded(|| quote!(design.du_max().is_some())),
        value: |e| e.du_max,
        expr: || quote!(design.du_max().unwrap_or(0.0)),
    },
];
