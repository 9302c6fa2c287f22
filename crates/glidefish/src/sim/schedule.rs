//! Control schedules: piecewise-linear functions of time.

/// A piecewise-linear schedule through `(t, value)` knots (SI), constant before the first
/// knot and after the last.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    knots: Vec<(f64, f64)>,
}

/// What is wrong with a schedule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScheduleError {
    #[error("a schedule needs at least one (time, value) point")]
    Empty,
    #[error("schedule point {index} is not finite (t = {t}, value = {value})")]
    NonFinite { index: usize, t: f64, value: f64 },
    #[error("schedule times must increase strictly: point {index} at t = {t} s follows t = {previous} s")]
    NotIncreasing { index: usize, t: f64, previous: f64 },
}

impl Schedule {
    /// A constant value.
    pub fn constant(value: f64) -> Self {
        Schedule { knots: vec![(0.0, value)] }
    }

    /// Through the given knots; times must increase strictly.
    pub fn piecewise_linear(knots: Vec<(f64, f64)>) -> Result<Self, ScheduleError> {
        if knots.is_empty() {
            return Err(ScheduleError::Empty);
        }
        for (i, &(t, v)) in knots.iter().enumerate() {
            if !t.is_finite() || !v.is_finite() {
                return Err(ScheduleError::NonFinite { index: i, t, value: v });
            }
            if i > 0 && t <= knots[i - 1].0 {
                return Err(ScheduleError::NotIncreasing { index: i, t, previous: knots[i - 1].0 });
            }
        }
        Ok(Schedule { knots })
    }

    pub fn knots(&self) -> &[(f64, f64)] {
        &self.knots
    }

    /// Value at time t.
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        let k = &self.knots;
        if k.len() == 1 || t <= k[0].0 {
            return k[0].1;
        }
        let last = k[k.len() - 1];
        if t >= last.0 {
            return last.1;
        }
        // knots are few; a linear scan is faster than bisection here
        let i = k.iter().position(|&(tk, _)| tk > t).unwrap_or(k.len() - 1);
        let (t0, v0) = k[i - 1];
        let (t1, v1) = k[i];
        v0 + (v1 - v0) * (t - t0) / (t1 - t0)
    }

    /// Times at which the schedule has a kink, strictly inside (t0, t1).
    pub fn breakpoints_in(&self, t0: f64, t1: f64) -> impl Iterator<Item = f64> + '_ {
        self.knots.iter().map(|k| k.0).filter(move |&t| t > t0 && t < t1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds() {
        let s = Schedule::piecewise_linear(vec![(10.0, 1.0), (20.0, 3.0), (30.0, 3.0)]).unwrap();
        assert_eq!(s.at(0.0), 1.0);
        assert_eq!(s.at(15.0), 2.0);
        assert_eq!(s.at(25.0), 3.0);
        assert_eq!(s.at(99.0), 3.0);
        assert!(Schedule::piecewise_linear(vec![(1.0, 0.0), (1.0, 2.0)]).is_err());
        assert!(Schedule::piecewise_linear(vec![]).is_err());
    }
}
