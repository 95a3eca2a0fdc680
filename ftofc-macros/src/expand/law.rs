//! The private output-feedback law `__law`: the sliding variable and the switching term,
//! unrolled for `p`.

use super::Ctx;
use proc_macro2::TokenStream;
use quote::quote;

/// `sigmah = xih_p + a_1 y + sum_{i=2}^{p-1} a_i xih_i` (`p = 1`: `sigmah = y`).
fn sigma(cx: &Ctx) -> TokenStream {
    let Ctx { p, xs, as_, .. } = cx;
    let p = *p;
    let x_p = &xs[p - 1];
    if p == 1 {
        quote!(y)
    } else {
        let rest = (2..p).map(|i| {
            let a = &as_[i - 1];
            let x = &xs[i - 1];
            quote!(+ #a * #x)
        });
        let a1 = &as_[0];
        quote!(#x_p + #a1 * y #(#rest)*)
    }
}

/// `__law`: `clamp(v / b0, u_min, u_max)` for a finite `y`.
pub(super) fn law(cx: &Ctx) -> TokenStream {
    let Ctx {
        p,
        n,
        f,
        xs,
        as_,
        strict,
        ..
    } = cx;
    let (p, n) = (*p, *n);
    // The law never reads xih_1 (it uses y instead).
    let law_xs = &xs[1..];
    let x_n = &xs[n - 1];
    let sigma = sigma(cx);
    // sum_{i=1}^{p-1} a_i xih_{i+1}
    let a_terms = (1..p).map(|i| {
        let a = &as_[i - 1];
        let x = &xs[i];
        quote!(- #a * #x)
    });
    let destructure_a = if p > 1 {
        quote!(let [#(#as_),*] = self.__a;)
    } else {
        quote!()
    };
    quote! {
        /// The output-feedback law (docs/MATH.md section 5) at sample `k` for a finite `y`:
        /// `clamp(v / b0, u_min, u_max)`.
        #[inline(always)]
        #strict
        fn __law(&self, y: #f) -> #f {
            let [_, #(#law_xs),*] = self.__xh;
            let rho = if self.__k < self.__n_c {
                self.__inv_tc * (1.0 - 0.5 / (self.__q_c + 0.5))
            } else {
                0.0
            };
            #destructure_a
            let s = #sigma;
            let sw = if self.__inv_phi > 0.0 {
                let r = s * self.__inv_phi;
                if r > 1.0 { 1.0 } else if r < -1.0 { -1.0 } else { r }
            } else {
                // sgn(s) (0 for s = 0 or NaN) as a difference of two selects: no branch
                // on the sign, which chatters in sliding mode and mispredicts.
                let pos: #f = if s > 0.0 { 1.0 } else { 0.0 };
                let neg: #f = if s < 0.0 { 1.0 } else { 0.0 };
                pos - neg
            };
            let v = -(rho + self.__k2) * s #(#a_terms)* - #x_n - self.__theta * sw;
            // `v * 1` and a clamp to `(-inf, inf)` change no bit (NaN included): skip
            // them when they are no-ops, they sit on the control loop's critical path.
            let mut u = if self.__unit_b0 { v } else { v * self.__inv_b0 };
            if self.__limited {
                if u < self.__u_min {
                    u = self.__u_min;
                }
                if u > self.__u_max {
                    u = self.__u_max;
                }
            }
            u
        }
    }
}
