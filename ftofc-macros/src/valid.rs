//! Checking the parsed arguments and the item, producing the model `expand` works from.

use crate::attr::{Args, FloatTy};

/// Largest supported relative degree (keep equal to `ftofc_runtime::MAX_P`).
pub const MAX_P: u64 = 8;

/// Gains designed and verified at compile time (`spec = "..."`), ready to embed.
#[cfg_attr(not(feature = "spec"), allow(dead_code))]
pub struct Embedded {
    /// Absolute path of the spec file (tracked with `include_bytes!` for rebuilds).
    pub path: String,
    /// The spec path as written, for documentation.
    pub shown: String,
    /// Design parameter `m`.
    pub m: usize,
    /// Sample period (s).
    pub dt: f64,
    /// Observer `T_o` (s) and weight.
    pub t_o: f64,
    /// Observer weight `w_o`.
    pub w_o: f64,
    /// `L_1..L_n`.
    pub l: Vec<f64>,
    /// Gain polynomial coefficients.
    pub polys: Vec<Vec<f64>>,
    /// Controller `T_c` (s).
    pub t_c: f64,
    /// Controller weight `w_c`.
    pub w_c: f64,
    /// `a_1..a_{p-1}`.
    pub a: Vec<f64>,
    /// `k2`.
    pub k2: f64,
    /// `theta`.
    pub theta: f64,
    /// `phi`.
    pub phi: f64,
    /// `b0`.
    pub b0: f64,
    /// Output limits.
    pub u_min: Option<f64>,
    /// Output limits.
    pub u_max: Option<f64>,
    /// Measured-period range `[dt_min, dt_max]`, if declared.
    pub dt_range: Option<[f64; 2]>,
    /// Slew limit (units per second), if declared.
    pub du_max: Option<f64>,
    /// The observer's gain profile, as the `ftofc_runtime::Profile` variant name.
    pub profile_o: &'static str,
    /// The controller's gain profile, as the variant name.
    pub profile_c: &'static str,
}

impl Embedded {
    /// The time the observer's `mu_1` recursion ends (as `Design::observer_schedule_end`).
    #[cfg_attr(not(feature = "spec"), allow(dead_code))]
    pub fn schedule_end_o(&self) -> f64 {
        schedule_end(self.profile_o, self.t_o)
    }
    /// The time the controller's `mu_c` recursion ends.
    #[cfg_attr(not(feature = "spec"), allow(dead_code))]
    pub fn schedule_end_c(&self) -> f64 {
        schedule_end(self.profile_c, self.t_c)
    }
    /// `rho_c` after the schedule (as `Design::steady_rate_c`).
    #[cfg_attr(not(feature = "spec"), allow(dead_code))]
    pub fn steady_rate_c(&self) -> f64 {
        if self.profile_c == "Unbounded" {
            1.0 / self.t_c
        } else {
            0.0
        }
    }
}

/// `t ln 2^61` for an unbounded profile, else `t` (the runtime's `Profile::schedule_end`).
#[cfg_attr(not(feature = "spec"), allow(dead_code))]
fn schedule_end(profile: &str, t: f64) -> f64 {
    if profile == "Unbounded" {
        t * (61.0 * std::f64::consts::LN_2)
    } else {
        t
    }
}

/// Everything `expand` needs, already checked.
pub struct Model {
    /// Relative degree `p` in `1..=8`.
    pub p: usize,
    /// Float type.
    pub float: FloatTy,
    /// The user's unit struct (attributes, visibility, name kept).
    pub item: syn::ItemStruct,
    /// Compile-time design, when `spec = "..."` was given.
    pub embedded: Option<Embedded>,
}

/// Validates the arguments and the item; the compile-time design (`args.spec`) is loaded by
/// the caller into `Model::embedded`.
pub fn validate(args: &Args, item: syn::ItemStruct) -> syn::Result<Model> {
    let mut errors: Option<syn::Error> = None;
    let mut push = |e: syn::Error| match &mut errors {
        Some(all) => all.combine(e),
        None => errors = Some(e),
    };
    let p = match args.p {
        Some((v, _)) if (1..=MAX_P).contains(&v) => usize::try_from(v).ok(),
        Some((v, span)) => {
            push(syn::Error::new(
                span,
                format!("p must be in 1..=8 (relative degree), got {v}"),
            ));
            None
        }
        None => {
            push(syn::Error::new(
                args.span,
                "missing `p = N` (relative degree, 1..=8)",
            ));
            None
        }
    };
    if !matches!(item.fields, syn::Fields::Unit) {
        push(syn::Error::new_spanned(
            &item.fields,
            "#[ftofc] expects a unit struct (`pub struct Loop;`); it generates the fields",
        ));
    }
    if !item.generics.params.is_empty() || item.generics.where_clause.is_some() {
        push(syn::Error::new_spanned(
            &item.generics,
            "#[ftofc] expects a struct without generics",
        ));
    }
    if let Some(e) = errors {
        return Err(e);
    }
    Ok(Model {
        p: p.unwrap_or(1),
        float: args.float,
        item,
        embedded: None,
    })
}
