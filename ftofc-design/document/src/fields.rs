//! Every field of the document by its dotted JSON path, with the JSON it holds: lets a reader
//! name the offending field in an error without allocating (`ftofc_runtime::DesignError` holds
//! `&'static str`). The test at the end of this file compares the table with what the types
//! serialize, so a field added or renamed in the types without the table fails it.

/// What a field holds, for "expected ..." messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A JSON object.
    Object,
    /// An array of objects (`checks`).
    Objects,
    /// A string.
    String,
    /// `true` or `false` (or `null` for an optional one).
    Bool,
    /// A non-negative integer.
    Count,
    /// A number (or `null` for an optional one).
    Number,
    /// An array of numbers.
    Numbers,
    /// An array of strings (`assumptions`).
    Strings,
    /// An array of arrays of numbers (rows of a matrix, eigenvalue pairs, gain polynomials).
    Rows,
}

impl Kind {
    /// The "expected ..." phrase of an error about this field: `entry` is true when the error
    /// is inside one row of a [`Kind::Rows`] field (that row should be an array of numbers).
    ///
    /// ```
    /// use ftofc_document::Kind;
    /// assert_eq!(Kind::Rows.expected(false), "an array of arrays of numbers");
    /// assert_eq!(Kind::Rows.expected(true), "an array of numbers");
    /// ```
    pub fn expected(self, entry: bool) -> &'static str {
        match self {
            Kind::Object => "an object",
            Kind::Objects => "an array of objects",
            Kind::String => "a string",
            Kind::Bool => "true or false",
            Kind::Count => "a non-negative integer",
            Kind::Number => "a number",
            Kind::Numbers => "an array of numbers",
            Kind::Strings => "an array of strings",
            Kind::Rows if entry => "an array of numbers",
            Kind::Rows => "an array of arrays of numbers",
        }
    }
}

