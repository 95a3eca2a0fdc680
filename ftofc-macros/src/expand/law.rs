//! The private output-feedback laws, unrolled for `p`: `__law` (regulation of the measured
//! output, or of `y - r` for the tracking variants) and `__law_traj` (a known trajectory
//! `(r, r', ..., r^(p))` whose derivatives enter the law). Both come from one template.

use super::Ctx;
use proc_macro2::TokenStream;
use quote::quote;

/// How the law reads the state: the estimates themselves, or their errors against a known
/// trajectory (`xih_i - r^(i-1)`, `y - r`, and the disturbance estimate less `r^(p)`).
#[derive(Clone, Copy)]
enum Coords {
    /// `sigma` and `v` on the estimates (`__law`).
    Plain,
    /// `sigma` and `v` on the errors against `r` (`__law_traj`).
    Trajectory,
}

/// Entry `i` (0-based) of the estimates as the law reads it.
fn x_term(cx: &Ctx, coords: Coords, i: usize) -> TokenStream {
    let x = &cx.xs[i];
    match coords {
        Coords::Plain => quote!(#x),
        Coords::Trajectory => {
            let r = &cx.rs[i];
            quote!((#x - #r))
        }
    }
}

/// The measured output as the law reads it.
fn y_term(cx: &Ctx, coords: Coords) -> TokenStream {
    match coords {
        Coords::Plain => quote!(y),
        Coords::Trajectory => {
            let r0 = &cx.rs[0];
            quote!((y - #r0))
        }
    }
}

/// `sigmah = xih_p + a_1 y + sum_{i=2}^{p-1} a_i xih_i` (`p = 1`: `sigmah = y`).
fn sigma(cx: &Ctx, coords: Coords) -> TokenStream {
    let Ctx { p, as_, .. } = cx;
    let p = *p;
    let y = y_term(cx, coords);
    if p == 1 {
        y
    } else {
        let rest = (2..p).map(|i| {
            let a = &as_[i - 1];
            let x = x_term(cx, coords, i - 1);
            quote!(+ #a * #x)
        });
        let a1 = &as_[0];
        let x_p = x_term(cx, coords, p - 1);
        quote!(#x_p + #a1 * #y #(#rest)*)
    }
}

/// The signature of the law in `coords`.
fn signature(cx: &Ctx, coords: Coords) -> TokenStream {
    let Ctx { f, n, .. } = cx;
    match coords {
        Coords::Plain => quote!(fn __law(&self, y: #f, h: #f) -> #f),
        Coords::Trajectory => quote!(fn __law_traj(&self, y: #f, r: [#f; #n], h: #f) -> #f),
    }
}

/// One law: `clamp(slew(v / b0), u_min, u_max)` for a finite `y` and the period `h`.
fn one_law(cx: &Ctx, coords: Coords) -> TokenStream {
    let Ctx {
        p,
        n,
        f,
        xs,
        as_,
        rs,
        strict,
        ..
    } = cx;
    let (p, n) = (*p, *n);
    // The law never reads xih_1 (it uses y instead).
    let law_xs = &xs[1..];
    let x_n = x_term(cx, coords, n - 1);
    let sigma = sigma(cx, coords);
    // sum_{i=1}^{p-1} a_i xih_{i+1}
    let a_terms = (1..p).map(|i| {
        let a = &as_[i - 1];
        let x = x_term(cx, coords, i);
        quote!(- #a * #x)
    });
    let destructure_a = if p > 1 {
        quote!(let [#(#as_),*] = self.__a;)
    } else {
        quote!()
    };
    let destructure_r = match coords {
        Coords::Plain => quote!(),
        Coords::Trajectory => quote!(let [#(#rs),*] = r;),
    };
    let sig = signature(cx, coords);
    let doc = match coords {
        Coords::Plain => {
            "The output-feedback law (docs/MATH.md section 5) at sample `k` for a \
                          finite `y` and period `h`: `clamp(v / b0, u_min, u_max)`, slew-limited."
        }
        Coords::Trajectory => {
            "The law on the errors against the known trajectory `r` (docs/MATH.md \
                               section 13): `v` plus the feedforward `r^(p)`."
        }
    };
    quote! {
        #[doc = #doc]
        #[inline(always)]
        #strict
        #sig {
            let [_, #(#law_xs),*] = self.__xh;
            #destructure_r
            let rho = if self.__k < self.__n_c {
                self.__inv_tc * (1.0 - 0.5 / (self.__q_c + 0.5))
            } else {
                self.__rho_sat
            };
            #destructure_a
            let s = #sigma;
            let sw = if self.__inv_phi > 0.0 {
                let ratio = s * self.__inv_phi;
                if ratio > 1.0 { 1.0 } else if ratio < -1.0 { -1.0 } else { ratio }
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
            if self.__slew {
                // At most du_max h away from the last applied input.
                let m = self.__du_max * h;
                let (lo, hi) = (self.__u_last - m, self.__u_last + m);
                if u < lo {
                    u = lo;
                }
                if u > hi {
                    u = hi;
                }
            }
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

/// `__law` and `__law_traj`.
pub(super) fn law(cx: &Ctx) -> TokenStream {
    let plain = one_law(cx, Coords::Plain);
    let traj = one_law(cx, Coords::Trajectory);
    quote!(#plain #traj)
}
