//! A long run's link to the outside ([`SimConfig::watch`](crate::SimConfig)): every
//! [`WATCH_EVERY`] samples the harness publishes how many samples it has done (for a progress
//! display) and stops, with the result of the samples so far, once the stop flag is set (the
//! command line's Ctrl-C). Both are `'static` atomics so that the settings stay `Copy`.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Samples between two looks at a [`Watch`]: a few milliseconds of simulation, so a stop is
/// honoured at once while the loop pays one countdown per sample.
pub const WATCH_EVERY: usize = 1 << 14;

/// Where a run reports its progress and reads its stop request.
#[derive(Clone, Copy, Debug)]
pub struct Watch {
    /// Set by the caller to stop the run at its next look.
    pub stop: &'static AtomicBool,
    /// Samples done so far (written by the harness at each look and at the end).
    pub done: &'static AtomicUsize,
}

impl Watch {
    /// Publishes `samples` done; `true` when the run should stop.
    #[inline]
    pub(crate) fn look(&self, samples: usize) -> bool {
        self.done.store(samples, Ordering::Relaxed);
        self.stop.load(Ordering::Relaxed)
    }
}

/// Two watches are equal when they watch the same flags.
impl PartialEq for Watch {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.stop, other.stop) && std::ptr::eq(self.done, other.done)
    }
}
