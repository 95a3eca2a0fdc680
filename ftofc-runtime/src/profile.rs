//! The gain profile the generated code runs (docs/MATH.md section 14): how long `mu - 1/2`
//! grows, which gains and which `rho_c` hold afterwards.

/// How `mu(t, T)` evolves: the runtime's copy of `ftofc_document::Profile` (whose names the
/// spec and the document use; `Design::from_json` maps one onto the other exhaustively).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Profile {
    /// Eq. (48): the schedule until `T`, then `g = L` and `rho_c = 0` (default).
    #[default]
    Saturated,
    /// `mu` grows for all `t`: the gain polynomials and `rho_c = (1/T_c)(1 - 1/(2 mu_c))` stay
    /// in force. The generated code stops the `mu` recursion at `mu - 1/2 = 2^60` (after
    /// `T ln 2^61 ~ 42.3 T`), where `x = 1/mu < 2^-60`: from then on it runs their limits
    /// `g(0)` and `rho_c = 1/T_c`, which differ from the exact values by less than
    /// `2^-60 max|c_ij|` and `2^-61/T_c` (below `f64` precision), and `mu` never overflows
    /// (`f32` included).
    Unbounded,
    /// `mu` constant from `t = 0`: `g = L` and `rho_c = 0` (the linear ESO with the same law).
    Fixed,
}

/// `ln 2^61`: an unbounded schedule ends at `t = T ln 2^61` (`mu - 1/2 = e^{t/T}/2 = 2^60`).
const UNBOUNDED_SPAN: f64 = 61.0 * core::f64::consts::LN_2;

impl Profile {
    /// The time at which the generated code stops growing `mu - 1/2` for the time constant
    /// `t`: `t` (saturated; fixed, whose schedule has no sample), `t ln 2^61` (unbounded).
    pub(crate) const fn schedule_end(self, t: f64) -> f64 {
        match self {
            Profile::Saturated | Profile::Fixed => t,
            Profile::Unbounded => t * UNBOUNDED_SPAN,
        }
    }

    /// Whether the schedule has any sample (not for fixed).
    pub(crate) const fn scheduled(self) -> bool {
        !matches!(self, Profile::Fixed)
    }

    /// `rho_c` after the schedule: `1/T_c` (unbounded), else 0.
    pub(crate) const fn steady_rate(self, t_c: f64) -> f64 {
        match self {
            Profile::Unbounded => 1.0 / t_c,
            Profile::Saturated | Profile::Fixed => 0.0,
        }
    }
}
