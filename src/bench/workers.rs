//! Trials of a sweep run side by side: `count` worker threads take jobs in
//! their canonical order. With [`Workers::OneThreadPools`] each runs its
//! trials on its own one-thread rayon pool, so the parallel code inside a
//! trial stays on its worker and `--threads` bounds the CPU use. With
//! [`Workers::Plain`] the trials run on the plain threads themselves and
//! `run` chooses where their parallel work goes (the push sweep sends its
//! candidate batches to one shared pool, [`crate::push::batches`]). What a
//! trial computes depends only on its seed (never on the pool it runs on),
//! so its rows are those of a one-trial-at-a-time run; only the order in
//! which trials *finish* varies, and the suites rewrite their CSVs in
//! canonical order afterwards.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use anyhow::Result;

use crate::bench::Context;

/// What each worker thread of [`run_jobs`] runs its trials on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Workers {
    /// A one-thread rayon pool per worker: a trial's parallel code runs on its worker.
    OneThreadPools,
    /// The worker thread itself: `run` decides where parallel work goes.
    Plain,
}

/// Runs `run` on every job on `count` workers and hands each result to
/// `finish` (one at a time, in the order they complete). The first error of
/// `finish` (or a worker pool that cannot start) stops the sweep after the
/// trials already running and is returned.
pub fn run_jobs<J, R>(
    jobs: &[J],
    count: usize,
    workers: Workers,
    run: impl Fn(&J) -> R + Sync,
    finish: impl FnMut(R) -> Result<()> + Send,
) -> Result<()>
where
    J: Sync,
    R: Send,
{
    struct Shared<F> {
        finish: F,
        stop: bool,
        error: Option<anyhow::Error>,
    }
    let next = AtomicUsize::new(0);
    let shared = Mutex::new(Shared {
        finish,
        stop: false,
        error: None,
    });
    let work = || {
        let local = match workers {
            Workers::Plain => None,
            Workers::OneThreadPools => match Context::pool(1) {
                Ok(p) => Some(p),
                Err(e) => {
                    let mut s = shared.lock().unwrap();
                    s.stop = true;
                    s.error.get_or_insert(e);
                    return;
                }
            },
        };
        loop {
            if shared.lock().unwrap().stop {
                return;
            }
            let Some(job) = jobs.get(next.fetch_add(1, Ordering::SeqCst)) else {
                return;
            };
            let result = match &local {
                Some(pool) => pool.install(|| run(job)),
                None => run(job),
            };
            let mut s = shared.lock().unwrap();
            if let Err(e) = (s.finish)(result) {
                s.stop = true;
                s.error.get_or_insert(e);
            }
        }
    };
    std::thread::scope(|scope| {
        for _ in 0..count.clamp(1, jobs.len().max(1)) {
            scope.spawn(work);
        }
    });
    match shared.into_inner().unwrap().error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_job_runs_once_on_a_one_thread_pool() {
        let jobs: Vec<usize> = (0..40).collect();
        let mut seen = Vec::new();
        run_jobs(
            &jobs,
            3,
            Workers::OneThreadPools,
            |&j| (j, rayon::current_num_threads()),
            |r| {
                seen.push(r);
                Ok(())
            },
        )
        .unwrap();
        seen.sort();
        assert_eq!(seen, (0..40).map(|j| (j, 1)).collect::<Vec<_>>());
    }

    #[test]
    fn plain_workers_run_their_jobs_outside_any_pool() {
        let jobs: Vec<usize> = (0..6).collect();
        let mut seen = Vec::new();
        run_jobs(
            &jobs,
            2,
            Workers::Plain,
            |&j| (j, rayon::current_thread_index()),
            |r| {
                seen.push(r);
                Ok(())
            },
        )
        .unwrap();
        seen.sort();
        assert_eq!(seen, (0..6).map(|j| (j, None)).collect::<Vec<_>>());
    }

    #[test]
    fn the_first_error_stops_the_sweep_and_is_returned() {
        let jobs: Vec<usize> = (0..100).collect();
        let mut done = 0;
        let err = run_jobs(
            &jobs,
            2,
            Workers::OneThreadPools,
            |&j| j,
            |j| {
                done += 1;
                anyhow::ensure!(j != 5, "job {j} failed");
                Ok(())
            },
        )
        .unwrap_err();
        assert_eq!(err.to_string(), "job 5 failed");
        assert!(done < 100, "{done} jobs finished after the error");
    }
}
