//! The `DESIGN` constant of a `spec = "..."` struct: the compile-time design as literals.

use crate::valid::Embedded;
use proc_macro2::TokenStream;
use quote::quote;

/// A float literal equal to `v`, exactly (the shortest round-trip form; `v` is finite: the
/// spec loader refused anything else).
fn lit(v: f64) -> TokenStream {
    let l = proc_macro2::Literal::f64_suffixed(v.abs());
    if v.is_sign_negative() {
        quote!(-#l)
    } else {
        quote!(#l)
    }
}

fn lits(v: &[f64]) -> TokenStream {
    let items = v.iter().map(|x| lit(*x));
    quote!(&[#(#items),*])
}

fn opt(v: Option<f64>) -> TokenStream {
    match v {
        Some(x) => {
            let l = lit(x);
            quote!(::core::option::Option::Some(#l))
        }
        None => quote!(::core::option::Option::None),
    }
}

/// `pub const DESIGN`: the embedded design rebuilt by `Design::from_parts` in const evaluation.
pub(super) fn embedded_design(e: &Embedded, p: usize) -> TokenStream {
    let (m, dt, t_o, w_o, t_c, w_c) = (
        e.m,
        lit(e.dt),
        lit(e.t_o),
        lit(e.w_o),
        lit(e.t_c),
        lit(e.w_c),
    );
    let (k2, theta, phi, b0) = (lit(e.k2), lit(e.theta), lit(e.phi), lit(e.b0));
    let l = lits(&e.l);
    let a = lits(&e.a);
    let polys = e.polys.iter().map(|c| lits(c));
    let (u_min, u_max, du_max) = (opt(e.u_min), opt(e.u_max), opt(e.du_max));
    let dt_range = match e.dt_range {
        Some([lo, hi]) => {
            let (lo, hi) = (lit(lo), lit(hi));
            quote!(::core::option::Option::Some([#lo, #hi]))
        }
        None => quote!(::core::option::Option::None),
    };
    let (profile_o, profile_c) = (
        quote::format_ident!("{}", e.profile_o),
        quote::format_ident!("{}", e.profile_c),
    );
    let track = &e.path;
    let doc = format!(
        "The design of `{}`, verified at compile time by the design library.",
        e.shown
    );
    quote! {
        #[doc = #doc]
        pub const DESIGN: ::ftofc_runtime::__private::Design = {
            // Rebuild when the spec changes.
            const _: &[u8] = ::core::include_bytes!(#track);
            match ::ftofc_runtime::__private::Design::from_parts(
                ::ftofc_runtime::__private::DesignParts {
                    p: #p, m: #m, dt: #dt, t_o: #t_o, w_o: #w_o, l: #l,
                    gain_polynomials: &[#(#polys),*],
                    t_c: #t_c, w_c: #w_c, a: #a, k2: #k2, theta: #theta, phi: #phi, b0: #b0,
                    u_min: #u_min, u_max: #u_max, dt_range: #dt_range, du_max: #du_max,
                    valid: true,
                    observer_profile: ::ftofc_runtime::__private::Profile::#profile_o,
                    controller_profile: ::ftofc_runtime::__private::Profile::#profile_c,
                },
            ) {
                ::core::result::Result::Ok(d) => d,
                // Const evaluation: a build error, never a runtime panic.
                ::core::result::Result::Err(_) => ::core::panic!("embedded design refused"),
            }
        };
    }
}
