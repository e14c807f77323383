//! Where the planner's candidate batches run.
//!
//! A batch is one parallel pass over candidate pushes: the N random pushes
//! of a local-planner iteration (Alg. 2–3), or the tracker's candidates
//! during execution. By default a batch runs on the caller's rayon pool.
//! [`on_pool`] hands a thread a shared pool instead: its batches then go to
//! that pool, while the planning between batches (x_rand, the nearest node,
//! the tree) stays on the thread itself. Trials planned on several such
//! threads share the pool's workers batch by batch, so when one trial ends
//! the others' batches get its workers. What a batch computes never depends
//! on the pool it ran on (every candidate draws from its own seeded stream
//! and the results are collected in candidate order).

use std::cell::RefCell;
use std::sync::Arc;

use rayon::ThreadPool;

thread_local! {
    static SHARED: RefCell<Option<Arc<ThreadPool>>> = const { RefCell::new(None) };
}

/// Runs `f` with every candidate batch started on this thread going to
/// `pool` (batches already inside a pool stay there).
pub fn on_pool<R>(pool: &Arc<ThreadPool>, f: impl FnOnce() -> R) -> R {
    struct Restore(Option<Arc<ThreadPool>>);
    impl Drop for Restore {
        fn drop(&mut self) {
            SHARED.with(|s| *s.borrow_mut() = self.0.take());
        }
    }
    let _restore = Restore(SHARED.with(|s| s.borrow_mut().replace(pool.clone())));
    f()
}

/// Runs one candidate batch `f`: on the pool [`on_pool`] set for this
/// thread, else where the caller is.
pub(crate) fn run<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    match SHARED.with(|s| s.borrow().clone()) {
        Some(pool) => pool.install(f),
        None => f(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_batch_goes_to_the_shared_pool_and_only_while_it_is_set() {
        let pool = Arc::new(
            rayon::ThreadPoolBuilder::new()
                .num_threads(3)
                .build()
                .unwrap(),
        );
        let outside = run(rayon::current_thread_index);
        assert_eq!(outside, None, "a plain thread's batch runs on the thread");
        let inside = on_pool(&pool, || {
            (
                run(rayon::current_num_threads),
                run(rayon::current_thread_index),
            )
        });
        assert_eq!(inside.0, 3);
        assert!(inside.1.is_some(), "the batch ran on a pool worker");
        assert_eq!(run(rayon::current_thread_index), None, "restored");
    }
}
