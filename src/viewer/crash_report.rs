//! What the viewer leaves behind when it stops on an internal error (a panic): a report
//! with the message and where it happened, a backtrace, shadelab's version, the system,
//! the renderer and the scene on screen as TOML, written to `crash-reports/` in the folder
//! eframe keeps the settings in (`eframe::storage_dir`: on Linux `$XDG_DATA_HOME` or
//! `~/.local/share`, then `shadelab`), or to the temporary folder where there is none; one
//! line on stderr says where.
//!
//! The panic hook cannot reach the app, so the app hands over what a report needs with
//! [`remember`] every frame; the scene is cloned only when it changed, and written as TOML
//! only into a report.
//!
//! Which panics are reports: one on the viewer's thread (the frame's), written at once,
//! since the window may abort while it unwinds; one on another thread only once it reaches
//! the viewer's thread (a rayon worker's, re-raised there, unwinding out of [`run_caught`]).
//! Panics caught where they happen (the OBJ parser's, on rayon's threads) stop nothing and
//! leave no report.

use std::fmt::Write as _;
use std::io::Write as _;
use std::panic::{AssertUnwindSafe, PanicHookInfo};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard, Once, OnceLock, TryLockError};
use std::thread::ThreadId;
use std::time::{SystemTime, UNIX_EPOCH};

use shading_core::scene::Scene;

/// The app id eframe keeps the settings under (`run` gives the window the same).
const APP_ID: &str = "shadelab";

/// What the running viewer shows, as the app last handed it over.
struct Snapshot {
    renderer: String,
    scene: Scene,
}

static SNAPSHOT: Mutex<Option<Snapshot>> = Mutex::new(None);
/// The report of the last panic on another thread, written if it reaches the viewer's.
static PENDING: Mutex<Option<String>> = Mutex::new(None);
/// The thread the window runs on.
static VIEWER_THREAD: OnceLock<ThreadId> = OnceLock::new();
/// One report a run: the first panic that stops the viewer.
static WRITTEN: AtomicBool = AtomicBool::new(false);

/// Installs the panic hook on the viewer's thread (once). The previous hook still runs
/// first, so the panic's message reaches stderr as always.
pub fn install() {
    static INSTALLED: Once = Once::new();
    INSTALLED.call_once(|| {
        let _ = VIEWER_THREAD.set(std::thread::current().id());
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            previous(info);
            on_panic(info);
        }));
    });
}

/// Runs `start` (the window); a panic from another thread that unwinds out of it writes its
/// report before it goes on unwinding.
pub fn run_caught<T>(start: impl FnOnce() -> T) -> T {
    match std::panic::catch_unwind(AssertUnwindSafe(start)) {
        Ok(value) => value,
        Err(payload) => {
            if let Some(report) = lock(&PENDING).and_then(|mut p| p.take()) {
                write_once(&report);
            }
            std::panic::resume_unwind(payload)
        }
    }
}

/// The renderer line and the scene a report would name; cheap when neither changed.
pub fn remember(renderer: &str, scene: &Scene) {
    let Ok(mut snapshot) = SNAPSHOT.lock() else {
        return;
    };
    match &mut *snapshot {
        Some(s) => {
            if s.renderer != renderer {
                renderer.clone_into(&mut s.renderer);
            }
            if s.scene != *scene {
                s.scene = scene.clone();
            }
        }
        None => {
            *snapshot = Some(Snapshot {
                renderer: renderer.to_owned(),
                scene: scene.clone(),
            });
        }
    }
}

/// `mutex`'s guard if no one holds it (the panicking thread may), poisoned or not.
fn lock<T>(mutex: &Mutex<T>) -> Option<MutexGuard<'_, T>> {
    match mutex.try_lock() {
        Ok(guard) => Some(guard),
        Err(TryLockError::Poisoned(poisoned)) => Some(poisoned.into_inner()),
        Err(TryLockError::WouldBlock) => None,
    }
}

fn on_panic(info: &PanicHookInfo<'_>) {
    let report = report_text(info);
    if VIEWER_THREAD.get() == Some(&std::thread::current().id()) {
        write_once(&report);
    } else if let Some(mut pending) = lock(&PENDING) {
        *pending = Some(report);
    }
}

