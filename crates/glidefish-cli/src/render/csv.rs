//! CSV rendering. Every column names its unit.

use std::fmt::Write;

use glidefish::dynamics::derived;
use glidefish::sim::{Sample, Trajectory};

/// Number of columns of a trajectory table (CSV or Parquet).
pub const TRAJECTORY_WIDTH: usize = 29;

/// Column names of a trajectory table (CSV or Parquet), in order; the values are
/// [`trajectory_row`].
pub const TRAJECTORY_COLUMNS: &[&str; TRAJECTORY_WIDTH] = &[
    "t_s", "x_m", "y_m", "z_m", "phi_deg", "theta_deg", "psi_deg", "v1_m_s", "v2_m_s", "v3_m_s", "w1_rad_s", "w2_rad_s",
    "w3_rad_s", "alpha_deg", "beta_deg", "V_m_s", "glide_angle_deg", "depth_rate_m_s", "yaw_rate_rad_s", "m0_kg",
    "r_p1_m", "tail_deg", "m0_cmd_kg", "r_p1_cmd_m", "tail_cmd_deg", "q0", "q1", "q2", "q3",
];

/// One trajectory sample as the values of [`TRAJECTORY_COLUMNS`], in their units.
pub fn trajectory_row(smp: &Sample) -> [f64; TRAJECTORY_WIDTH] {
    let x = &smp.state;
    let d = derived(x);
    [
        smp.t,
        x[0],
        x[1],
        x[2],
        d.phi.to_degrees(),
        d.theta.to_degrees(),
        d.psi.to_degrees(),
        x[7],
        x[8],
        x[9],
        x[10],
        x[11],
        x[12],
        d.alpha.to_degrees(),
        d.beta.to_degrees(),
        d.speed,
        d.glide_angle.to_degrees(),
        d.depth_rate,
        d.yaw_rate,
        smp.controls.m0,
        smp.controls.r_p1,
        smp.controls.tail.to_degrees(),
        smp.commanded.m0,
        smp.commanded.r_p1,
        smp.commanded.tail.to_degrees(),
        x[3],
        x[4],
        x[5],
        x[6],
    ]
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
