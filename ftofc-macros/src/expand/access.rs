//! The public accessors (`estimates`, `set_estimates`, `time`, `samples`, `nonfinite_count`,
//! `last_u`), `reset` and the bumpless `reset_to`.

use super::Ctx;
use proc_macro2::TokenStream;
use quote::quote;

/// The read accessors and `set_estimates`.
pub(super) fn accessors(cx: &Ctx) -> TokenStream {
    let Ctx { n, f, .. } = cx;
    quote! {
        /// Current estimates `[xih_1, ..., xih_{p+1}]` (for the next sample); the last
        /// entry estimates the generalized disturbance `Delta`.
        #[inline]
        pub fn estimates(&self) -> [#f; #n] {
            self.__xh
        }

        /// Overrides the estimates (for example to start the observer at a known state).
        #[inline]
        pub fn set_estimates(&mut self, xh: [#f; #n]) {
            self.__xh = xh;
        }

        /// Time of the next sample in seconds: `t_k = k dt`, plus the sum of
        /// `(h - dt)` over the measured periods `h` given to the `*_with_period` methods.
        #[inline]
        pub fn time(&self) -> #f {
            self.__k as #f * self.__dt + self.__t_off
        }

        /// Number of samples processed since the last reset.
        #[inline]
        pub fn samples(&self) -> u64 {
            self.__k
        }

        /// Number of skipped samples (non-finite `y`, non-finite `u` given to
        /// [`Self::observe`], or overflowing state).
        #[inline]
        pub fn nonfinite_count(&self) -> u64 {
            self.__nonfinite
        }

        /// The last finite control returned by [`Self::step`] or input accepted by
        /// [`Self::observe`]; `0` before the first sample.
        #[inline]
        pub fn last_u(&self) -> #f {
            self.__u_last
        }
    }
}

/// `reset`: back to `t = 0`; `reset_to(y)`: the same, starting from the measurement.
pub(super) fn reset(cx: &Ctx) -> TokenStream {
    let Ctx { n, f, .. } = cx;
    quote! {
        /// Back to `t = 0`: estimates zero, time-varying gains restarted, counters cleared.
        pub fn reset(&mut self) {
            self.__xh = [0.0; #n];
            self.__q_o = 0.5;
            self.__comp_o = 0.0;
            self.__q_c = 0.5;
            self.__comp_c = 0.0;
            self.__k = 0;
            self.__n_o = self.__n_o0;
            self.__n_c = self.__n_c0;
            self.__t_off = 0.0;
            self.__u_last = 0.0;
            self.__nonfinite = 0;
        }

        /// Bumpless start from the measurement `y` (the observer's coordinates: `y - r`
        /// for the tracking methods, `y` for the others): [`Self::reset`], then
        /// `xih_1 = y`, the rest zero, time restarted.
        ///
        /// The first control is the same as after `reset` (the law reads `y`, not `xih_1`);
        /// what changes is the first observer update: its innovation `y - xih_1` is zero
        /// instead of `y`, so the large early gains `g_i(0)` do not kick the estimates
        /// (the disturbance estimate in particular) and the second control does not jump
        /// (docs/MATH.md section 13). A non-finite `y` is ignored (plain `reset`).
        pub fn reset_to(&mut self, y: #f) {
            self.reset();
            if y.is_finite() {
                let [x1, ..] = &mut self.__xh;
                *x1 = y;
            }
        }
    }
}
