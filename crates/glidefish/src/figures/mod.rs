//! The dissertation's figures as data: for each an id, a title, its file stems, the command
//! line a user would type to make it (text for the index, never parsed here), and a function
//! that computes the figure's typed data and caption statistics by calling the library
//! directly (no files are read or written).
//!
//! - [`FIGURES`]: the list, in the order an index lists them; [`select`] picks from it;
//! - [`FigureSpec::compute`]: the typed data ([`FigureData`]) with the caption and notes;
//! - [`args`]: the figures' arguments, held once as the text of the command line and turned
//!   into values with the library's unit parser, so that the command the index prints and
//!   the computation cannot drift apart;
//! - [`ensemble`] (Figs 5.1–5.3), [`sweep`] (Figs 5.5–5.6, 8.1–8.3), [`sagittal`]
//!   (Figs 6.2–6.6), [`scaling`] (Figs 4.1–4.2: the scaling study of Table 4.2, computed
//!   from the table's rows and a scaling law, [`FigureSpec::compute_with`]), [`heading`]
//!   (Figs 7.1–7.7: the sliding-mode heading runs of §7.3 on Grace), [`tracking`]
//!   (Figs 8.10–8.14: curve tracking of §8.4 on Grace).

pub mod args;
pub mod ensemble;
pub mod heading;
pub mod sagittal;
pub mod scaling;
pub mod sweep;
pub mod tracking;

use std::path::Path;

use crate::ensemble::runner::Progress;

/// How dense the maps and sweeps are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolution {
    /// Coarse grids (under a second in all; for tests and a first look).
    Quick,
    /// The grids of the index (Fig 5.2: 21×21×10 starts, Fig 5.3: 11×11×11).
    Default,
    /// About twice as dense along every axis.
    Fine,
}

impl Resolution {
    pub fn name(self) -> &'static str {
        match self {
            Resolution::Quick => "quick",
            Resolution::Default => "default",
            Resolution::Fine => "fine",
        }
    }
    /// Pick the count for this resolution.
    pub fn pick(self, quick: usize, default: usize, fine: usize) -> usize {
        match self {
            Resolution::Quick => quick,
            Resolution::Default => default,
            Resolution::Fine => fine,
        }
    }
}

/// What kind of computation a figure is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Figs 4.1–4.2: the scaling study of Table 4.2.
    Scaling,
    /// A Newton convergence map (`newton-region`).
    NewtonRegion,
    /// A basin map (`basin`).
    Basin,
    /// A steady-spiral sweep (`sweep spiral`).
    Sweep,
    /// Closed-loop runs of the sagittal model (`sagittal run`).
    Sagittal,
    /// Chapter 7 heading runs on Grace (`heading run`).
    Heading,
    /// Chapter 8 tracking runs on Grace (`track run`).
    Tracking,
}

/// One figure of the dissertation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FigureSpec {
    /// As `--only` takes it: "5.1a", "6.3-6.4".
    pub id: &'static str,
    /// The dissertation's name: "Fig. 5.1a", "Figs 6.3–6.4".
    pub title: &'static str,
    /// The file stems (each an SVG and the CSV it is drawn from).
    pub stems: &'static [&'static str],
    pub kind: Kind,
}

