//! The gain profile of the observer and of the controller (`observer.profile`,
//! `controller.profile`; docs/MATH.md section 14): the vocabulary, defined once.

use serde::{Deserialize, Serialize};

/// How `mu(t, T)` evolves (the three definitions the paper's Fig. 12 compares).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Profile {
    /// Eq. (48): `mu` grows until `T`, then `mu = w mu(T, T)`, `rho = 0`, `g = L` (default).
    #[default]
    Saturated,
    /// The first definition: `mu` grows for all `t`, the gain polynomials stay in force and
    /// `rho -> 1/T`.
    Unbounded,
    /// Constant `mu` from `t = 0`: `rho = 0` and `g = L` (the linear ESO with the same law).
    Fixed,
}

impl Profile {
    /// Every profile, in the order error messages list them.
    pub const ALL: [Profile; 3] = [Profile::Saturated, Profile::Unbounded, Profile::Fixed];

    /// The name as written in a spec and in the document.
    ///
    /// ```
    /// use ftofc_document::Profile;
    /// assert_eq!(Profile::default().name(), "saturated");
    /// assert_eq!(Profile::from_name("fixed"), Some(Profile::Fixed));
    /// ```
    pub const fn name(self) -> &'static str {
        match self {
            Profile::Saturated => "saturated",
            Profile::Unbounded => "unbounded",
            Profile::Fixed => "fixed",
        }
    }

    /// The profile spelt `name`, if any.
    pub fn from_name(name: &str) -> Option<Profile> {
        Profile::ALL.into_iter().find(|p| p.name() == name)
    }

    /// Whether this is the default (the document omits the field then, so that documents
    /// written before profiles existed keep their bytes and digest).
    pub fn is_saturated(&self) -> bool {
        *self == Profile::Saturated
    }
}
