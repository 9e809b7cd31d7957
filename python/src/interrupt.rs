//! Long calls without the GIL that Ctrl-C stops.
//!
//! Python runs signal handlers on its main thread only, and only when that
//! thread asks (`PyErr_CheckSignals`, which needs the GIL). So a long call
//! made from the main thread runs its work on the rayon pool while the main
//! thread waits without the GIL, waking every 20 ms to check for signals;
//! on a `KeyboardInterrupt` (or any exception a handler raises) it sets the
//! work's cancel flag (the planners' `Stop`), waits for the work to return,
//! and raises. Calls from other threads, where no signal can arrive, run
//! the work in place without the GIL.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, OnceLock};
use std::thread::ThreadId;
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// How often the waiting main thread checks for signals.
const POLL: Duration = Duration::from_millis(20);

static MAIN: OnceLock<Option<ThreadId>> = OnceLock::new();

/// Records Python's main thread (call at import).
pub fn init(py: Python<'_>) -> PyResult<()> {
    let threading = py.import("threading")?;
    let main = threading.call_method0("main_thread")?;
    let current = threading.call_method0("current_thread")?;
    let id = main.is(&current).then(|| std::thread::current().id());
    let _ = MAIN.set(id);
    Ok(())
}

fn on_main_thread(py: Python<'_>) -> bool {
    match MAIN.get() {
        Some(Some(id)) => *id == std::thread::current().id(),
        // Imported from another thread: ask Python.
        _ => py
            .import("threading")
            .and_then(|t| {
                let m = t.call_method0("main_thread")?;
                Ok(m.is(&t.call_method0("current_thread")?))
            })
            .unwrap_or(false),
    }
}

struct Slot<T> {
    value: Mutex<Option<std::thread::Result<T>>>,
    ready: Condvar,
}

/// Runs `work` without the GIL, stoppable by Ctrl-C through `cancel` (see
/// the module docs). `work` must return soon after `cancel` is set.
pub fn run<T, F>(py: Python<'_>, cancel: &Arc<AtomicBool>, work: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce() -> T + Send + 'static,
{
    if !on_main_thread(py) {
        return Ok(py.detach(work));
    }
    let slot = Arc::new(Slot {
        value: Mutex::new(None),
        ready: Condvar::new(),
    });
    let s = slot.clone();
    rayon::spawn(move || {
        let r = catch_unwind(AssertUnwindSafe(work));
        let mut v = s.value.lock().unwrap_or_else(|p| p.into_inner());
        *v = Some(r);
        s.ready.notify_one();
    });
    let wait = |timeout: Option<Duration>| {
        let g = slot.value.lock().unwrap_or_else(|p| p.into_inner());
        let mut g = match timeout {
            Some(t) => {
                slot.ready
                    .wait_timeout_while(g, t, |v| v.is_none())
                    .unwrap_or_else(|p| p.into_inner())
                    .0
            }
            None => slot
                .ready
                .wait_while(g, |v| v.is_none())
                .unwrap_or_else(|p| p.into_inner()),
        };
        g.take()
    };
    loop {
        if let Some(r) = py.detach(|| wait(Some(POLL))) {
            return r.map_err(|_| PyRuntimeError::new_err("armplan: the work panicked"));
        }
        if let Err(e) = py.check_signals() {
            cancel.store(true, Ordering::Relaxed);
            let _ = py.detach(|| wait(None));
            return Err(e);
        }
    }
}