/// The figures, in the order they are written.
pub const FIGURES: &[FigureSpec] = &[
    FigureSpec { id: "4.1-4.2", title: "Figs 4.1–4.2", stems: &["fig_4_1_cost_index", "fig_4_2_horizontal_speed"], kind: Kind::Scaling },
    FigureSpec { id: "5.1a", title: "Fig. 5.1a", stems: &["fig_5_1a_newton_region_phi_theta_V"], kind: Kind::NewtonRegion },
    FigureSpec { id: "5.1b", title: "Fig. 5.1b", stems: &["fig_5_1b_newton_region_alpha_beta_w3"], kind: Kind::NewtonRegion },
    FigureSpec { id: "5.2", title: "Fig. 5.2", stems: &["fig_5_2_basin_phi_theta_v1"], kind: Kind::Basin },
    FigureSpec { id: "5.3", title: "Fig. 5.3", stems: &["fig_5_3_basin_w1_w2_w3"], kind: Kind::Basin },
    FigureSpec { id: "5.5", title: "Fig. 5.5", stems: &["fig_5_5_radius_vs_tail"], kind: Kind::Sweep },
    FigureSpec { id: "5.6", title: "Fig. 5.6", stems: &["fig_5_6_radius_vs_m0"], kind: Kind::Sweep },
    FigureSpec { id: "6.2", title: "Fig. 6.2", stems: &["fig_6_2_open_loop_vs_passivity"], kind: Kind::Sagittal },
    FigureSpec { id: "6.3-6.4", title: "Figs 6.3–6.4", stems: &["fig_6_3_6_4_passivity_gains"], kind: Kind::Sagittal },
    FigureSpec { id: "6.5-6.6", title: "Figs 6.5–6.6", stems: &["fig_6_5_6_6_observer"], kind: Kind::Sagittal },
    FigureSpec { id: "7.1-7.3", title: "Figs 7.1–7.3", stems: &["fig_7_1_7_3_heading_k1"], kind: Kind::Heading },
    FigureSpec { id: "7.4-7.6", title: "Figs 7.4–7.6", stems: &["fig_7_4_7_6_heading_k2"], kind: Kind::Heading },
    FigureSpec { id: "7.7", title: "Fig. 7.7", stems: &["fig_7_7_heading_top_view"], kind: Kind::Heading },
    FigureSpec { id: "8.1", title: "Fig. 8.1", stems: &["fig_8_1_kappa_tau_V_vs_tail"], kind: Kind::Sweep },
    FigureSpec { id: "8.2", title: "Fig. 8.2", stems: &["fig_8_2_kappa_tau_V_vs_m0"], kind: Kind::Sweep },
    FigureSpec { id: "8.3", title: "Fig. 8.3", stems: &["fig_8_3_kappa_tau_V_vs_rp1"], kind: Kind::Sweep },
    FigureSpec { id: "8.10-8.11", title: "Figs 8.10–8.11", stems: &["fig_8_10_8_11_tracking_spiral"], kind: Kind::Tracking },
    FigureSpec { id: "8.12", title: "Fig. 8.12", stems: &["fig_8_12_tracking_path_3d"], kind: Kind::Tracking },
    FigureSpec { id: "8.13-8.14", title: "Figs 8.13–8.14", stems: &["fig_8_13_8_14_tracking_speed_sinusoid"], kind: Kind::Tracking },
];

/// The figure with this id.
pub fn spec(id: &str) -> Option<&'static FigureSpec> {
    FIGURES.iter().find(|f| f.id == id)
}

/// A `--only` name that names no figure.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{name}: no such figure; choose from {}", FIGURES.iter().map(|f| f.id).collect::<Vec<_>>().join(", "))]
pub struct UnknownFigure {
    pub name: String,
}

/// The figures named in `only` (all if empty), in the order of [`FIGURES`]: "5.1" selects
/// 5.1a and 5.1b, "fig-6.2" is "6.2".
pub fn select(only: &[String]) -> Result<Vec<&'static FigureSpec>, UnknownFigure> {
    if only.is_empty() {
        return Ok(FIGURES.iter().collect());
    }
    let mut hit = vec![false; FIGURES.len()];
    for o in only {
        let o = o.trim().trim_start_matches("fig-").trim_start_matches("fig");
        let mut any = false;
        for (k, f) in FIGURES.iter().enumerate() {
            if f.id == o || (f.id.starts_with(o) && f.id[o.len()..].chars().all(|c| c.is_ascii_alphabetic())) {
                hit[k] = true;
                any = true;
            }
        }
        if !any {
            return Err(UnknownFigure { name: o.to_string() });
        }
    }
    Ok(FIGURES.iter().zip(hit).filter(|(_, h)| *h).map(|(f, _)| f).collect())
}

/// The figure's typed data.
#[derive(Debug, Clone)]
pub enum FigureData {
    /// Figs 4.1–4.2.
    Scaling(scaling::ScalingFigure),
    NewtonRegion(ensemble::RegionFigure),
    Basin(ensemble::BasinFigure),
    Sweep(sweep::SweepFigure),
    Sagittal(Box<crate::sagittal::study::run::RunStudy>),
    /// Figs 7.1–7.7.
    Heading(Box<heading::HeadingFigure>),
    /// Figs 8.10–8.14.
    Tracking(Box<tracking::TrackingFigure>),
}

/// A computed figure: its data, and the caption and notes of the index (the caption's
/// numbers computed from the data).
#[derive(Debug, Clone)]
pub struct Figure {
    pub data: FigureData,
    pub caption: String,
    pub notes: Vec<String>,
}

