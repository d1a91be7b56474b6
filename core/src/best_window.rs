//! The best stretch of a learning run: the window of consecutive episodes with the lowest
//! pooled cost per step (eq. 21 averaged over all their control steps, the average cost the
//! learner minimises). The last θ of a run is often not its best (docs/results.md §3.8);
//! this picks one from the training curve alone, without test tasks.

use crate::actor::Theta;
use crate::learner::EpisodeRecord;

/// A window of `window` consecutive episodes ending at `last_episode`.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    if window == 0 || records.len() < window {
        return None;
    }
    let weighted = |r: &EpisodeRecord| r.mean_cost * r.steps as f64;
    let mut steps: u64 = records[..window].iter().map(|r| r.steps as u64).sum();
    let mut cost: f64 = records[..window].iter().map(weighted).sum();
    let mut best: Option<CostWindow> = None;
    for end in window..=records.len() {
        if end > window {
            let (added, dropped) = (&records[end - 1], &records[end - 1 - window]);
            steps = steps + added.steps as u64 - dropped.steps as u64;
            cost += weighted(added) - weighted(dropped);
        }
        if steps == 0 {
            continue;
        }
        let per_step = cost / steps as f64;
        if best.is_none_or(|b| per_step <= b.cost_per_step) {
            let last = &records[end - 1];
            best = Some(CostWindow {
                last_episode: last.episode,
                window,
                cost_per_step: per_step,
                mean_steps: steps as f64 / window as f64,
                theta: last.theta,
            });
        }
    }
    best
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
