//! The dissertation's tables, compiled into the library: each as the text of its CSV (under
//! `crates/glidefish/data/dissertation/`, whose README gives the provenance of every file) and
//! as typed rows parsed from that text. Values are as printed, in the units of their column
//! names (`m0_g` in grams, `alpha_deg` in degrees), so that a comparison can convert them the
//! way it needs; no file is read.
//!
//! The same parsers read another copy of the tables (`glidefish reproduce --reference DIR`):
//! [`Table::parse`] takes the text and the name of its origin.
//!
//! ```
//! use glidefish::reference;
//! let rows = reference::table_5_2().unwrap();
//! assert_eq!(rows.len(), 17);
//! assert_eq!((rows[0].m0_g, rows[0].r_p1_cm, rows[0].delta_deg), (25.0, 0.3, 45.0));
//! assert!(reference::TABLE_5_2.text.starts_with("# Dissertation Table 5.2"));
//! ```

use crate::datafile::{DataFile, DataFileError, Row};

/// One embedded table: its file name and its text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Table {
    /// File name, e.g. `table_5_2_steady_spiral.csv`.
    pub file: &'static str,
    /// The CSV text, comments included.
    pub text: &'static str,
}

/// Where the embedded tables live in the repository (origin of their messages and the path a
/// command run from the repository's root can read).
pub const DIR: &str = "crates/glidefish/data/dissertation";

impl Table {
    /// `crates/glidefish/data/dissertation/FILE`: the origin named in messages.
    pub fn origin(&self) -> String {
        format!("{DIR}/{}", self.file)
    }

    /// The embedded text as a data file.
    pub fn data(&self) -> Result<DataFile, DataFileError> {
        DataFile::parse(self.text, &self.origin())
    }

    /// Another copy of this table (`text` read from `origin`) as a data file.
    pub fn parse(text: &str, origin: &str) -> Result<DataFile, DataFileError> {
        DataFile::parse(text, origin)
    }
}

macro_rules! table {
    ($name:ident, $file:literal) => {
        pub const $name: Table = Table { file: $file, text: include_str!(concat!("../data/dissertation/", $file)) };
    };
}

table!(TABLE_4_1, "table_4_1_steady_glide.csv");
table!(TABLE_4_2, "table_4_2_scaling.csv");
table!(TABLE_4_3, "table_4_3_gliders.csv");
table!(TABLE_5_2, "table_5_2_steady_spiral.csv");
table!(TABLE_9, "table_9_field_samples.csv");

/// Every embedded table.
pub const TABLES: [Table; 5] = [TABLE_4_1, TABLE_4_2, TABLE_4_3, TABLE_5_2, TABLE_9];

/// The reading notes beside the tables: how to read the parameter tables and the equations
/// the OCR garbled (`PARAMETERS.md`), and the control chapters (`CH6_CH7.md`).
pub const PARAMETERS_NOTES: &str = include_str!("../data/dissertation/PARAMETERS.md");
pub const CH6_CH7_NOTES: &str = include_str!("../data/dissertation/CH6_CH7.md");

/// The embedded table of that file name.
pub fn table(file: &str) -> Option<Table> {
    TABLES.iter().copied().find(|t| t.file == file)
}

/// The wing set of a Table 4.1 row (§3.2.2: large = Fig. 3.8a, small = Fig. 3.8b).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(rename_all = "lowercase"))]
pub enum Wings {
    Large,
    Small,
}

impl Wings {
    pub fn as_str(self) -> &'static str {
        match self {
            Wings::Large => "large",
            Wings::Small => "small",
        }
    }
}

/// A row of Table 4.1: a steady glide in the sagittal plane.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GlideRow {
    /// Line of the row in its file.
    pub line: usize,
    pub wings: Wings,
    /// Centre of gravity below the geometric centre (cm).
    pub z_cg_cm: f64,
    /// Movable-mass displacement (cm).
    pub r_p1_cm: f64,
    /// Excess mass (g).
    pub m0_g: f64,
    /// Speed (m/s).
    #[cfg_attr(feature = "serde", serde(rename = "V_m_s"))]
    pub v_m_s: f64,
    /// Angle of attack (deg).
    pub alpha_deg: f64,
    /// Glide angle, gliding up positive (deg).
    pub theta_g_deg: f64,
}

/// A row of Table 4.2: the steady glide of the scaled large-wing model.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ScalingRow {
    pub line: usize,
    /// Length ratio to the 1:1 model.
    pub scale: f64,
    pub mass_kg: f64,
    pub m0_kg: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_h_m_s"))]
    pub v_h_m_s: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_v_m_s"))]
    pub v_v_m_s: f64,
    /// The printed cost performance index (1/kg).
    pub cost_index_per_kg: f64,
    /// V_h/V_v.
    pub glide_ratio: f64,
}

