//! A trajectory sample as a flat record in the units people read: the columns of the
//! simulate CSV (`t_s, x_m, …, theta_deg, …, q3`), one typed field per column.

use super::{Sample, Trajectory};
use crate::dynamics::derived;
use crate::units::decimal::snap;

/// Number of columns of a trajectory table.
pub const WIDTH: usize = 29;

/// One sample: position, Euler angles, body velocities and rates, the derived glide
/// quantities (α, β, V, glide angle positive gliding up, depth rate positive descending, yaw
/// rate), the acting and the commanded controls, and the unit quaternion body → inertial
/// (scalar first).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[allow(non_snake_case)]
pub struct SampleRecord {
    pub t_s: f64,
    pub x_m: f64,
    pub y_m: f64,
    pub z_m: f64,
    pub phi_deg: f64,
    pub theta_deg: f64,
    pub psi_deg: f64,
    pub v1_m_s: f64,
    pub v2_m_s: f64,
    pub v3_m_s: f64,
    pub w1_rad_s: f64,
    pub w2_rad_s: f64,
    pub w3_rad_s: f64,
    pub alpha_deg: f64,
    pub beta_deg: f64,
    pub V_m_s: f64,
    pub glide_angle_deg: f64,
    pub depth_rate_m_s: f64,
    pub yaw_rate_rad_s: f64,
    pub m0_kg: f64,
    pub r_p1_m: f64,
    pub tail_deg: f64,
    pub m0_cmd_kg: f64,
    pub r_p1_cmd_m: f64,
    pub tail_cmd_deg: f64,
    pub q0: f64,
    pub q1: f64,
    pub q2: f64,
    pub q3: f64,
}

impl SampleRecord {
    /// The column names, in order (the field names).
    pub const COLUMNS: [&'static str; WIDTH] = [
        "t_s", "x_m", "y_m", "z_m", "phi_deg", "theta_deg", "psi_deg", "v1_m_s", "v2_m_s", "v3_m_s", "w1_rad_s", "w2_rad_s", "w3_rad_s", "alpha_deg", "beta_deg", "V_m_s", "glide_angle_deg",
        "depth_rate_m_s", "yaw_rate_rad_s", "m0_kg", "r_p1_m", "tail_deg", "m0_cmd_kg", "r_p1_cmd_m", "tail_cmd_deg", "q0", "q1", "q2", "q3",
    ];

    pub fn new(smp: &Sample) -> Self {
        let x = &smp.state;
        let d = derived(x);
        SampleRecord {
            // key columns: the decimals they were meant to be (units::decimal)
            t_s: snap(smp.t),
            x_m: x[0],
            y_m: x[1],
            z_m: x[2],
            phi_deg: d.phi.to_degrees(),
            theta_deg: d.theta.to_degrees(),
            psi_deg: d.psi.to_degrees(),
            v1_m_s: x[7],
            v2_m_s: x[8],
            v3_m_s: x[9],
            w1_rad_s: x[10],
            w2_rad_s: x[11],
            w3_rad_s: x[12],
            alpha_deg: d.alpha.to_degrees(),
            beta_deg: d.beta.to_degrees(),
            V_m_s: d.speed,
            glide_angle_deg: d.glide_angle.to_degrees(),
            depth_rate_m_s: d.depth_rate,
            yaw_rate_rad_s: d.yaw_rate,
            m0_kg: snap(smp.controls.m0),
            r_p1_m: snap(smp.controls.r_p1),
            tail_deg: snap(smp.controls.tail.to_degrees()),
            m0_cmd_kg: snap(smp.commanded.m0),
            r_p1_cmd_m: snap(smp.commanded.r_p1),
            tail_cmd_deg: snap(smp.commanded.tail.to_degrees()),
            q0: x[3],
            q1: x[4],
            q2: x[5],
            q3: x[6],
        }
    }

    /// The values in the order of [`SampleRecord::COLUMNS`].
    pub fn values(&self) -> [f64; WIDTH] {
        let r = self;
        [
            r.t_s, r.x_m, r.y_m, r.z_m, r.phi_deg, r.theta_deg, r.psi_deg, r.v1_m_s, r.v2_m_s, r.v3_m_s, r.w1_rad_s, r.w2_rad_s, r.w3_rad_s, r.alpha_deg, r.beta_deg, r.V_m_s, r.glide_angle_deg,
            r.depth_rate_m_s, r.yaw_rate_rad_s, r.m0_kg, r.r_p1_m, r.tail_deg, r.m0_cmd_kg, r.r_p1_cmd_m, r.tail_cmd_deg, r.q0, r.q1, r.q2, r.q3,
        ]
    }
}

impl Trajectory {
    /// Every sample as a record.
    pub fn records(&self) -> Vec<SampleRecord> {
        self.samples.iter().map(SampleRecord::new).collect()
    }
}

/// A trajectory serializes as `{"samples": [SampleRecord…], "stop", "stats"}`: the samples
/// in the columns of the CSV.
#[cfg(feature = "serde")]
impl serde::Serialize for Trajectory {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Trajectory", 3)?;
        st.serialize_field("samples", &self.records())?;
        st.serialize_field("stop", &self.stop)?;
        st.serialize_field("stats", &self.stats)?;
        st.end()
    }
}
