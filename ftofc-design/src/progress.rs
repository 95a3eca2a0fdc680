//! Long-running commands (`simulate`, `sweep`, `tune`): their progress on stderr (a bar on a
//! terminal, a line every few seconds otherwise) and Ctrl-C.
//!
//! Ctrl-C (SIGINT) has one handler for the process, installed on first use. While a command
//! [`listen`]s (its computation runs), the first Ctrl-C only sets the stop flag: the command
//! stops its work, prints the partial result and exits with [`EXIT_INTERRUPTED`]. Any other
//! Ctrl-C (a second one, or one while nothing listens, such as during a file write) ends the
//! process at once with [`EXIT_INTERRUPTED`], after removing the temporary files of writes in
//! progress ([`crate::output::exit_interrupted`]): an output is written whole or not at all.

use crate::output::errln;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

/// Seconds between two progress lines when stderr is not a terminal (a command shorter than
/// this prints none).
pub(crate) const LINE_EVERY: Duration = Duration::from_secs(5);

/// Progress of `total` units of work: the indicatif bar on a terminal, else a plain line
/// `COMMAND: N/TOTAL UNIT, S s elapsed` on stderr every [`LINE_EVERY`].
pub(crate) struct Progress {
    bar: Option<indicatif::ProgressBar>,
    command: &'static str,
    unit: &'static str,
    total: usize,
    done: AtomicUsize,
    start: Instant,
    last_line: Mutex<Instant>,
}

impl Progress {
    /// A reporter of `command` for `total` `unit`s (`"sweep"`, `"runs"`), chosen by whether
    /// stderr is a terminal.
    pub(crate) fn new(total: usize, command: &'static str, unit: &'static str) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total as u64);
            if let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
                "{{bar:40}} {{pos}}/{{len}} {unit} {{elapsed_precise}} eta {{eta}}"
            )) {
                b.set_style(style);
            }
            b
        });
        let now = Instant::now();
        Progress {
            bar,
            command,
            unit,
            total,
            done: AtomicUsize::new(0),
            start: now,
            last_line: Mutex::new(now),
        }
    }

    /// One more unit finished (called from the worker threads).
    pub(crate) fn inc(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(b) = &self.bar {
            b.inc(1);
            return;
        }
        self.line(done);
    }

    /// `done` units finished so far (a single worker that counts itself).
    pub(crate) fn set(&self, done: usize) {
        self.done.store(done, Ordering::Relaxed);
        match &self.bar {
            Some(b) => b.set_position(done as u64),
            None => self.line(done),
        }
    }

    /// The plain progress line, if [`LINE_EVERY`] has passed since the last one.
    fn line(&self, done: usize) {
        let Ok(mut last) = self.last_line.try_lock() else {
            return; // another worker is printing
        };
        if last.elapsed() >= LINE_EVERY {
            *last = Instant::now();
            errln!(
                "{}: {done}/{} {}, {:.0} s elapsed",
                self.command,
                self.total,
                self.unit,
                self.start.elapsed().as_secs_f64()
            );
        }
    }

    /// Removes the bar (finished, interrupted or failed work).
    pub(crate) fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// The stop flag the first Ctrl-C sets while a command [`listen`]s.
static STOP: AtomicBool = AtomicBool::new(false);

/// Whether a command is listening (see the module doc).
static LISTENING: AtomicBool = AtomicBool::new(false);

/// Installs the process's Ctrl-C handler (once; later calls do nothing). Without a handler (it
/// could not be installed) Ctrl-C keeps its default action and [`STOP`] is never set.
pub(crate) fn install_handler() {
    static INSTALLED: OnceLock<bool> = OnceLock::new();
    INSTALLED.get_or_init(|| {
        ctrlc::set_handler(|| {
            // Only the first Ctrl-C of a listening phase returns (having set the flag).
            if !LISTENING.load(Ordering::SeqCst) || STOP.swap(true, Ordering::SeqCst) {
                crate::output::exit_interrupted();
            }
        })
        .is_ok()
    });
}

/// A command's interruptible phase: while it lives, the first Ctrl-C sets [`Listen::stop`]
/// instead of ending the process. Dropping it ends the phase (before the outputs are written).
pub(crate) struct Listen(());

/// Starts an interruptible phase (installing the handler, clearing the stop flag).
pub(crate) fn listen() -> Listen {
    install_handler();
    STOP.store(false, Ordering::SeqCst);
    LISTENING.store(true, Ordering::SeqCst);
    Listen(())
}

impl Listen {
    /// The stop flag: set by the first Ctrl-C of this phase.
    pub(crate) fn stop(&self) -> &'static AtomicBool {
        &STOP
    }
}

impl Drop for Listen {
    fn drop(&mut self) {
        LISTENING.store(false, Ordering::SeqCst);
    }
}

/// Exit code of a command stopped by Ctrl-C: 128 + SIGINT, what a shell reports for a process
/// killed by Ctrl-C, so a script or CI step sees "interrupted", neither a result (0) nor a
/// failed check or diverged run (1).
pub(crate) const EXIT_INTERRUPTED: u8 = 130;
