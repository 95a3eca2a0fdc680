//! The public accessors (`estimates`, `set_estimates`, `time`, `samples`, `nonfinite_count`,
//! `last_u`) and `reset`.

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

        /// Time `t_k = k dt` of the next sample, in seconds.
        #[inline]
        pub fn time(&self) -> #f {
            self.__k as #f * self.__dt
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

/// `reset`: back to `t = 0`.
pub(super) fn reset(cx: &Ctx) -> TokenStream {
    let n = &cx.n;
    quote! {
        /// Back to `t = 0`: estimates zero, time-varying gains restarted, counters cleared.
        pub fn reset(&mut self) {
            self.__xh = [0.0; #n];
            self.__q_o = 0.5;
            self.__comp_o = 0.0;
            self.__q_c = 0.5;
            self.__comp_c = 0.0;
            self.__k = 0;
            self.__u_last = 0.0;
            self.__nonfinite = 0;
        }
    }
}
