//! Long-running `sweep`: its progress on stderr (a bar on a terminal, a line every few seconds
//! otherwise) and Ctrl-C, which stops the workers so the partial result can be printed.

use crate::output::errln;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

/// Seconds between two progress lines when stderr is not a terminal (a sweep shorter than this
/// prints none).
pub(crate) const LINE_EVERY: Duration = Duration::from_secs(5);

/// Progress of `total` runs: the indicatif bar on a terminal (as before), else a plain line
/// `sweep: N/TOTAL runs, S s elapsed` on stderr every [`LINE_EVERY`].
pub(crate) struct Progress {
    bar: Option<indicatif::ProgressBar>,
    total: usize,
    done: AtomicUsize,
    start: Instant,
    last_line: Mutex<Instant>,
}

impl Progress {
    /// A reporter for `total` runs, chosen by whether stderr is a terminal.
    pub(crate) fn new(total: usize) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total as u64);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} runs {elapsed_precise} eta {eta}",
            ) {
                b.set_style(style);
            }
            b
        });
        let now = Instant::now();
        Progress {
            bar,
            total,
            done: AtomicUsize::new(0),
            start: now,
            last_line: Mutex::new(now),
        }
    }

    /// One more run finished (called from the worker threads).
    pub(crate) fn inc(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(b) = &self.bar {
            b.inc(1);
            return;
        }
        let Ok(mut last) = self.last_line.try_lock() else {
            return; // another worker is printing
        };
        if last.elapsed() >= LINE_EVERY {
            *last = Instant::now();
            errln!(
                "sweep: {done}/{} runs, {:.0} s elapsed",
                self.total,
                self.start.elapsed().as_secs_f64()
            );
        }
    }

    /// Removes the bar (a finished or interrupted sweep).
    pub(crate) fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// The process-wide Ctrl-C flag: installed on first use, set by SIGINT (a second Ctrl-C ends
/// the process at once with [`EXIT_INTERRUPTED`]). `None` when no handler could be installed.
pub(crate) fn interrupt_flag() -> Option<Arc<AtomicBool>> {
    static FLAG: OnceLock<Option<Arc<AtomicBool>>> = OnceLock::new();
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        let f = Arc::clone(&flag);
        ctrlc::set_handler(move || {
            if f.swap(true, Ordering::SeqCst) {
                std::process::exit(i32::from(EXIT_INTERRUPTED));
            }
        })
        .ok()
        .map(|()| flag)
    })
    .clone()
}

/// Exit code of a sweep stopped by Ctrl-C: 128 + SIGINT, what a shell reports for a process
/// killed by Ctrl-C, so a script or CI step sees "interrupted", neither a result (0) nor a
/// diverged run (1).
pub(crate) const EXIT_INTERRUPTED: u8 = 130;
