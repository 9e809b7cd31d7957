//! Long calls without the GIL that Ctrl-C stops.
//!
//! Python runs signal handlers on its main thread only, and only when that
//! thread asks (`PyErr_CheckSignals`, with the GIL). A long call made from
//! the main thread therefore arranges for SIGINT itself:
//!
//! * Unix: for the length of the call, SIGINT's handler is one that sets
//!   the work's cancel flag (the planners' `Stop`), so the work returns
//!   within an iteration; the work runs in place without the GIL (no thread
//!   hand-off: a short plan costs the same from Python as from Rust). When
//!   it returns, Python's handler is put back and, if SIGINT came, the
//!   signal is raised again, so Python's own handling (a
//!   `KeyboardInterrupt`, or the program's handler) follows as usual. A
//!   SIGINT that is ignored (`SIG_IGN`) stays ignored.
//! * Elsewhere: the work runs on the rayon pool while the main thread waits
//!   without the GIL, checking for signals every 20 ms.
//!
//! Calls from other threads, where Python delivers no signal, run the work
//! in place without the GIL.

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, OnceLock};
use std::thread::ThreadId;

use pyo3::prelude::*;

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
    #[cfg(unix)]
    {
        let guard = sigint::Guard::install(cancel);
        // A SIGINT that came just before the handler was swapped is pending
        // in Python: handle it now rather than after the work.
        py.check_signals()?;
        let out = py.detach(work);
        if guard.restore() {
            sigint::raise_again();
            py.check_signals()?;
        }
        Ok(out)
    }
    #[cfg(not(unix))]
    pooled::run_pooled(py, cancel, work)
}

/// The main thread's wait for work on the rayon pool (not Unix).
#[cfg(not(unix))]
mod pooled {
    use std::panic::{catch_unwind, AssertUnwindSafe};
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::{Arc, Condvar, Mutex};
    use std::time::Duration;

    use pyo3::exceptions::PyRuntimeError;
    use pyo3::prelude::*;

    /// How often the waiting main thread checks for signals.
    const POLL: Duration = Duration::from_millis(20);

    struct Slot<T> {
        value: Mutex<Option<std::thread::Result<T>>>,
        ready: Condvar,
    }

    /// [`run`] on the main thread without a SIGINT handler of our own.
    pub fn run_pooled<T, F>(py: Python<'_>, cancel: &Arc<AtomicBool>, work: F) -> PyResult<T>
    where
        T: Send + 'static,
        F: FnOnce() -> T + Send + 'static,
    {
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
}

/// The temporary SIGINT handler of a main-thread call (Unix).
#[cfg(unix)]
mod sigint {
    use std::ptr::null_mut;
    use std::sync::atomic::{AtomicBool, AtomicPtr, Ordering};
    use std::sync::Arc;

    /// The cancel flag of the running main-thread call (null when none).
    static TARGET: AtomicPtr<AtomicBool> = AtomicPtr::new(null_mut());
    /// Set when SIGINT arrived during the call.
    static HIT: AtomicBool = AtomicBool::new(false);

    extern "C" fn on_sigint(_: libc::c_int) {
        // Async-signal-safe: two atomic stores.
        HIT.store(true, Ordering::SeqCst);
        let p = TARGET.load(Ordering::SeqCst);
        if !p.is_null() {
            // SAFETY: `p` points into the `Arc` that the installed `Guard`
            // keeps alive until it clears `TARGET`.
            unsafe { (*p).store(true, Ordering::SeqCst) };
        }
    }

    /// Our handler in place of the previous one, until `restore` or drop.
    pub struct Guard {
        old: Option<libc::sigaction>,
        _flag: Arc<AtomicBool>,
    }

    impl Guard {
        pub fn install(flag: &Arc<AtomicBool>) -> Guard {
            // SAFETY: plain sigaction calls with valid, zero-initialized
            // structures; the handler only touches atomics.
            unsafe {
                let mut old: libc::sigaction = std::mem::zeroed();
                if libc::sigaction(libc::SIGINT, std::ptr::null(), &mut old) != 0
                    || old.sa_sigaction == libc::SIG_IGN
                {
                    return Guard {
                        old: None,
                        _flag: flag.clone(),
                    };
                }
                HIT.store(false, Ordering::SeqCst);
                TARGET.store(Arc::as_ptr(flag) as *mut AtomicBool, Ordering::SeqCst);
                let mut new: libc::sigaction = std::mem::zeroed();
                new.sa_sigaction = on_sigint as *const () as libc::sighandler_t;
                libc::sigemptyset(&mut new.sa_mask);
                new.sa_flags = libc::SA_RESTART;
                if libc::sigaction(libc::SIGINT, &new, &mut old) != 0 {
                    TARGET.store(null_mut(), Ordering::SeqCst);
                    return Guard {
                        old: None,
                        _flag: flag.clone(),
                    };
                }
                Guard {
                    old: Some(old),
                    _flag: flag.clone(),
                }
            }
        }

        /// Puts the previous handler back; `true` when SIGINT came meanwhile.
        pub fn restore(mut self) -> bool {
            self.put_back()
        }

        fn put_back(&mut self) -> bool {
            let Some(old) = self.old.take() else {
                return false;
            };
            // SAFETY: restores the handler read at install.
            unsafe {
                libc::sigaction(libc::SIGINT, &old, std::ptr::null_mut());
            }
            TARGET.store(null_mut(), Ordering::SeqCst);
            HIT.swap(false, Ordering::SeqCst)
        }
    }

    impl Drop for Guard {
        fn drop(&mut self) {
            if self.put_back() {
                raise_again();
            }
        }
    }

    /// Delivers SIGINT again, now to the restored (Python's) handler.
    pub fn raise_again() {
        // SAFETY: raise(3) with a valid signal number.
        unsafe {
            libc::raise(libc::SIGINT);
        }
    }
}