/// Why a figure could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    #[error(transparent)]
    Vehicle(#[from] crate::vehicle::VehicleError),
    #[error(transparent)]
    Args(#[from] args::ArgError),
    #[error(transparent)]
    Component(#[from] crate::ensemble::UnknownComponent),
    #[error(transparent)]
    OutOfRange(#[from] crate::vehicle::OutOfRange),
    #[error(transparent)]
    Equilibrium(#[from] crate::equilibrium::EquilibriumError),
    #[error(transparent)]
    Runner(#[from] crate::ensemble::runner::RunnerError),
    #[error(transparent)]
    Sweep(#[from] crate::equilibrium::sweep::SweepError),
    /// Some sweep points could not be solved.
    #[error("{failures} of {points} sweep points could not be solved (see the error column)")]
    SweepPoints { failures: usize, points: usize },
    #[error(transparent)]
    Sagittal(#[from] crate::sagittal::SagittalError),
    /// The reference table of a figure cannot be read.
    #[error(transparent)]
    Reference(#[from] crate::datafile::DataFileError),
    #[error(transparent)]
    Table42(#[from] crate::study::table_4_2::Table42Error),
    /// A heading run of Figs 7.1–7.7 failed.
    #[error(transparent)]
    Heading(Box<crate::heading::run::HeadingRunError>),
    /// A tracking run of Figs 8.10–8.14 failed.
    #[error(transparent)]
    Tracking(Box<crate::tracking::run::TrackRunError>),
}

/// Where the command text puts the figure's files, and how to name the reference tables.
#[derive(Debug, Clone, Copy)]
pub struct CommandContext<'a> {
    /// The output directory.
    pub dir: &'a Path,
    pub resolution: Resolution,
    /// The `reproduce` flag naming the reference tables (" --reference DIR", or empty).
    pub reference_flag: &'a str,
}

impl FigureSpec {
    /// The file `stem.ext` in `dir`, as the command line names it.
    fn path(&self, dir: &Path, ext: &str) -> String {
        dir.join(format!("{}.{ext}", self.stems[0])).display().to_string()
    }

    /// The command line that writes this figure's files by itself (text for the index; the
    /// front end's grammar accepts it).
    pub fn command(&self, c: &CommandContext) -> String {
        let (csv, svg) = (self.path(c.dir, "csv"), self.path(c.dir, "svg"));
        let argv: Vec<String> = match self.kind {
            Kind::Scaling => return format!("glidefish reproduce table-4.2{} --plot {}", c.reference_flag, c.dir.display()),
            Kind::NewtonRegion | Kind::Basin => ensemble::Recipe::of(self.id, c.resolution).argv(&csv, &svg),
            Kind::Sweep => sweep::Recipe::of(self.id, c.resolution).argv(&csv, &svg),
            Kind::Sagittal => sagittal::Recipe::of(self.id).argv(&csv, &svg),
            // several runs in one figure: the figure's own command
            Kind::Heading | Kind::Tracking => return format!("glidefish reproduce figures --out {} --only {}", c.dir.display(), self.id),
        };
        format!("glidefish {}", argv.join(" "))
    }

    /// Compute the figure at `resolution`; the ensembles (Figs 5.1–5.3) report to `progress`.
    /// Figs 4.1–4.2 are computed from the dissertation's Table 4.2 (embedded) under Table
    /// 4.2's scaling law.
    pub fn compute(&self, resolution: Resolution, progress: &mut dyn Progress) -> Result<Figure, FigureError> {
        let rows = match self.kind {
            Kind::Scaling => crate::reference::table_4_2()?,
            _ => Vec::new(),
        };
        self.compute_with(resolution, &scaling::ScalingInputs { rows: &rows, law: crate::study::table_4_2::Law::Table42 }, progress)
    }

    /// [`Self::compute`], with Figs 4.1–4.2 computed from `scaling` (another copy of Table
    /// 4.2, another law).
    pub fn compute_with(&self, resolution: Resolution, scaling: &scaling::ScalingInputs, progress: &mut dyn Progress) -> Result<Figure, FigureError> {
        match self.kind {
            Kind::Scaling => scaling::compute(scaling),
            Kind::NewtonRegion => ensemble::newton_region(self.id, resolution, progress),
            Kind::Basin => ensemble::basin(self.id, resolution, progress),
            Kind::Sweep => sweep::compute(self.id, resolution),
            Kind::Sagittal => sagittal::compute(self.id),
            Kind::Heading => heading::compute(self.id),
            Kind::Tracking => tracking::compute(self.id),
        }
    }
}

/// The caption of Figs 4.1–4.2 around the statistics of the scaling study.
pub fn scaling_caption(statistics: &str) -> String {
    format!("Cost performance index (Fig. 4.1) and horizontal speed (Fig. 4.2) of the scaled glider against scale, Table 4.2's points beside the computed curves; {statistics}.")
}

/// `k` of `n` in percent.
pub(crate) fn percent(k: usize, n: usize) -> f64 {
    100.0 * k as f64 / n.max(1) as f64
}

/// The median (NaN if empty); sorts `v`.
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selection() {
        assert_eq!(select(&[]).unwrap().len(), FIGURES.len());
        let ids = |v: Vec<&FigureSpec>| v.iter().map(|f| f.id).collect::<Vec<_>>();
        assert_eq!(ids(select(&["5.1".into()]).unwrap()), ["5.1a", "5.1b"]);
        assert_eq!(ids(select(&["fig-6.2".into(), "4.1-4.2".into()]).unwrap()), ["4.1-4.2", "6.2"]);
        assert!(select(&["5.4".into()]).unwrap_err().to_string().contains("no such figure"));
        assert_eq!(median(&mut [3.0, 1.0, 2.0, 10.0]), 2.5);
    }
}