/// A row of Table 4.3: an underwater glider of the literature (empty cells: not reported).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GliderRow {
    pub line: usize,
    pub name: String,
    pub length_m: Option<f64>,
    pub weight_kg: Option<f64>,
    pub net_buoyancy_g: Option<f64>,
    pub velocity_m_s: Option<f64>,
}

/// A row of Table 5.2: a steady spiral of the miniature glider.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SpiralRow {
    pub line: usize,
    pub m0_g: f64,
    pub r_p1_cm: f64,
    /// Tail angle (deg).
    pub delta_deg: f64,
    pub theta_deg: f64,
    pub phi_deg: f64,
    /// Angular rate about the inertial vertical (rad/s).
    pub w3_rad_s: f64,
    #[cfg_attr(feature = "serde", serde(rename = "V_m_s"))]
    pub v_m_s: f64,
    pub alpha_deg: f64,
    pub beta_deg: f64,
    /// Vertical speed as the dissertation computed it (without v2; m/s).
    #[cfg_attr(feature = "serde", serde(rename = "V_vertical_m_s"))]
    pub v_vertical_m_s: f64,
    /// Turning radius (m), likewise.
    #[cfg_attr(feature = "serde", serde(rename = "R_m"))]
    pub r_m: f64,
}

/// A row of Tables 9.1–9.2: a field sample of Grace.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FieldSampleRow {
    pub line: usize,
    /// `kalamazoo` or `wintergreen`.
    pub site: String,
    pub spot: String,
    pub lat_deg: f64,
    pub lon_deg: f64,
    /// Raw sensor voltage (V).
    #[cfg_attr(feature = "serde", serde(rename = "sensor_V"))]
    pub sensor_v: f64,
    /// Hand-held Hydrolab chlorophyll reading, where there is one.
    pub hydrolab_chl: Option<f64>,
}

/// Table 4.1's rows from a data file.
pub fn glide_rows(d: &DataFile) -> Result<Vec<GlideRow>, DataFileError> {
    d.rows
        .iter()
        .map(|r| {
            let wings = match d.text(r, "wings")? {
                "large" => Wings::Large,
                "small" => Wings::Small,
                w => {
                    return Err(DataFileError::NotAllowed {
                        origin: d.origin.clone(),
                        line: r.line,
                        column: "wings".into(),
                        text: w.to_string(),
                        allowed: "large or small",
                    })
                }
            };
            Ok(GlideRow {
                line: r.line,
                wings,
                z_cg_cm: d.num(r, "z_cg_cm")?,
                r_p1_cm: d.num(r, "r_p1_cm")?,
                m0_g: d.num(r, "m0_g")?,
                v_m_s: d.num(r, "V_m_s")?,
                alpha_deg: d.num(r, "alpha_deg")?,
                theta_g_deg: d.num(r, "theta_g_deg")?,
            })
        })
        .collect()
}

/// Table 4.2's rows from a data file.
pub fn scaling_rows(d: &DataFile) -> Result<Vec<ScalingRow>, DataFileError> {
    d.rows
        .iter()
        .map(|r: &Row| {
            Ok(ScalingRow {
                line: r.line,
                scale: d.num(r, "scale")?,
                mass_kg: d.num(r, "mass_kg")?,
                m0_kg: d.num(r, "m0_kg")?,
                v_h_m_s: d.num(r, "V_h_m_s")?,
                v_v_m_s: d.num(r, "V_v_m_s")?,
                cost_index_per_kg: d.num(r, "cost_index_per_kg")?,
                glide_ratio: d.num(r, "glide_ratio")?,
            })
        })
        .collect()
}

/// Table 4.3's rows from a data file.
pub fn glider_rows(d: &DataFile) -> Result<Vec<GliderRow>, DataFileError> {
    d.rows
        .iter()
        .map(|r| {
            Ok(GliderRow {
                line: r.line,
                name: d.text(r, "name")?.to_string(),
                length_m: d.opt_num(r, "length_m")?,
                weight_kg: d.opt_num(r, "weight_kg")?,
                net_buoyancy_g: d.opt_num(r, "net_buoyancy_g")?,
                velocity_m_s: d.opt_num(r, "velocity_m_s")?,
            })
        })
        .collect()
}