/// Writes `report` unless one was written, and says where on stderr.
fn write_once(report: &str) {
    if WRITTEN.swap(true, Ordering::SeqCst) {
        return;
    }
    let line = match write_report(report) {
        Some(path) => format!(
            "shadelab: the viewer stopped on an internal error; a report is in {} (please send it with a description of what you did)",
            path.display()
        ),
        None => "shadelab: the viewer stopped on an internal error; no report could be written (please send the message above with a description of what you did)".to_owned(),
    };
    let _ = writeln!(std::io::stderr(), "{line}");
}

/// The report's file: `crash-<unix seconds>.txt` in the first of the data folder's
/// `crash-reports/` and the temporary folder's `shadelab-crash-reports/` that takes it.
fn write_report(report: &str) -> Option<PathBuf> {
    let seconds = unix_seconds();
    let folders = eframe::storage_dir(APP_ID)
        .map(|d| d.join("crash-reports"))
        .into_iter()
        .chain([std::env::temp_dir().join("shadelab-crash-reports")]);
    for folder in folders {
        if std::fs::create_dir_all(&folder).is_err() {
            continue;
        }
        for n in 1..=9 {
            let name = match n {
                1 => format!("crash-{seconds}.txt"),
                _ => format!("crash-{seconds}-{n}.txt"),
            };
            let path = folder.join(name);
            if crate::atomic_file::write_atomically(&path, report.as_bytes(), false).is_ok() {
                return Some(path);
            }
        }
    }
    None
}

fn report_text(info: &PanicHookInfo<'_>) -> String {
    let seconds = unix_seconds();
    let mut text = String::new();
    let message = info
        .payload_as_str()
        .unwrap_or("(a panic without a message)");
    let location = info
        .location()
        .map_or_else(|| "unknown".to_owned(), ToString::to_string);
    let thread = std::thread::current();
    let _ = writeln!(text, "shadelab crash report\n");
    let _ = writeln!(text, "panic: {message}");
    let _ = writeln!(text, "at: {location}");
    let _ = writeln!(text, "thread: {}", thread.name().unwrap_or("unnamed"));
    let _ = writeln!(text, "version: shadelab {}", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(
        text,
        "system: {} {}",
        std::env::consts::OS,
        std::env::consts::ARCH
    );
    let _ = writeln!(text, "time: {} (unix {seconds})", utc_time(seconds));
    let snapshot = lock(&SNAPSHOT);
    let snapshot = snapshot.as_ref().and_then(|s| s.as_ref());
    let renderer = snapshot.map_or("unknown (before the first frame)", |s| &s.renderer);
    let _ = writeln!(text, "renderer: {renderer}");
    let _ = writeln!(
        text,
        "\nbacktrace:\n{}",
        std::backtrace::Backtrace::force_capture()
    );
    match snapshot {
        Some(s) => {
            let _ = writeln!(text, "\nscene (TOML, as \"Save scene\" writes it):\n");
            text.push_str(&s.scene.to_toml_string());
        }
        None => text.push_str("\nscene: unknown (before the first frame)\n"),
    }
    text
}

fn unix_seconds() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}

/// `seconds` since 1970 as `YYYY-MM-DD HH:MM:SS UTC` (Hinnant's days-to-civil).
fn utc_time(seconds: u64) -> String {
    let (days, of_day) = ((seconds / 86_400) as i64, seconds % 86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z.rem_euclid(146_097);
    let year_of_era =
        (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let mp = (5 * day_of_year + 2) / 153;
    let day = day_of_year - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02} UTC",
        of_day / 3600,
        of_day / 60 % 60,
        of_day % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_time_matches_known_dates() {
        assert_eq!(utc_time(0), "1970-01-01 00:00:00 UTC");
        assert_eq!(utc_time(951_782_400), "2000-02-29 00:00:00 UTC");
        assert_eq!(utc_time(1_767_225_599), "2025-12-31 23:59:59 UTC");
    }
}
