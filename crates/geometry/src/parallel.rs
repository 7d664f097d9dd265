//! Work items shared out between the threads of the current rayon pool, with the results in
//! item order.
//!
//! Rayon's parallel iterators split a loop in halves by `join`: a thread that has finished
//! its half waits on the latch of a piece that the other thread took from it, and after a
//! few rounds without work it goes to sleep; the next loop must then wake it with a system
//! call. In a 20,000-disc settling run on two threads, the second
//! thread was off its core for 13 % of the run and idle on it for another 18 %. Here no thread
//! ever waits inside a loop but the one that called it: each takes the next item until none
//! is left, and the caller alone waits for the last item to end.
//!
//! The calling thread takes items from the front, the helpers from the back, so that from
//! one loop to the next (the half-kicks, the contact kernel) each thread mostly works on the
//! same particles and finds them in its own cache.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// Run `work` on every item and return its results in item order. Which thread runs which
/// item depends on timing, never the results: each item's result depends on that item
/// alone. With `parallel` false, one thread in the pool, or fewer than two items, the items
/// run in order on the calling thread.
pub fn run_items<T, R, F>(items: Vec<T>, parallel: bool, work: F) -> Vec<R>
where
    T: Send,
    R: Send,
    F: Fn(T) -> R + Sync,
{
    let threads = rayon::current_num_threads();
    let count = items.len();
    if !parallel || threads < 2 || count < 2 {
        return items.into_iter().map(work).collect();
    }
    let slots: Vec<Mutex<Option<T>>> = items.into_iter().map(|t| Mutex::new(Some(t))).collect();
    let results: Vec<Mutex<Option<R>>> = (0..count).map(|_| Mutex::new(None)).collect();
    let queue = ItemQueue::new(count);
    let run = |k: usize| {
        let item = slots[k].lock().unwrap_or_else(|e| e.into_inner()).take();
        if let Some(item) = item {
            let result = work(item);
            *results[k].lock().unwrap_or_else(|e| e.into_inner()) = Some(result);
        }
    };
    rayon::scope(|s| {
        for _ in 1..threads.min(count) {
            s.spawn(|_| {
                while let Some(k) = queue.take_back() {
                    run(k);
                }
            });
        }
        while let Some(k) = queue.take_front() {
            run(k);
        }
    });
    results
        .into_iter()
        .map(|r| {
            r.into_inner()
                .unwrap_or_else(|e| e.into_inner())
                .expect("every item was handed out and ran")
        })
        .collect()
}

/// Split `v` into consecutive pieces at the given ascending boundaries (the first is 0, the
/// last `v.len()`): the mutable pieces of a loop's work items.
pub fn split_at_bounds<'a, T>(mut v: &'a mut [T], bounds: &[usize]) -> Vec<&'a mut [T]> {
    let mut out = Vec::with_capacity(bounds.len().saturating_sub(1));
    for w in bounds.windows(2) {
        let (head, tail) = v.split_at_mut(w[1] - w[0]);
        out.push(head);
        v = tail;
    }
    out
}

/// The items not yet handed out, `front..back`, packed in one word so that both ends move
/// by compare-and-swap.
struct ItemQueue(AtomicU64);

impl ItemQueue {
    fn new(count: usize) -> Self {
        Self(AtomicU64::new(Self::pack(0, count as u32)))
    }

    fn pack(front: u32, back: u32) -> u64 {
        (u64::from(front) << 32) | u64::from(back)
    }

    fn take(&self, from_front: bool) -> Option<usize> {
        let mut current = self.0.load(Ordering::Relaxed);
        loop {
            let (front, back) = ((current >> 32) as u32, current as u32);
            if front >= back {
                return None;
            }
            let (next, taken) = if from_front {
                (Self::pack(front + 1, back), front)
            } else {
                (Self::pack(front, back - 1), back - 1)
            };
            match self
                .0
                .compare_exchange_weak(current, next, Ordering::AcqRel, Ordering::Relaxed)
            {
                Ok(_) => return Some(taken as usize),
                Err(seen) => current = seen,
            }
        }
    }

    fn take_front(&self) -> Option<usize> {
        self.take(true)
    }

    fn take_back(&self) -> Option<usize> {
        self.take(false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pool(threads: usize) -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
    }

    #[test]
    fn every_item_runs_once_and_results_keep_item_order() {
        for threads in [1, 2, 3] {
            let out = pool(threads).install(|| {
                let items: Vec<usize> = (0..1000).collect();
                run_items(items, true, |k| k * k)
            });
            let expected: Vec<usize> = (0..1000).map(|k| k * k).collect();
            assert_eq!(out, expected, "{threads} threads");
        }
    }

    #[test]
    fn items_may_hold_mutable_slices() {
        let mut data = vec![1.0f64; 100];
        pool(2).install(|| {
            let items: Vec<&mut [f64]> = data.chunks_mut(7).collect();
            let sums = run_items(items, true, |chunk| {
                chunk.iter_mut().for_each(|x| *x *= 2.0);
                chunk.iter().sum::<f64>()
            });
            assert_eq!(sums.iter().sum::<f64>(), 200.0);
        });
        assert!(data.iter().all(|&x| x == 2.0));
    }

    #[test]
    fn serial_and_empty_runs() {
        assert!(run_items(Vec::<u8>::new(), true, |x| x).is_empty());
        assert_eq!(run_items(vec![3, 4], false, |x| x + 1), vec![4, 5]);
    }
}