/// Table 5.2's rows from a data file.
pub fn spiral_rows(d: &DataFile) -> Result<Vec<SpiralRow>, DataFileError> {
    d.rows
        .iter()
        .map(|r| {
            Ok(SpiralRow {
                line: r.line,
                m0_g: d.num(r, "m0_g")?,
                r_p1_cm: d.num(r, "r_p1_cm")?,
                delta_deg: d.num(r, "delta_deg")?,
                theta_deg: d.num(r, "theta_deg")?,
                phi_deg: d.num(r, "phi_deg")?,
                w3_rad_s: d.num(r, "w3_rad_s")?,
                v_m_s: d.num(r, "V_m_s")?,
                alpha_deg: d.num(r, "alpha_deg")?,
                beta_deg: d.num(r, "beta_deg")?,
                v_vertical_m_s: d.num(r, "V_vertical_m_s")?,
                r_m: d.num(r, "R_m")?,
            })
        })
        .collect()
}

/// Tables 9.1–9.2's rows from a data file.
pub fn field_sample_rows(d: &DataFile) -> Result<Vec<FieldSampleRow>, DataFileError> {
    d.rows
        .iter()
        .map(|r| {
            Ok(FieldSampleRow {
                line: r.line,
                site: d.text(r, "site")?.to_string(),
                spot: d.text(r, "spot")?.to_string(),
                lat_deg: d.num(r, "lat_deg")?,
                lon_deg: d.num(r, "lon_deg")?,
                sensor_v: d.num(r, "sensor_V")?,
                hydrolab_chl: d.opt_num(r, "hydrolab_chl")?,
            })
        })
        .collect()
}

/// Table 4.1 as printed (embedded).
pub fn table_4_1() -> Result<Vec<GlideRow>, DataFileError> {
    glide_rows(&TABLE_4_1.data()?)
}

/// Table 4.2 as printed (embedded).
pub fn table_4_2() -> Result<Vec<ScalingRow>, DataFileError> {
    scaling_rows(&TABLE_4_2.data()?)
}

/// Table 4.3 as printed (embedded).
pub fn table_4_3() -> Result<Vec<GliderRow>, DataFileError> {
    glider_rows(&TABLE_4_3.data()?)
}

/// Table 5.2 as printed (embedded).
pub fn table_5_2() -> Result<Vec<SpiralRow>, DataFileError> {
    spiral_rows(&TABLE_5_2.data()?)
}

/// Tables 9.1–9.2 as printed (embedded).
pub fn table_9() -> Result<Vec<FieldSampleRow>, DataFileError> {
    field_sample_rows(&TABLE_9.data()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_embedded_table_parses_into_rows() {
        let t41 = table_4_1().unwrap();
        assert_eq!(t41.len(), 24);
        assert_eq!(t41[0], GlideRow { line: 6, wings: Wings::Large, z_cg_cm: 0.1, r_p1_cm: 0.3, m0_g: 10.0, v_m_s: 0.1129, alpha_deg: 3.047, theta_g_deg: -29.5522 });
        assert!(t41.iter().any(|r| r.wings == Wings::Small));
        let t42 = table_4_2().unwrap();
        assert_eq!(t42.len(), 6);
        assert_eq!((t42[0].scale, t42[0].cost_index_per_kg), (0.25, 488.35));
        let t43 = table_4_3().unwrap();
        assert_eq!(t43.len(), 8);
        assert_eq!(t43[3].length_m, None);
        assert_eq!(t43[7].name, "Miniature glider (dissertation)");
        let t52 = table_5_2().unwrap();
        assert_eq!(t52.len(), 17);
        assert_eq!(t52[4].v_vertical_m_s, 0.211);
        let t9 = table_9().unwrap();
        assert_eq!(t9.len(), 9);
        assert_eq!(t9[0].hydrolab_chl, None);
        assert_eq!(t9[3].hydrolab_chl, Some(2.19));
        assert!(PARAMETERS_NOTES.contains("Table 5.1") && CH6_CH7_NOTES.contains("Chapter 6"));
        assert_eq!(table("table_4_2_scaling.csv"), Some(TABLE_4_2));
        assert_eq!(TABLE_5_2.origin(), "crates/glidefish/data/dissertation/table_5_2_steady_spiral.csv");
    }

    #[test]
    fn a_bad_copy_names_the_cell() {
        let text = TABLE_4_1.text.replacen("large,0.1,0.3", "medium,0.1,0.3", 1);
        let e = glide_rows(&Table::parse(&text, "copy.csv").unwrap()).unwrap_err().to_string();
        assert_eq!(e, "copy.csv:6: wings must be large or small (got \"medium\")");
        let text = TABLE_5_2.text.replacen("-44.5", "-44,5", 1);
        assert!(Table::parse(&text, "copy.csv").unwrap_err().to_string().starts_with("copy.csv:7: 12 cells"));
    }
}
