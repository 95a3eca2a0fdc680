//! The constructors: `new` (from a design, or from the embedded `DESIGN`), `from_design` and
//! the private all-zero `__inert` fallback.

use super::Ctx;
use crate::converted::{Conversion, Scalar, A_FIELD, L_FIELD, POLYS_FIELD, SCALARS};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// The local a guarded conversion is bound to: the member without its leading `__`.
fn local(s: &Scalar) -> Ident {
    format_ident!("{}", s.member.trim_start_matches("__"))
}

/// `new`: from a runtime design, or (`embedded`) from [`Self::DESIGN`] without an argument.
pub(super) fn new_fn(cx: &Ctx, embedded: bool) -> TokenStream {
    let private = &cx.private;
    if embedded {
        quote! {
            /// Builds the controller with the gains designed and verified at compile
            /// time (see [`Self::DESIGN`]), state at zero, `t = 0`.
            pub fn new() -> Self {
                match Self::from_design(&Self::DESIGN) {
                    ::core::result::Result::Ok(s) => s,
                    // Unreachable: the macro checked p and the float range at compile time.
                    ::core::result::Result::Err(_) => Self::__inert(),
                }
            }
        }
    } else {
        quote! {
            /// Builds the controller from a validated design, state at zero, `t = 0`.
            ///
            /// # Errors
            /// [`DesignError::WrongP`](::ftofc_runtime::DesignError::WrongP) if the design
            /// has another `p`; `NonFinite` if a value overflows the float type.
            pub fn new(
                design: &#private::Design,
            ) -> ::core::result::Result<Self, #private::Error> {
                Self::from_design(design)
            }
        }
    }
}

/// `from_design`: converts every design value to the float type, naming the field on failure:
/// the arrays, then the rows of [`SCALARS`] in their order (the list the compile-time float
/// check of `spec = "..."` reads too).
pub(super) fn from_design(cx: &Ctx) -> TokenStream {
    let Ctx {
        p,
        n,
        f,
        pv,
        private,
        poly_fields,
        poly_lens,
        poly_idx,
        ..
    } = cx;
    let (l_field, polys_field, a_field) = (L_FIELD, POLYS_FIELD, A_FIELD);
    let guards = SCALARS.iter().filter_map(|s| match s.conversion {
        Conversion::Guarded(guard) => {
            let (local, guard, expr, field) = (local(s), guard(), (s.expr)(), s.field);
            Some(quote! {
                let #local = if #guard {
                    cvt(#expr, #field)?
                } else {
                    0.0
                };
            })
        }
        _ => None,
    });
    let scalars = SCALARS.iter().map(|s| {
        let (member, expr, field) = (format_ident!("{}", s.member), (s.expr)(), s.field);
        match s.conversion {
            Conversion::Checked => quote!(#member: cvt(#expr, #field)?,),
            Conversion::Guarded(_) => {
                let local = local(s);
                quote!(#member: #local,)
            }
            Conversion::Lossy => quote!(#member: <#f as #private::Float>::lossy(#expr),),
        }
    });
    quote! {
        /// Builds the controller from any validated design with the same `p`.
        ///
        /// # Errors
        /// `WrongP` if `design.p() != P`; `NonFinite` naming the field if a value
        /// does not fit the generated float type.
        pub fn from_design(
            design: &#private::Design,
        ) -> ::core::result::Result<Self, #private::Error> {
            use #private::Float as _;
            if design.p() != #p {
                return ::core::result::Result::Err(#private::Error::WrongP {
                    expected: #p,
                    found: design.p(),
                });
            }
            let cvt = |v: f64, field: &'static str| <#f as #private::Float>::from_design(v, field);
            #(#guards)*
            ::core::result::Result::Ok(Self {
                __xh: [0.0; #n],
                __l: #private::convert::<#f, #n>(design.steady_gains(), #l_field, ::core::option::Option::None)?,
                #(#poly_fields: #private::convert::<#f, #poly_lens>(
                    design.gain_polynomial(#poly_idx),
                    #polys_field,
                    ::core::option::Option::Some(#poly_idx),
                )?,)*
                __a: #private::convert::<#f, { #pv - 1 }>(design.a(), #a_field, ::core::option::Option::None)?,
                #(#scalars)*
                __q_o: 0.5,
                __comp_o: 0.0,
                __q_c: 0.5,
                __comp_c: 0.0,
                __k: 0,
                __n_o: design.observer_steps(),
                __n_c: design.controller_steps(),
                __n_o0: design.observer_steps(),
                __n_c0: design.controller_steps(),
                __u_last: 0.0,
                __nonfinite: 0,
                __unit_b0: design.b0() == 1.0,
                __limited: design.u_min().is_some() || design.u_max().is_some(),
                __slew: design.du_max().is_some(),
                __t_off: 0.0,
            })
        }
    }
}

/// `__inert`: an all-zero controller, the unreachable fallback of the embedded `new`.
pub(super) fn inert(cx: &Ctx) -> TokenStream {
    let Ctx {
        n,
        pv,
        poly_fields,
        poly_lens,
        ..
    } = cx;
    let zero_polys = poly_fields
        .iter()
        .zip(poly_lens)
        .map(|(fld, len)| quote!(#fld: [0.0; #len]));
    quote! {
        #[allow(dead_code)]
        fn __inert() -> Self {
            Self {
                __xh: [0.0; #n],
                __l: [0.0; #n],
                #(#zero_polys,)*
                __a: [0.0; #pv - 1],
                __dt: 0.0, __k2: 0.0, __theta: 0.0, __inv_phi: 0.0, __b0: 1.0,
                __inv_b0: 1.0, __u_min: 0.0, __u_max: 0.0, __inv_tc: 0.0,
                __em1_o: 0.0, __em1_c: 0.0, __inv_to: 0.0, __t_o: 0.0, __t_c: 0.0, __rho_sat: 0.0,
                __dt_min: 0.0, __dt_max: 0.0, __du_max: 0.0, __t_off: 0.0, __slew: false,
                __q_o: 0.5, __comp_o: 0.0, __q_c: 0.5,
                __comp_c: 0.0, __k: 0, __n_o: 0, __n_c: 0, __n_o0: 0, __n_c0: 0, __u_last: 0.0,
                __nonfinite: 0, __unit_b0: true, __limited: false,
            }
        }
    }
}
