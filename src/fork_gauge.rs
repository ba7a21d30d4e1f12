//! Whether a run's two-way forks pay, learned from the wall time of its steps.
//!
//! Handing half a job to the other core costs a wake-up of the parked helper, and on a
//! shared virtual machine that cost varies by orders of magnitude with the host's load:
//! measured on the 2-core VM this was built on (2026-12-22), the straight SML study took
//! 12.3–13.1 s with every per-step job forked and 8.3–8.9 s with all of them inline,
//! though forking had paid on the same machine days before, and the 17-span transition
//! study still ran faster forked (33.6 s against 40.1 s). Timing each call site on its
//! own misleads: a lone fork pays the full wake-up, while forks that follow each other
//! find the helper still spinning. So the choice is made for the whole step: a run
//! ([`ForkPolicy`], held by the simulation) times blocks of [`BLOCK`] steps with forks on
//! and with forks off (exponential averages of the time per step), takes the faster, and
//! after [`EXPLORE`] blocks × (slower / faster) × a backoff runs one block the other way
//! to notice a change. The backoff doubles each time such a block confirms the choice
//! and falls back to 1 when it reverses it, so a run whose choice holds spends ever less
//! of its time on the slower way: with forks 1.3× slower, one block in 10.4 costs 2.9 %
//! of the run, and after a few confirmations one in 83 costs 0.4 % (the interval is at
//! most [`MAX_INTERVAL`] blocks, 2 000–6 000 steps, a few seconds of a shell run). The
//! halves compute the same values either way, so the choice never changes a result.

use std::cell::Cell;
use std::time::{Duration, Instant};

/// Steps per timed block.
pub const BLOCK: usize = 50;
/// Blocks between two runs of the slower way, when the two take about the same time.
pub const EXPLORE: usize = 8;
/// The most that interval grows for a way that is much slower.
pub const MAX_BACKOFF: f64 = 8.0;
/// The longest interval between two runs of the slower way, blocks.
pub const MAX_INTERVAL: f64 = 128.0;
/// Weight of the newest block in the averages.
const WEIGHT: f64 = 0.25;

thread_local! {
    /// Whether `two_way` may fork on this thread (on unless a run's policy says off).
    static FORKING: Cell<bool> = const { Cell::new(true) };
}

/// Whether forks are on for the current thread.
pub fn forking() -> bool {
    FORKING.with(Cell::get)
}

/// A run's choice between forked and inline two-way jobs, from its own step times.
#[derive(Debug, Clone)]
pub struct ForkPolicy {
    /// The way of the current block.
    fork: bool,
    /// Steps timed in the current block and when it started.
    steps: usize,
    start: Option<Instant>,
    /// Blocks since the slower way last ran.
    since: usize,
    /// Average wall time per step, s: [inline, forked] (NaN: not timed yet).
    avg: [f64; 2],
    /// Factor on the interval between runs of the slower way (doubled per confirmation).
    backoff: f64,
    /// The faster way before the block just run, when that block ran the slower way.
    explored: Option<bool>,
}

impl Default for ForkPolicy {
    fn default() -> Self {
        ForkPolicy {
            fork: true,
            steps: 0,
            start: None,
            since: 0,
            avg: [f64::NAN; 2],
            backoff: 1.0,
            explored: None,
        }
    }
}

impl ForkPolicy {
    /// Before a step: set this thread's forking to the current block's way.
    pub fn begin_step(&mut self) {
        if self.start.is_none() {
            self.start = Some(Instant::now());
        }
        FORKING.with(|f| f.set(self.fork));
    }

    /// After a step: close the block when it is full and choose the next block's way.
    pub fn end_step(&mut self) {
        self.steps += 1;
        if self.steps < BLOCK {
            return;
        }
        let took = self.start.map_or(Duration::ZERO, |s| s.elapsed());
        self.record(self.fork, took.as_secs_f64() / self.steps as f64);
        self.steps = 0;
        self.start = None;
        self.fork = self.next_way();
        FORKING.with(|f| f.set(true));
    }

    fn record(&mut self, fork: bool, per_step: f64) {
        let a = &mut self.avg[usize::from(fork)];
        *a = if a.is_nan() {
            per_step
        } else {
            *a + WEIGHT * (per_step - *a)
        };
    }

    /// Each way once, then the faster, and the slower again after EXPLORE × ratio ×
    /// backoff blocks (at most MAX_INTERVAL).
    fn next_way(&mut self) -> bool {
        let [inline, forked] = self.avg;
        if forked.is_nan() {
            return true;
        }
        if inline.is_nan() {
            return false;
        }
        let fork_faster = forked <= inline;
        if let Some(before) = self.explored.take() {
            self.backoff = if before == fork_faster {
                self.backoff * 2.0
            } else {
                1.0
            };
        }
        let ratio = (forked.max(inline) / forked.min(inline).max(1e-12)).min(MAX_BACKOFF);
        self.since += 1;
        if self.since as f64 >= (EXPLORE as f64 * ratio * self.backoff).min(MAX_INTERVAL) {
            self.since = 0;
            self.explored = Some(fork_faster);
            return !fork_faster;
        }
        fork_faster
    }
}

/// Ends a run's policy on this thread: forks are on again for other work.
pub fn reset() {
    FORKING.with(|f| f.set(true));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tries_both_then_takes_the_faster_and_explores_now_and_then() {
        let mut p = ForkPolicy::default();
        assert!(p.fork, "the first block forks");
        // Feed block times directly: forked 2 ms per step, inline 1 ms.
        p.record(true, 2e-3);
        assert!(!p.next_way(), "then inline is tried");
        p.record(false, 1e-3);
        // Inline is twice as fast: taken, with a forked block after 16 blocks, then
        // (each confirming the choice) after 32, 64 and 128 blocks, at most.
        let forked: Vec<usize> = (0..400).filter(|_| p.next_way()).collect();
        assert_eq!(forked, [15, 47, 111, 239, 367]);
        // A forked block that comes out faster reverses the choice and resets the backoff.
        p.record(true, 0.2e-3);
        p.record(true, 0.2e-3);
        p.record(true, 0.2e-3);
        p.record(true, 0.2e-3);
        (p.since, p.explored) = (0, Some(false));
        assert!(p.next_way(), "forks now win");
        assert_eq!(p.backoff, 1.0);
        p.avg = [1e-3, 2e-3];
        // The machine changes: forked blocks become faster and win.
        for _ in 0..20 {
            p.record(true, 0.5e-3);
        }
        assert!(p.next_way());
        assert!((p.avg[1] - 0.5e-3).abs() < 1e-5);
    }

    #[test]
    fn a_block_sets_this_threads_forking() {
        let mut p = ForkPolicy::default();
        p.record(true, 2e-3);
        p.record(false, 1e-3);
        p.fork = false;
        p.begin_step();
        assert!(!forking());
        for _ in 0..BLOCK {
            p.end_step();
        }
        assert!(forking(), "between blocks forks are on again");
        reset();
        assert!(forking());
    }
}
