//! SIGINT and SIGTERM end trajopt without leaving a half-written results folder behind: both
//! are blocked in every thread and waited for by one thread of their own (`sigwait`), which
//! removes the temporary folders being written ([`trajopt::output::remove_pending`]) and exits
//! with 128 + the signal's number, as a shell reports a process ended by it. Waiting in a thread
//! rather than cleaning up in a signal handler keeps the clean-up out of async-signal context,
//! where allocating and removing directories is not allowed. A panic removes them too; SIGKILL
//! cannot be caught, and the next run into the same folder removes what it left.

/// Starts the signal thread; called first thing in `main`, before any other thread exists, so
/// that every thread inherits the blocked signals.
pub fn install() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        trajopt::output::remove_pending();
        default(info);
    }));
    #[cfg(unix)]
    block_and_wait();
}

#[cfg(unix)]
fn block_and_wait() {
    // SAFETY: sigset_t is a plain bit set that sigemptyset initialises; the calls only read and
    // write the set and this thread's signal mask.
    let set = unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        libc::sigaddset(&mut set, libc::SIGINT);
        libc::sigaddset(&mut set, libc::SIGTERM);
        if libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) != 0 {
            return;
        }
        set
    };
    let spawned = std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            let mut signal: libc::c_int = 0;
            // SAFETY: sigwait reads the set and writes the signal number it took.
            if unsafe { libc::sigwait(&set, &mut signal) } == 0 {
                trajopt::output::remove_pending();
                std::process::exit(128 + signal);
            }
        });
    if spawned.is_err() {
        // Without the thread, the signals must not stay blocked.
        // SAFETY: as above.
        unsafe {
            libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut());
        }
    }
}
