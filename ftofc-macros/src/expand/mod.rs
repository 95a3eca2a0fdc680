//! Code generation: a struct with fixed-size state and an `impl` whose `step` is unrolled for
//! `p`, with no indexing (arrays are destructured), no `unwrap`, no allocation.
//!
//! [`expand`] assembles the output from one emitter per generated part: the struct
//! ([`fields`]), the `DESIGN` constant ([`design`]), the constructors ([`construct`]), the
//! sample entry points `step*`/`control*`/`observe*`/`try_*` ([`sample`]), the private law and observer
//! helpers ([`law`], [`observer`]) and the accessors, `reset` and `reset_to` ([`access`]).

mod access;
mod construct;
mod design;
mod fields;
mod law;
mod observer;
mod sample;

use crate::attr::FloatTy;
use crate::valid::Model;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

fn idents(prefix: &str, n: usize) -> Vec<Ident> {
    (1..=n).map(|i| format_ident!("{}{}", prefix, i)).collect()
}

/// What every emitter needs: the dimensions, the float type and the generated identifiers.
struct Ctx {
    /// Relative degree `p`.
    p: usize,
    /// Observer order `n = p + 1`.
    n: usize,
    /// The float type's tokens (`f32` or `f64`).
    f: TokenStream,
    /// `p` as an unsuffixed literal (for array lengths `p - 1`).
    pv: syn::Index,
    /// `::ftofc_runtime::__private`.
    private: TokenStream,
    /// The lints the hot-path methods are compiled under: no indexing, `unwrap`, `expect` or
    /// `panic`.
    strict: TokenStream,
    /// `x1..x_n`: the destructured estimates.
    xs: Vec<Ident>,
    /// `g1..g_n`: the observer gains at this sample.
    gs: Vec<Ident>,
    /// `l1..l_n`: the steady-state gains.
    ls: Vec<Ident>,
    /// `n1..n_n`: the new estimates.
    ns: Vec<Ident>,
    /// `a1..a_{p-1}`: the sliding-surface coefficients.
    as_: Vec<Ident>,
    /// `r0..r_p`: the destructured trajectory `(r, r', ..., r^(p))`.
    rs: Vec<Ident>,
    /// `__g1..__g_n`: the gain-polynomial fields.
    poly_fields: Vec<Ident>,
    /// Length of each gain polynomial (`i + 2`).
    poly_lens: Vec<usize>,
    /// Index of each gain polynomial.
    poly_idx: Vec<usize>,
}

impl Ctx {
    fn new(model: &Model) -> Self {
        let p = model.p;
        let n = p + 1;
        Self {
            p,
            n,
            f: match model.float {
                FloatTy::F32 => quote!(f32),
                FloatTy::F64 => quote!(f64),
            },
            pv: ::syn::Index::from(p),
            private: quote!(::ftofc_runtime::__private),
            strict: quote!(#[deny(
                clippy::indexing_slicing,
                clippy::unwrap_used,
                clippy::expect_used,
                clippy::panic
            )]),
            xs: idents("x", n),
            gs: idents("g", n),
            ls: idents("l", n),
            ns: idents("n", n),
            as_: idents("a", p - 1),
            rs: (0..n).map(|i| format_ident!("r{}", i)).collect(),
            poly_fields: (0..n).map(|i| format_ident!("__g{}", i + 1)).collect(),
            poly_lens: (0..n).map(|i| i + 2).collect(),
            poly_idx: (0..n).collect(),
        }
    }
}

/// Emits the struct and its `impl`.
pub fn expand(model: &Model) -> TokenStream {
    let cx = Ctx::new(model);
    let (p, n) = (cx.p, cx.n);
    let name = &model.item.ident;
    let strukt = fields::struct_def(&cx, &model.item);
    let design_const = match &model.embedded {
        None => quote!(),
        Some(e) => design::embedded_design(e, p),
    };
    let new_fn = construct::new_fn(&cx, model.embedded.is_some());
    let from_design = construct::from_design(&cx);
    let inert = construct::inert(&cx);
    let entry_points = sample::entry_points(&cx);
    let skip = observer::skip(&cx);
    let law = law::law(&cx);
    let next = observer::next(&cx);
    let update = observer::update(&cx);
    let advance = observer::advance(&cx);
    let accessors = access::accessors(&cx);
    let reset = access::reset(&cx);

    quote! {
        #strukt

        const _: () = {
            impl #name {
                /// Relative degree `p` this type was generated for.
                pub const P: usize = #p;
                /// Observer order `n = p + 1` (length of [`Self::estimates`]).
                pub const N: usize = #n;

                #design_const

                #new_fn

                #from_design

                #inert

                #entry_points

                #skip

                #law

                #next

                #update

                #advance

                #accessors

                #reset
            }
        };
    }
}
