//! CSV rendering. Every column names its unit.

use std::fmt::Write;

use glidefish::sim::record::SampleRecord;
use glidefish::sim::{Sample, Trajectory};

/// Number of columns of a trajectory table (CSV or Parquet).
pub const TRAJECTORY_WIDTH: usize = glidefish::sim::record::WIDTH;

/// Column names of a trajectory table (CSV or Parquet), in order; the values are
/// [`trajectory_row`].
pub const TRAJECTORY_COLUMNS: &[&str; TRAJECTORY_WIDTH] = &SampleRecord::COLUMNS;

/// One trajectory sample as the values of [`TRAJECTORY_COLUMNS`], in their units
/// ([`SampleRecord`]).
pub fn trajectory_row(smp: &Sample) -> [f64; TRAJECTORY_WIDTH] {
    SampleRecord::new(smp).values()
}

/// A trajectory as CSV text.
pub fn trajectory_csv(t: &Trajectory) -> String {
    let mut s = String::with_capacity(t.samples.len() * 300 + 400);
    s.push_str(&TRAJECTORY_COLUMNS.join(","));
    s.push('\n');
    for smp in &t.samples {
        for (i, v) in trajectory_row(smp).iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            let _ = write!(s, "{v:?}");
        }
        s.push('\n');
    }
    s
}
