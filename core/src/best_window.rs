//! The best stretch of a learning run: the window of consecutive episodes with the lowest
//! pooled cost per step (eq. 21 averaged over all their control steps, the average cost the
//! learner minimises). The last θ of a run is often not its best (docs/ablations.md §6.1);
//! this picks one from the training curve alone, without test tasks.

use crate::actor::Theta;
use crate::learner::EpisodeRecord;
use serde::Serialize;
use std::collections::VecDeque;

/// Episodes per window by default (the CLI's `--best-window`, the page's field).
pub const DEFAULT_BEST_WINDOW: usize = 1000;

/// A window of `window` consecutive episodes ending at `last_episode`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CostWindow {
    /// 1-based episode number of the window's last episode.
    pub last_episode: u64,
    /// Episodes in the window.
    pub window: usize,
    /// Σ mean_cost·steps / Σ steps over the window.
    pub cost_per_step: f64,
    /// Mean steps to failure over the window.
    pub mean_steps: f64,
    /// θ after the window's last episode.
    pub theta: Theta,
}

/// The window of `window` consecutive records with the lowest pooled cost per step; of equal
/// windows, the later one. `None` if there are fewer than `window` records or `window` is 0.
pub fn lowest_cost_window(records: &[EpisodeRecord], window: usize) -> Option<CostWindow> {
    let mut tracker = BestWindowTracker::new(window);
    for r in records {
        tracker.push(r);
    }
    tracker.best()
}

/// [`lowest_cost_window`] kept as episodes arrive, in memory of one window (for a learner
/// that keeps no history, such as the page's).
#[derive(Debug, Clone)]
pub struct BestWindowTracker {
    window: usize,
    /// (steps, mean_cost·steps) of the last `window` episodes.
    recent: VecDeque<(u32, f64)>,
    steps: u64,
    cost: f64,
    best: Option<CostWindow>,
}

impl BestWindowTracker {
    /// A tracker of windows of `window` episodes (0: never a window).
    pub fn new(window: usize) -> Self {
        BestWindowTracker {
            window,
            recent: VecDeque::with_capacity(window),
            steps: 0,
            cost: 0.0,
            best: None,
        }
    }

    /// Takes the next episode; the window ending at it becomes the best if it is at least as
    /// cheap per step as the best so far.
    pub fn push(&mut self, r: &EpisodeRecord) {
        if self.window == 0 {
            return;
        }
        let added = (r.steps, r.mean_cost * r.steps as f64);
        if self.recent.len() == self.window {
            let dropped = self.recent.pop_front().expect("a full window");
            self.steps = self.steps + added.0 as u64 - dropped.0 as u64;
            self.cost += added.1 - dropped.1;
        } else {
            self.steps += added.0 as u64;
            self.cost += added.1;
        }
        self.recent.push_back(added);
        if self.recent.len() < self.window || self.steps == 0 {
            return;
        }
        let per_step = self.cost / self.steps as f64;
        if self.best.is_none_or(|b| per_step <= b.cost_per_step) {
            self.best = Some(CostWindow {
                last_episode: r.episode,
                window: self.window,
                cost_per_step: per_step,
                mean_steps: self.steps as f64 / self.window as f64,
                theta: r.theta,
            });
        }
    }

    /// The cheapest window so far; `None` before the first full window.
    pub fn best(&self) -> Option<CostWindow> {
        self.best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learner::Phase;

    fn record(episode: u64, steps: u32, mean_cost: f64) -> EpisodeRecord {
        EpisodeRecord {
            episode,
            phase: Phase::Critic,
            steps,
            fell: steps < 500,
            mean_cost,
            mean_critic: 0.0,
            td_variance: 0.0,
            average_cost: 0.0,
            theta: Theta::new([episode as f64; 8], 0.01),
        }
    }

    #[test]
    fn pools_the_cost_over_steps_not_episodes() {
        // Episodes 2-3 have the lowest mean of per-episode costs (0.3), but episode 2 is one
        // step long; pooled over steps, 3-4 are cheaper: (0.5·400 + 0.4·400)/800 = 0.45
        // against (0.1 + 0.5·400)/401 ≈ 0.499.
        let r = [
            record(1, 400, 0.6),
            record(2, 1, 0.1),
            record(3, 400, 0.5),
            record(4, 400, 0.4),
            record(5, 400, 0.7),
        ];
        let w = lowest_cost_window(&r, 2).unwrap();
        assert_eq!(w.last_episode, 4);
        assert!((w.cost_per_step - 0.45).abs() < 1e-12);
        assert_eq!(w.mean_steps, 400.0);
        assert_eq!(w.theta, r[3].theta);
        let whole = lowest_cost_window(&r, 5).unwrap();
        assert_eq!(whole.last_episode, 5);
        let pooled = (0.6 * 400.0 + 0.1 + 0.5 * 400.0 + 0.4 * 400.0 + 0.7 * 400.0) / 1601.0;
        assert!((whole.cost_per_step - pooled).abs() < 1e-12);
    }

    #[test]
    fn rolling_sums_match_a_direct_sum_and_ties_go_to_the_later_window() {
        let r: Vec<_> = (1..=300)
            .map(|e| {
                record(
                    e,
                    1 + (e * 37 % 500) as u32,
                    0.5 + 0.2 * ((e as f64) * 0.7).sin(),
                )
            })
            .collect();
        let w = lowest_cost_window(&r, 25).unwrap();
        let direct = |end: usize| {
            let s = &r[end - 25..end];
            let steps: f64 = s.iter().map(|x| x.steps as f64).sum();
            s.iter().map(|x| x.mean_cost * x.steps as f64).sum::<f64>() / steps
        };
        let best_end = (25..=300)
            .min_by(|&a, &b| direct(a).total_cmp(&direct(b)))
            .unwrap();
        assert_eq!(w.last_episode, best_end as u64);
        assert!((w.cost_per_step - direct(best_end)).abs() < 1e-12);
        let flat: Vec<_> = (1..=4).map(|e| record(e, 10, 0.5)).collect();
        assert_eq!(lowest_cost_window(&flat, 2).unwrap().last_episode, 4);
    }

    #[test]
    fn too_short_a_run_has_no_window() {
        let r = [record(1, 10, 0.5), record(2, 10, 0.5)];
        assert!(lowest_cost_window(&r, 3).is_none());
        assert!(lowest_cost_window(&r, 0).is_none());
        assert!(lowest_cost_window(&[], 1).is_none());
    }
}
