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
    s.push_str(&trajectory_header());
    for smp in &t.samples {
        push_trajectory_line(&mut s, smp);
    }
    s
}

/// The header line of a trajectory CSV (with its newline).
pub fn trajectory_header() -> String {
    TRAJECTORY_COLUMNS.join(",") + "\n"
}

/// One sample as a line of a trajectory CSV (with its newline), appended to `s`; the lines
/// of a streamed run ([`trajectory_header`] first) are [`trajectory_csv`]'s.
pub fn push_trajectory_line(s: &mut String, smp: &Sample) {
    for (i, v) in trajectory_row(smp).iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(s, "{v:?}");
    }
    s.push('\n');
}
