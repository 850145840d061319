//! Progress and Ctrl+C for the long runs (`animate`, `bench`, `check --submissions`).
//!
//! On a terminal the progress is a bar with an ETA on stderr; in a pipe, a log or a test
//! it is each run's plain lines. Ctrl+C (SIGINT, and
//! SIGTERM) only sets a flag: a run looks at it between frames, configurations or
//! submissions and stops there with [`Interrupted`], which the dispatcher turns into one
//! line and exit status 130. Since every run writes its files only at the end, and each
//! all or nothing, a stopped run writes nothing.

use std::io::IsTerminal;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// From here on, Ctrl+C (SIGINT) and SIGTERM set the flag [`interrupted`] reads instead of
/// ending the process. Installed once per process; later calls do nothing.
pub fn catch_interrupts() {
    static INSTALLED: OnceLock<()> = OnceLock::new();
    INSTALLED.get_or_init(|| {
        // Where no handler can be installed, Ctrl+C keeps its default: it ends the process,
        // which the all-or-nothing writes survive too.
        let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
    });
}

/// Whether Ctrl+C (or SIGTERM) arrived since [`catch_interrupts`].
#[must_use]
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// A run stopped by Ctrl+C before it wrote anything: "shadelab animate: interrupted after
/// 37 of 400 frames; nothing was written". The dispatcher prints it as it is and exits
/// with 130, the shell's status for SIGINT.
#[derive(Debug)]
pub struct Interrupted {
    pub command: &'static str,
    /// How far it got, e.g. " after 37 of 400 frames" (empty, or starting with a space).
    pub when: String,
}

impl Interrupted {
    /// The exit status of an interrupted run (128 + SIGINT).
    pub const EXIT_STATUS: u8 = 130;
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "shadelab {}: interrupted{}; nothing was written",
            self.command, self.when
        )
    }
}

impl std::error::Error for Interrupted {}

/// The bar's look: "shadelab animate [=====>    ] 37/400 frames, 41 ms a frame (2s, ETA 15s)".
const BAR_TEMPLATE: &str = "{prefix} [{wide_bar}] {pos}/{len} {msg} ({elapsed}, ETA {eta})";

/// One run's progress reporter: a bar on stderr when stderr is a terminal, else nothing
/// but the lines the run prints with [`Progress::plain`] and [`Progress::println`].
pub struct Progress {
    bar: Option<ProgressBar>,
    unit: &'static str,
}

impl Progress {
    /// `total` steps of `unit` ("frames"), the bar prefixed with `prefix` ("shadelab
    /// animate").
    pub fn new(prefix: &'static str, total: usize, unit: &'static str) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let style = ProgressStyle::with_template(BAR_TEMPLATE)
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> ");
            let bar =
                ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr())
                    .with_style(style)
                    .with_prefix(prefix)
                    .with_message(unit);
            // The clock and the ETA move between steps too (a bench configuration can take
            // seconds).
            bar.enable_steady_tick(Duration::from_millis(250));
            bar
        });
        Self { bar, unit }
    }

    /// `done` steps are done.
    pub fn advance(&self, done: usize) {
        if let Some(bar) = &self.bar {
            bar.set_position(done as u64);
        }
    }

    /// Says more after the unit on the bar ("41 ms a frame").
    pub fn message(&self, text: &str) {
        if let Some(bar) = &self.bar {
            bar.set_message(format!("{}, {text}", self.unit));
        }
    }

    /// A line on stderr only where there is no bar (in a pipe): the bar says it otherwise.
    pub fn plain(&self, line: &str) {
        if self.bar.is_none() {
            eprintln!("{line}");
        }
    }

    /// A line on stderr in either case: above the bar, or as it is.
    pub fn println(&self, line: &str) {
        match &self.bar {
            Some(bar) => bar.println(line),
            None => eprintln!("{line}"),
        }
    }

    /// Runs `f` with the bar off the screen, for printing on stdout.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        match &self.bar {
            Some(bar) => bar.suspend(f),
            None => f(),
        }
    }
}

impl Drop for Progress {
    /// The bar leaves the screen: what the run prints next (its result or its error) stands
    /// alone.
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bar_template_parses() {
        assert!(ProgressStyle::with_template(BAR_TEMPLATE).is_ok());
    }

    #[test]
    fn the_interrupted_line_says_what_was_kept() {
        let line = Interrupted {
            command: "animate",
            when: " after 37 of 400 frames".into(),
        }
        .to_string();
        assert_eq!(
            line,
            "shadelab animate: interrupted after 37 of 400 frames; nothing was written"
        );
    }
}
