//! Standard output that survives a closed pipe and reports a full disk.
//!
//! `println!` panics when stdout is gone (`tribodem inspect R.mcap | head -1`) and hides
//! ENOSPC (`> /dev/full`). Every line the CLI prints goes through [`write`]: once the reader
//! of a pipe has gone, further output is dropped quietly and the command finishes its work
//! (a `render | head` still renders every frame); any other write error is kept and turned
//! into a failing exit status by [`finish`], naming the cause.

use std::io::{ErrorKind, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

static PIPE_CLOSED: AtomicBool = AtomicBool::new(false);
static FAILURE: Mutex<Option<std::io::Error>> = Mutex::new(None);

/// Write formatted text to stdout (see the module doc).
pub fn write(args: std::fmt::Arguments) {
    if PIPE_CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args) {
        keep(e);
    }
}

fn keep(e: std::io::Error) {
    if e.kind() == ErrorKind::BrokenPipe {
        PIPE_CLOSED.store(true, Ordering::Relaxed);
        return;
    }
    let mut failure = FAILURE.lock().unwrap_or_else(|p| p.into_inner());
    failure.get_or_insert(e);
}

/// Flush stdout; the first write error other than a closed pipe, if any.
pub fn finish() -> Option<std::io::Error> {
    if !PIPE_CLOSED.load(Ordering::Relaxed) {
        if let Err(e) = std::io::stdout().lock().flush() {
            keep(e);
        }
    }
    FAILURE.lock().unwrap_or_else(|p| p.into_inner()).take()
}

/// `println!` through [`write`].
#[macro_export]
macro_rules! outln {
    () => { $crate::output::write(format_args!("\n")) };
    ($($arg:tt)*) => {{
        $crate::output::write(format_args!($($arg)*));
        $crate::output::write(format_args!("\n"));
    }};
}

/// `print!` through [`write`].
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => { $crate::output::write(format_args!($($arg)*)) };
}