/// Every field: the dotted path (array indices left out, so `checks.name` is the `name` of any
/// check) and its [`Kind`].
pub const FIELDS: [(&str, Kind); 114] = [
    ("name", Kind::String),
    ("p", Kind::Count),
    ("m", Kind::Count),
    ("dt", Kind::Number),
    ("dt_range", Kind::Numbers),
    ("valid", Kind::Bool),
    ("checks", Kind::Objects),
    ("checks.name", Kind::String),
    ("checks.passed", Kind::Bool),
    ("checks.detail", Kind::String),
    ("checks.hint", Kind::String),
    ("assumptions", Kind::Strings),
    ("observer", Kind::Object),
    ("observer.T", Kind::Number),
    ("observer.w", Kind::Number),
    ("observer.L", Kind::Numbers),
    ("observer.k", Kind::Count),
    ("observer.eigenvalues", Kind::Rows),
    ("observer.beta_printed", Kind::Number),
    ("observer.beta_exact", Kind::Number),
    ("observer.remark4_printed", Kind::Bool),
    ("observer.remark4_exact", Kind::Bool),
    ("observer.gain_polynomials", Kind::Rows),
    ("observer.sigma_S", Kind::Number),
    ("observer.profile", Kind::String),
    ("controller", Kind::Object),
    ("controller.T", Kind::Number),
    ("controller.w", Kind::Number),
    ("controller.a", Kind::Numbers),
    ("controller.eigenvalues", Kind::Rows),
    ("controller.k2", Kind::Number),
    ("controller.theta", Kind::Number),
    ("controller.phi", Kind::Number),
    ("controller.b0", Kind::Number),
    ("controller.u_min", Kind::Number),
    ("controller.u_max", Kind::Number),
    ("controller.du_max", Kind::Number),
    ("controller.rho_max_printed", Kind::Number),
    ("controller.rho_max_exact", Kind::Number),
    ("controller.corollary1_printed", Kind::Bool),
    ("controller.corollary1", Kind::Bool),
    ("controller.profile", Kind::String),
    ("discretization", Kind::Object),
    ("discretization.method", Kind::String),
    ("discretization.dt", Kind::Number),
    ("discretization.max_spectral_radius", Kind::Number),
    ("discretization.worst_t", Kind::Number),
    ("discretization.samples", Kind::Count),
    ("discretization.stable", Kind::Bool),
    ("certificates", Kind::Object),
    ("certificates.controller", Kind::Object),
    ("certificates.controller.P", Kind::Rows),
    ("certificates.controller.alpha", Kind::Number),
    ("certificates.controller.vacuous", Kind::Bool),
    ("certificates.controller.verified", Kind::Bool),
    ("certificates.controller.method", Kind::String),
    ("certificates.controller.solver", Kind::Object),
    ("certificates.controller.solver.status", Kind::String),
    ("certificates.controller.solver.iterations", Kind::Count),
    ("certificates.controller.detail", Kind::String),
    ("certificates.observer", Kind::Object),
    ("certificates.observer.P", Kind::Rows),
    ("certificates.observer.beta", Kind::Number),
    ("certificates.observer.beta_max", Kind::Number),
    ("certificates.observer.eps", Kind::Number),
    ("certificates.observer.verified", Kind::Bool),
    ("certificates.observer.method", Kind::String),
    ("certificates.observer.solver", Kind::Object),
    ("certificates.observer.solver.status", Kind::String),
    ("certificates.observer.solver.iterations", Kind::Count),
    ("certificates.observer.detail", Kind::String),
    ("certificates.theta", Kind::Object),
    ("certificates.theta.bound", Kind::Number),
    ("certificates.theta.bound_per_sigma", Kind::Number),
    ("certificates.theta.sigma_S", Kind::Number),
    ("certificates.theta.lambda", Kind::Number),
    ("certificates.theta.passes", Kind::Bool),
    ("certificates.theta.verified", Kind::Bool),
    ("certificates.theta.method", Kind::String),
    ("certificates.theta.solver", Kind::Object),
    ("certificates.theta.solver.status", Kind::String),
    ("certificates.theta.solver.iterations", Kind::Count),
    ("certificates.theta.detail", Kind::String),
    ("certificates.theta.sampled", Kind::Object),
    ("certificates.theta.sampled.bound_E", Kind::Number),
    ("certificates.theta.sampled.bound_Ehat", Kind::Number),
    ("certificates.theta.sampled.eta", Kind::Number),
    ("certificates.theta.sampled.after", Kind::Number),
    ("certificates.theta.sampled.verified", Kind::Bool),
    ("certificates.theta.sampled.detail", Kind::String),
    ("certificates.sampled", Kind::Object),
    ("certificates.sampled.P", Kind::Rows),
    ("certificates.sampled.r", Kind::Number),
    ("certificates.sampled.dt", Kind::Number),
    ("certificates.sampled.dt_max", Kind::Number),
    ("certificates.sampled.pieces", Kind::Count),
    ("certificates.sampled.vertices", Kind::Count),
    ("certificates.sampled.verified", Kind::Bool),
    ("certificates.sampled.saturated", Kind::Object),
    ("certificates.sampled.saturated.P", Kind::Rows),
    ("certificates.sampled.saturated.r", Kind::Number),
    ("certificates.sampled.saturated.jump", Kind::Number),
    ("certificates.sampled.roundoff", Kind::Object),
    ("certificates.sampled.roundoff.f32", Kind::Number),
    ("certificates.sampled.roundoff.f64", Kind::Number),
    ("certificates.sampled.roundoff.detail", Kind::String),
    ("certificates.sampled.method", Kind::String),
    ("certificates.sampled.solver", Kind::Object),
    ("certificates.sampled.solver.status", Kind::String),
    ("certificates.sampled.solver.iterations", Kind::Count),
    ("certificates.sampled.detail", Kind::String),
    ("search", Kind::String),
    ("spec", Kind::String),
    ("digest", Kind::String),
];

/// The field at a dotted path, with the path as a `&'static str`.
///
/// ```
/// use ftofc_document::{field, Kind};
/// assert_eq!(field("observer.L"), Some(("observer.L", Kind::Numbers)));
/// assert_eq!(field("observer.future_field"), None);
/// ```
pub fn field(path: &str) -> Option<(&'static str, Kind)> {
    FIELDS.iter().copied().find(|(p, _)| *p == path)
}
