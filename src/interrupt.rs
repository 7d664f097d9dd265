//! Ctrl-C and SIGTERM stop a run cleanly.
//!
//! The first SIGINT or SIGTERM sets a flag that the simulation checks after every step
//! (`Simulation::interrupt`): the step in progress finishes, and the command writes its last
//! chunk, the footer and its summary, marked interrupted. A second signal ends the process at
//! once (exit status 130), for a user who does not want to wait.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

struct Handlers {
    flag: Arc<AtomicBool>,
    signal: Arc<AtomicUsize>,
}

static HANDLERS: OnceLock<Option<Handlers>> = OnceLock::new();

/// Install the handlers (once per process) and return the flag they set; `None` where they
/// could not be installed (the run then stops as the default handler stops it).
pub fn flag() -> Option<Arc<AtomicBool>> {
    HANDLERS
        .get_or_init(install)
        .as_ref()
        .map(|h| Arc::clone(&h.flag))
}

fn install() -> Option<Handlers> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let flag = Arc::new(AtomicBool::new(false));
    let signal = Arc::new(AtomicUsize::new(0));
    for sig in [SIGINT, SIGTERM] {
        // order matters: the shutdown check sees the flag as the earlier signal left it
        signal_hook::flag::register_conditional_shutdown(sig, 130, Arc::clone(&flag)).ok()?;
        signal_hook::flag::register(sig, Arc::clone(&flag)).ok()?;
        signal_hook::flag::register_usize(sig, Arc::clone(&signal), sig as usize).ok()?;
    }
    Some(Handlers { flag, signal })
}

/// The name of the signal received, if any.
pub fn received() -> Option<&'static str> {
    let h = HANDLERS.get()?.as_ref()?;
    if !h.flag.load(Ordering::Relaxed) {
        return None;
    }
    Some(match h.signal.load(Ordering::Relaxed) as i32 {
        signal_hook::consts::SIGTERM => "SIGTERM",
        _ => "SIGINT",
    })
}

/// The exit status of a command stopped by a signal: 128 + its number, as shells report it.
pub fn exit_code() -> std::process::ExitCode {
    match received() {
        Some("SIGTERM") => std::process::ExitCode::from(143),
        _ => std::process::ExitCode::from(130),
    }
}
