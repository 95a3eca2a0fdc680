//! The private observer helpers: `__skip` (a skipped sample), `__next` (the explicit-Euler
//! step with the time-varying or steady gains), `__update` (store it or skip) and `__advance`
//! (time and the compensated `mu` recursions).

use super::Ctx;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// `__skip`: a skipped sample is counted and time advances.
pub(super) fn skip() -> TokenStream {
    quote! {
        /// A skipped sample: counted, time advances, nothing else changes.
        #[inline(always)]
        fn __skip(&mut self) {
            self.__nonfinite = self.__nonfinite.saturating_add(1);
            self.__advance();
        }
    }
}

/// Horner evaluation `c_0 + x (c_1 + x (... + x c_d))` of destructured coefficients.
fn horner(cs: &[Ident]) -> TokenStream {
    let mut it = cs.iter().rev();
    let mut acc = match it.next() {
        Some(c) => quote!(#c),
        None => quote!(0.0),
    };
    for c in it {
        acc = quote!(#c + x * (#acc));
    }
    acc
}

/// Gains during the transient: destructure each coefficient array, Horner in `x = 1/mu_1`.
fn gain_evals(cx: &Ctx) -> impl Iterator<Item = TokenStream> + '_ {
    let Ctx {
        n, gs, poly_fields, ..
    } = cx;
    (0..*n).map(move |i| {
        let cs: Vec<Ident> = (0..i + 2)
            .map(|j| format_ident!("c{}_{}", i + 1, j))
            .collect();
        let field = &poly_fields[i];
        let g = &gs[i];
        let h = horner(&cs);
        quote! {
            let [#(#cs),*] = self.#field;
            let #g = #h;
        }
    })
}

/// Observer: `xih_i' = xih_{i+1} + g_i e`; `xih_p'` also `+ b0 u`; `xih_{p+1}' = g_{p+1} e`.
fn updates(cx: &Ctx) -> impl Iterator<Item = TokenStream> + '_ {
    let Ctx {
        p, n, xs, gs, ns, ..
    } = cx;
    let (p, n) = (*p, *n);
    let x_n = &xs[n - 1];
    (0..n).map(move |i| {
        let (x, g, nn) = (&xs[i], &gs[i], &ns[i]);
        if i + 1 < p {
            let next = &xs[i + 1];
            quote!(let #nn = #x + dt * (#next + #g * e);)
        } else if i + 1 == p {
            quote!(let #nn = #x + dt * (#x_n + vb + #g * e);)
        } else {
            quote!(let #nn = #x + dt * (#g * e);)
        }
    })
}

/// `__next`: the new estimates, or `None` if one of them or `u` is not finite.
pub(super) fn next(cx: &Ctx) -> TokenStream {
    let Ctx {
        n,
        f,
        xs,
        gs,
        ls,
        strict,
        ns,
        ..
    } = cx;
    let gain_evals = gain_evals(cx);
    let updates = updates(cx);
    quote! {
        /// The observer's explicit-Euler step at sample `k` for a finite `y` and the
        /// applied input `u`: the new estimates, or `None` if one of them or `u` is not
        /// finite (then the sample is skipped). Changes nothing.
        #[inline(always)]
        #strict
        fn __next(&self, y: #f, u: #f) -> ::core::option::Option<[#f; #n]> {
            let [#(#xs),*] = self.__xh;
            let e = y - x1;
            let (#(#gs),*,) = if self.__k < self.__n_o {
                let x = 1.0 / (self.__q_o + 0.5);
                #(#gain_evals)*
                (#(#gs),*,)
            } else {
                let [#(#ls),*] = self.__l;
                (#(#ls),*,)
            };
            let vb = if self.__unit_b0 { u } else { u * self.__b0 };
            let dt = self.__dt;
            #(#updates)*
            // `v * 0` is 0 for a finite `v` and NaN otherwise: one test for all of
            // them that, unlike testing their sum, cannot overflow.
            if #(#ns * 0.0 +)* u * 0.0 == 0.0 {
                ::core::option::Option::Some([#(#ns),*])
            } else {
                ::core::option::Option::None
            }
        }
    }
}

/// `__update`: [`next`]'s estimates stored, or the sample skipped.
pub(super) fn update(cx: &Ctx) -> TokenStream {
    let f = &cx.f;
    quote! {
        /// [`Self::__next`] stored, or the sample skipped ([`Self::__skip`]); time
        /// advances either way. Returns the new [`Self::last_u`] (as a value, so
        /// `step` does not reload it from memory).
        #[inline(always)]
        fn __update(&mut self, y: #f, u: #f) -> #f {
            match self.__next(y, u) {
                ::core::option::Option::Some(xh) => {
                    self.__xh = xh;
                    self.__u_last = u;
                    self.__advance();
                    u
                }
                ::core::option::Option::None => {
                    self.__skip();
                    self.__u_last
                }
            }
        }
    }
}

/// `__advance`: one sample of time and of the two `mu` recursions.
pub(super) fn advance() -> TokenStream {
    quote! {
        /// Advances time by one sample; `mu - 1/2` grows by `e^{dt/T}` (compensated
        /// summation keeps the recursion accurate over the whole transient).
        #[inline(always)]
        fn __advance(&mut self) {
            if self.__k < self.__n_o {
                let inc = self.__q_o * self.__em1_o - self.__comp_o;
                let t = self.__q_o + inc;
                self.__comp_o = (t - self.__q_o) - inc;
                self.__q_o = t;
            }
            if self.__k < self.__n_c {
                let inc = self.__q_c * self.__em1_c - self.__comp_c;
                let t = self.__q_c + inc;
                self.__comp_c = (t - self.__q_c) - inc;
                self.__q_c = t;
            }
            self.__k = self.__k.saturating_add(1);
        }
    }
}
