//! Where a simulation's parallel passes run: its own pool of the `threads` workers it was given,
//! or, by default, rayon's global pool, and one thread for a small assembly.

use std::sync::Arc;

use rayon::{ThreadPool, ThreadPoolBuilder};

use crate::error::Error;

/// The most worker threads a simulation takes: each is an OS thread, and a pool of a million (a
/// slip of the keyboard) would take minutes to start before failing.
pub const MAX_THREADS: usize = 1024;

/// Below this many particles a simulation given no thread count runs on one thread: handing each
/// of a step's passes to a second thread and waiting for it costs more than the half of the pass
/// it takes. Measured on 2 cores only, cutting: wet, one thread is faster by 9 % at 973 particles
/// and 8 % at 1,286; dry, by 16 % at 973, where two are faster by 11 % at 1,286; at 1,644 two are
/// faster by a quarter (benchmarks/RESULTS.md, "Thread pools"). On more cores the crossing may
/// lie higher. Results do not depend on the thread count, so this changes only the time; a count
/// given is kept.
pub const SERIAL_BELOW: usize = 1_300;

/// The simulation's own pool of `threads` workers; None runs on rayon's global pool.
pub(crate) fn thread_pool(threads: Option<usize>) -> Result<Option<Arc<ThreadPool>>, Error> {
    threads
        .map(|t| ThreadPoolBuilder::new().num_threads(t).build().map(Arc::new).map_err(|e| Error::invalid("threads", e.to_string())))
        .transpose()
}

thread_local! {
    /// One worker for the small simulations stepped from this thread (None if it could not be
    /// started: they then run on the global pool). One for each calling thread, so that small
    /// simulations stepped from several threads at once do not queue for a single worker.
    static ONE_THREAD: Option<ThreadPool> =
        ThreadPoolBuilder::new().num_threads(1).thread_name(|_| "smsdem-serial".into()).build().ok();
}

/// Runs `op`, the work of a simulation of `particles` particles, as one job of its `own` pool;
/// without one, as one job of rayon's global pool, or of this thread's one worker below
/// SERIAL_BELOW particles, or, called from a pool's thread, on it. As one job, each parallel pass
/// inside it is a pool thread's own work: called from outside the pool, a pass would be sent to it
/// and waited for, a round trip between threads a pass, some ten a step (a third of the step of a
/// 1,000-particle cut, benchmarks/RESULTS.md, "Thread pools").
pub(crate) fn run<R: Send>(own: Option<&ThreadPool>, particles: usize, op: impl FnOnce() -> R + Send) -> R {
    if let Some(pool) = own {
        return pool.install(op);
    }
    if rayon::current_thread_index().is_some() {
        // Already a job of some pool: its passes are that pool's own work.
        return op();
    }
    if particles < SERIAL_BELOW && ONE_THREAD.with(Option::is_some) {
        return ONE_THREAD.with(|one| one.as_ref().expect("checked just above").install(op));
    }
    // Called from outside any pool, scope() runs its closure in the global pool.
    rayon::scope(|_| op())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Where `op` ran: the number of threads of its pool, and whether it ran on one of them.
    fn place(own: Option<&ThreadPool>, particles: usize) -> (usize, bool) {
        run(own, particles, || (rayon::current_num_threads(), rayon::current_thread_index().is_some()))
    }

    #[test]
    fn a_simulation_runs_inside_a_pool_on_one_thread_when_small_unless_given_a_count() {
        let global = rayon::current_num_threads();
        assert_eq!(place(None, SERIAL_BELOW - 1), (1, true));
        // On a pool thread, not the caller's: each pass would otherwise be a round trip.
        assert_eq!(place(None, SERIAL_BELOW), (global, true));
        let two = thread_pool(Some(2)).unwrap().unwrap();
        assert_eq!(place(Some(&two), 10), (2, true));
        assert_eq!(place(Some(&two), SERIAL_BELOW * 10), (2, true));
        // Inside a pool's job, a simulation's work stays in that pool.
        assert_eq!(two.install(|| place(None, 10)), (2, true));
    }

    #[test]
    fn small_simulations_stepped_from_two_threads_at_once_get_a_worker_each() {
        let worker = || std::thread::spawn(|| run(None, 10, || std::thread::current().id())).join().unwrap();
        let (a, b) = (worker(), worker());
        assert_ne!(a, b);
    }
}
