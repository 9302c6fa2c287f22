//! What a streamed run ([`super::Simulator::simulate_streaming`]) keeps in memory, bounded
//! whatever its duration: a decimated copy of the whole run (for a figure) and the last
//! samples at full rate (for the long-time motion, [`super::motion`]).

use std::collections::VecDeque;

use super::{Sample, StopReason, Trajectory};
use crate::sim::dopri::DopriStats;

/// Every `stride`-th sample of a run, at most `2 · cap` held: when full, every other one is
/// dropped and the stride doubles. The first sample is always kept; [`Decimated::into_samples`]
/// adds the last one.
#[derive(Debug, Clone)]
pub struct Decimated {
    cap: usize,
    stride: u64,
    seen: u64,
    kept: Vec<Sample>,
    last: Option<Sample>,
}

impl Decimated {
    /// Keep between `cap` and `2 · cap` samples (`cap` at least 2).
    pub fn new(cap: usize) -> Self {
        let cap = cap.max(2);
        Decimated { cap, stride: 1, seen: 0, kept: Vec::with_capacity(2 * cap + 1), last: None }
    }

    pub fn push(&mut self, s: &Sample) {
        if self.seen % self.stride == 0 {
            if self.kept.len() >= 2 * self.cap {
                // keep samples 0, 2, 4, …: their indices are multiples of the doubled stride
                let mut i = 0;
                self.kept.retain(|_| {
                    i += 1;
                    (i - 1) % 2 == 0
                });
                self.stride *= 2;
            }
            if self.seen % self.stride == 0 {
                self.kept.push(*s);
            }
        }
        self.seen += 1;
        self.last = Some(*s);
    }

    /// The kept samples in time order, ending with the run's last sample.
    pub fn into_samples(mut self) -> Vec<Sample> {
        if let Some(l) = self.last {
            if self.kept.last().is_none_or(|k| k.t < l.t) {
                self.kept.push(l);
            }
        }
        self.kept
    }
}

/// The last `cap` samples of a run.
#[derive(Debug, Clone)]
pub struct Tail {
    cap: usize,
    kept: VecDeque<Sample>,
    /// Samples seen in all.
    pub seen: u64,
}

impl Tail {
    pub fn new(cap: usize) -> Self {
        let cap = cap.max(1);
        Tail { cap, kept: VecDeque::with_capacity(cap), seen: 0 }
    }

    pub fn push(&mut self, s: &Sample) {
        if self.kept.len() == self.cap {
            self.kept.pop_front();
        }
        self.kept.push_back(*s);
        self.seen += 1;
    }

    /// Whether every sample of the run is still held.
    pub fn is_whole(&self) -> bool {
        self.seen as usize == self.kept.len()
    }

    /// The held samples as a trajectory that ended with `stop` and `stats`.
    pub fn into_trajectory(self, stop: StopReason, stats: DopriStats) -> Trajectory {
        Trajectory { samples: self.kept.into(), stop, stats }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Controls;
    use crate::sim::InitialState;

    fn at(t: f64) -> Sample {
        let c = Controls::new(0.03, 0.005, 0.0);
        Sample { t, state: InitialState::dissertation_spiral_start().to_state(), controls: c, commanded: c }
    }

    #[test]
    fn decimation_is_bounded_even_and_keeps_the_ends() {
        let mut d = Decimated::new(100);
        for i in 0..100_001 {
            d.push(&at(i as f64));
        }
        let s = d.into_samples();
        assert!(s.len() >= 100 && s.len() <= 201, "{}", s.len());
        assert_eq!(s[0].t, 0.0);
        assert_eq!(s.last().unwrap().t, 100_000.0);
        // equal spacing (the stride) up to the appended last sample
        let step = s[1].t - s[0].t;
        assert!(s[..s.len() - 1].windows(2).all(|w| w[1].t - w[0].t == step), "step {step}");
        let mut t = Tail::new(10);
        for i in 0..25 {
            t.push(&at(i as f64));
        }
        assert!(!t.is_whole());
        let tr = t.into_trajectory(StopReason::Duration, DopriStats::default());
        assert_eq!(tr.samples.iter().map(|s| s.t).collect::<Vec<_>>(), (15..25).map(|i| i as f64).collect::<Vec<_>>());
    }
}
