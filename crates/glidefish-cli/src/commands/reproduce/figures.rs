//! `glidefish reproduce figures --out DIR`: every figure of the dissertation the project
//! implements, as SVG with the CSV data behind it and an index `DIR/README.md`.
//!
//! The figures are the library's list ([`glidefish::figures::FIGURES`]): each computes its
//! typed data and caption by calling the library; this module renders the data with the
//! renderers of the commands (`newton-region`, `basin`, `sweep spiral`, `sagittal run`), so
//! the files are those the command printed in the index writes. Figs 4.1–4.2 are the scaling
//! figures of `reproduce table-4.2 --plot`.

use std::path::Path;
use std::time::Instant;

use clap::ValueEnum;
use glidefish::ensemble::component::Component;
use glidefish::ensemble::heatmap::HeatMapSink;
use glidefish::ensemble::runner::sink::{csv_block, csv_header};
use glidefish::ensemble::runner::{Sink, TableRow};
use glidefish::ensemble::Axis;
use glidefish::figures::ensemble::{BasinFigure, RegionFigure};
use glidefish::figures::heading::{HeadingFigure, HeadingPanels};
use glidefish::figures::sweep::SweepFigure;
use glidefish::figures::scaling::ScalingInputs;
use glidefish::figures::{self as lib, CommandContext, Figure, FigureData, FigureError, FigureSpec, Kind};
use glidefish::sagittal::study::run::RunStudy;

use crate::commands::ensemble_run::Bar;
use crate::commands::sweep::SweepOutput;
use crate::error::{CliError, CliResult};
use crate::render::heatmap::{draw_map, grid, MapOptions};
use crate::render::record::Format;
use crate::render::write_atomic;

/// How dense the maps and sweeps are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Resolution {
    /// Coarse grids (under a second in all; for tests and a first look).
    Quick,
    /// The grids of the index (Fig 5.2: 21×21×10 starts, Fig 5.3: 11×11×11): seconds on 2 cores.
    Default,
    /// About twice as dense along every axis (eight times the starts of the 3-D maps): tens of seconds.
    Fine,
}

impl Resolution {
    fn lib(self) -> lib::Resolution {
        match self {
            Resolution::Quick => lib::Resolution::Quick,
            Resolution::Default => lib::Resolution::Default,
            Resolution::Fine => lib::Resolution::Fine,
        }
    }
}

/// Check `--only` names against the library's list ("5.1" selects 5.1a and 5.1b, "fig-6.2" = "6.2").
pub fn select(only: &[String]) -> CliResult<Vec<&'static str>> {
    let specs = lib::select(only).map_err(|e| CliError::bad(format!("--only {e}")))?;
    Ok(specs.iter().map(|f| f.id).collect())
}

/// What to write.
pub struct Request<'a> {
    pub dir: &'a Path,
    pub reference: &'a super::Reference,
    pub resolution: Resolution,
    pub figures: Vec<&'static str>,
    pub quiet: bool,
    pub scaling: super::Law,
}

/// One written figure, as the index lists it.
struct Entry {
    spec: &'static FigureSpec,
    files: Vec<String>,
    command: String,
    caption: String,
    notes: Vec<String>,
    seconds: f64,
}

/// Check that `dir` exists or can be made, and can be written (exit 2 otherwise).
pub fn prepare_dir(dir: &Path) -> CliResult {
    if dir.exists() && !dir.is_dir() {
        return Err(CliError::bad(format!("--out {}: exists and is not a directory", dir.display())));
    }
    std::fs::create_dir_all(dir).map_err(|e| CliError::bad(format!("--out {}: cannot create the directory: {e}", dir.display())))?;
    let probe = dir.join(format!(".glidefish-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| CliError::bad(format!("--out {}: cannot write into the directory: {e}", dir.display())))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Write the requested figures and the index. Figures that fail are reported together at the
/// end (exit 1), after every other figure and the index have been written.
pub fn write(r: &Request) -> CliResult {
    prepare_dir(r.dir)?;
    let started = Instant::now();
    let mut entries = Vec::new();
    let mut failures = Vec::new();
    let n = r.figures.len();
    for (k, id) in r.figures.iter().enumerate() {
        let spec = lib::spec(id).ok_or_else(|| CliError::failed(format!("internal error: unknown figure {id}")))?;
        let t = Instant::now();
        match figure(r, spec) {
            Ok(mut e) => {
                e.seconds = t.elapsed().as_secs_f64();
                if !r.quiet {
                    eprintln!("[{}/{n}] {:<13} {:>7.3} s  {}", k + 1, spec.title, e.seconds, e.files.iter().map(|f| r.dir.join(f).display().to_string()).collect::<Vec<_>>().join(", "));
                }
                entries.push(e);
            }
            Err(e) => {
                if !r.quiet {
                    eprintln!("[{}/{n}] {:<13} failed: {e}", k + 1, spec.title);
                }
                failures.push(format!("{}: {e}", spec.title));
            }
        }
    }
    let index = r.dir.join("README.md");
    write_atomic(&index, index_text(r, &entries, &failures).as_bytes())?;
    if !r.quiet {
        let n = entries.len();
        eprintln!("wrote {n} figure{} and {} in {:.1} s", if n == 1 { "" } else { "s" }, index.display(), started.elapsed().as_secs_f64());
    }
    if !failures.is_empty() {
        return Err(CliError::failed(format!("{} figure(s) failed: {}", failures.len(), failures.join("; "))));
    }
    Ok(())
}

fn index_text(r: &Request, entries: &[Entry], failures: &[String]) -> String {
    let mut s = String::from("# Figures of the dissertation, reproduced by glidefish\n\n");
    s += &format!(
        "Written by `glidefish reproduce figures --out {} --resolution {}` (glidefish {}). Each figure is an SVG with the CSV \
         data it is drawn from (every column names its unit); the command under it writes the same two files by itself. \
         What does not reproduce, and why: docs/discrepancies.md and docs/chapter6.md of the repository.\n\n",
        r.dir.display(),
        r.resolution.lib().name(),
        env!("CARGO_PKG_VERSION")
    );
    s += "| figure | files | seconds |\n|---|---|---|\n";
    for e in entries {
        s += &format!("| {} | {} | {:.2} |\n", e.spec.title, e.files.iter().map(|f| format!("[{f}]({f})")).collect::<Vec<_>>().join(", "), e.seconds);
    }
    s.push('\n');
    for e in entries {
        s += &format!("## {} (`--only {}`)\n\n", e.spec.title, e.spec.id);
        s += &format!("{}\n\n", e.caption);
        s += &format!("- files: {}\n", e.files.join(", "));
        s += &format!("- command: `{}`\n", e.command);
        for n in &e.notes {
            s += &format!("- note: {n}\n");
        }
        s.push('\n');
    }
    if !failures.is_empty() {
        s += "## Failed\n\n";
        for f in failures {
            s += &format!("- {f}\n");
        }
    }
    s
}

/// A figure that could not be computed: a failed computation (exit 1).
fn failed(e: FigureError) -> CliError {
    CliError::failed(e.to_string())
}

/// Compute figure `spec` through the library and write its files.
fn figure(r: &Request, spec: &'static FigureSpec) -> CliResult<Entry> {
    let flag = r.reference.flag();
    let command = spec.command(&CommandContext { dir: r.dir, resolution: r.resolution.lib(), reference_flag: &flag });
    let mut bar = Bar::new(spec.title, r.quiet);
    let rows = match spec.kind {
        Kind::Scaling => glidefish::reference::scaling_rows(&r.reference.load(glidefish::reference::TABLE_4_2)?)?,
        _ => Vec::new(),
    };
    let scaling = ScalingInputs { rows: &rows, law: r.scaling.into() };
    let Figure { data, caption, notes } = spec.compute_with(r.resolution.lib(), &scaling, &mut bar).map_err(failed)?;
    let stem = spec.stems[0];
    let (csv, svg) = (format!("{stem}.csv"), format!("{stem}.svg"));
    let (pc, ps) = (r.dir.join(&csv), r.dir.join(&svg));
    let (files, caption) = match data {
        FigureData::Scaling(f) => (super::scaling_figures(r.dir, &f)?, caption),
        FigureData::NewtonRegion(f) => {
            region_files(&f, &pc, &ps)?;
            (vec![svg, csv], caption)
        }
        FigureData::Basin(f) => {
            basin_files(&f, &pc, &ps)?;
            (vec![svg, csv], caption)
        }
        FigureData::Sweep(f) => {
            sweep_files(&f, &pc, &ps)?;
            (vec![svg, csv], caption)
        }
        FigureData::Sagittal(st) => {
            sagittal_files(&st, &pc, &ps)?;
            (vec![svg, csv], caption)
        }
        FigureData::Heading(f) => {
            heading_files(&f, &pc, &ps)?;
            (vec![svg, csv], caption)
        }
        FigureData::Tracking(f) => {
            tracking_files(&f, &pc, &ps)?;
            (vec![svg, csv], caption)
        }
    };
    Ok(Entry { spec, files, command, caption, notes, seconds: 0.0 })
}

// ---------------------------------------------------------------------------------------
// Rendering the typed data with the commands' renderers

/// An ensemble's rows as the CSV `newton-region` / `basin --out x.csv` writes.
fn rows_csv<R: TableRow>(layout: &R::Layout, rows: &[R]) -> String {
    let mut s = csv_header::<R>(layout);
    csv_block(rows, &mut s);
    s
}

/// The heat maps' axes: name with display unit, values in display units.
fn axes_meta<C: Component>(axes: &[Axis], components: &[C]) -> Vec<(String, Vec<f64>)> {
    axes.iter().zip(components).map(|(a, c)| (format!("{}_{}", a.name, c.unit()), a.values.iter().map(|v| v * c.display_factor()).collect())).collect()
}

/// The heat map of `rows` (values `f` of each row), drawn as the commands draw it.
#[allow(clippy::too_many_arguments)]
fn heat_map<R, F: FnMut(&R, &mut Vec<f64>) -> u64>(rows: &[R], meta: &[(String, Vec<f64>)], cols: &[String], label: &str, title: &str, options: &MapOptions, out: &Path, f: F) -> CliResult {
    let map = grid(meta, cols.len(), options).map_err(|e| CliError::failed(format!("plot {}: {e}", out.display())))?;
    let mut sink = HeatMapSink::new(map, f);
    sink.write_block(0, rows).map_err(|e| CliError::failed(e.to_string()))?;
    draw_map(&sink.map, out, meta, cols, label, title, options).map_err(|e| CliError::failed(format!("plot {}: {e}", out.display())))
}

/// The title of a Chapter 5 map.
fn map_title(f: &glidefish::figures::ensemble::Setup, what: &str) -> String {
    let [m0, rp1, tail] = f.controls_text;
    format!("{}: {what}, m0 = {m0}, r_p1 = {rp1}, tail = {tail}", f.vehicle.name)
}

fn region_files(f: &RegionFigure, csv: &Path, svg: &Path) -> CliResult {
    let layout = glidefish::ensemble::region_map::RegionLayout { components: f.components.clone(), methods: f.methods.clone() };
    write_atomic(csv, rows_csv(&layout, &f.rows).as_bytes())?;
    let cols: Vec<String> = f.methods.iter().map(|m| format!("{}_outcome", m.name())).collect();
    let target: Vec<f64> = f.components.iter().map(|c| f.target[c.index()] * c.display_factor()).collect();
    let options = MapOptions { at: Some(target.clone()), marker: Some(target), categories: ["target", "other physical root", "non-physical root", "failed"].map(String::from).to_vec() };
    let outcomes = |row: &glidefish::ensemble::region_map::RegionRow, out: &mut Vec<f64>| {
        out.extend(row.results.iter().map(|(_, m)| m.outcome as f64));
        row.index
    };
    let title = map_title(&f.setup, "Newton convergence region");
    heat_map(&f.rows, &axes_meta(&f.axes, &f.components), &cols, "Newton outcome", &title, &options, svg, outcomes)
}

fn basin_files(f: &BasinFigure, csv: &Path, svg: &Path) -> CliResult {
    write_atomic(csv, rows_csv(&f.components, &f.rows).as_bytes())?;
    let target: Vec<f64> = f.components.iter().map(|c| f.base[c.index()] * c.display_factor()).collect();
    let options = MapOptions { at: Some(target.clone()), marker: Some(target), categories: Vec::new() };
    let time = |row: &glidefish::ensemble::basin_map::BasinRow, out: &mut Vec<f64>| {
        out.push(row.time_s);
        row.index
    };
    let title = map_title(&f.setup, "basin of the steady spiral");
    heat_map(&f.rows, &axes_meta(&f.axes, &f.components), &["time_s".to_string()], "convergence time (s); grey: not converged; ×: target", &title, &options, svg, time)
}

/// The dissertation's units for the figures' axes and legends: m0 in g, r_p1 in cm (the CSV
/// keeps the SI keys).
fn dissertation_units() -> crate::render::record::Typed {
    use glidefish::units::Dimension;
    crate::render::record::Typed::of(&[("m0_kg", "1g", Dimension::MASS), ("r_p1_m", "1cm", Dimension::LENGTH)])
}

fn sweep_files(f: &SweepFigure, csv: &Path, svg: &Path) -> CliResult {
    let o = SweepOutput { format: Format::Csv, out: Some(csv.to_path_buf()), plot: Some(svg.to_path_buf()), figure: Default::default(), x: Some(f.x.to_string()), y: Some(f.ys.join(",")), typed: dissertation_units() };
    crate::commands::sweep::write_spiral(&f.vehicle, &f.axes, &f.points, &o).map(|_| ())
}

fn sagittal_files(st: &RunStudy, csv: &Path, svg: &Path) -> CliResult {
    write_atomic(csv, crate::commands::sagittal::run::samples_csv(&st.runs).as_bytes())?;
    crate::commands::sagittal::run::figure(svg, st).map_err(CliError::failed)
}

/// Figs 7.1–7.7: every run's samples (long format, one row per run and time) and the figure.
fn heading_files(f: &HeadingFigure, csv: &Path, svg: &Path) -> CliResult {
    use crate::commands::heading::figure as hf;
    let mut t = String::from("run,k1,k2,t_s,yaw_error_deg,tail_deg,tail_cmd_deg,beta_deg,x_m,y_m,z_m\n");
    for (i, r) in f.runs.iter().enumerate() {
        let o = &r.outcome;
        for ((smp, e), beta) in o.trajectory.samples.iter().zip(&o.yaw_error).zip(hf::sideslip(o)) {
            t += &format!(
                "{i},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}\n",
                r.k1,
                r.k2,
                smp.t,
                e.to_degrees(),
                smp.controls.tail.to_degrees(),
                smp.commanded.tail.to_degrees(),
                beta.1,
                smp.state[0],
                smp.state[1],
                smp.state[2]
            );
        }
    }
    write_atomic(csv, t.as_bytes())?;
    let runs: Vec<(String, &glidefish::heading::run::HeadingOutcome)> = f.runs.iter().map(|r| (r.label.clone(), &r.outcome)).collect();
    let charts = match f.panels {
        HeadingPanels::TimeHistories => hf::time_charts(&runs, f.duration),
        HeadingPanels::TopView => vec![hf::top_view(&runs)],
    };
    hf::draw(svg, &f.title, &charts).map_err(CliError::failed)
}

/// Figs 8.10–8.14: every run's ticks (the columns of `track run --out`) and the figure.
fn tracking_files(f: &glidefish::figures::tracking::TrackingFigure, csv: &Path, svg: &Path) -> CliResult {
    use crate::commands::track::run as tr;
    let runs: Vec<(String, &glidefish::tracking::run::TrackOutcome)> = f.runs.iter().map(|(l, o)| (l.clone(), o)).collect();
    match f.panels {
        glidefish::figures::tracking::TrackingPanels::TimeHistories => {
            write_atomic(csv, tr::ticks_csv(&runs).as_bytes())?;
            tr::figure(svg, &f.title, f.duration, &runs).map_err(CliError::failed)
        }
        glidefish::figures::tracking::TrackingPanels::Path3d => {
            let mut t = String::from("path,t_s,x_m,y_m,z_m\n");
            for (label, o) in &runs {
                for smp in &o.trajectory.samples {
                    t += &format!("{label},{:?},{:?},{:?},{:?}\n", smp.t, smp.state[0], smp.state[1], smp.state[2]);
                }
            }
            if let Some((_, o)) = runs.first() {
                for (smp, p) in o.trajectory.samples.iter().zip(&f.helix) {
                    t += &format!("reference helix,{:?},{:?},{:?},{:?}\n", smp.t, p[0], p[1], p[2]);
                }
            }
            write_atomic(csv, t.as_bytes())?;
            tr::path3d(svg, &f.title, &runs, &f.helix).map_err(CliError::failed)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::{Cli, Command};
    use clap::Parser;

    #[test]
    fn selection() {
        assert_eq!(select(&[]).unwrap().len(), lib::FIGURES.len());
        assert_eq!(select(&["5.1".into()]).unwrap(), ["5.1a", "5.1b"]);
        assert_eq!(select(&["fig-6.2".into(), "4.1-4.2".into()]).unwrap(), ["4.1-4.2", "6.2"]);
        let e = select(&["5.4".into()]).unwrap_err().to_string();
        assert!(e.contains("--only 5.4: no such figure; choose from 4.1-4.2, 5.1a"), "{e}");
    }

    #[test]
    fn every_figure_command_parses_with_the_cli_grammar() {
        // the index prints these for a user to type: the grammar must accept each of them
        // (output paths are checked as they are parsed, so the folder must exist)
        let dir = std::env::temp_dir().join(format!("glidefish-figure-grammar-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for res in [Resolution::Quick, Resolution::Default, Resolution::Fine] {
            for spec in lib::FIGURES {
                let text = spec.command(&CommandContext { dir: &dir, resolution: res.lib(), reference_flag: " --reference ../data" });
                let argv: Vec<&str> = text.split_whitespace().collect();
                assert_eq!(argv[0], "glidefish");
                let cli = Cli::try_parse_from(&argv).unwrap_or_else(|e| panic!("`{text}` does not parse: {e}"));
                let ok = match (spec.kind, &cli.command) {
                    (Kind::Scaling, Command::Reproduce(_)) => true,
                    (Kind::NewtonRegion, Command::NewtonRegion(a)) => a.run.out == dir.join(format!("{}.csv", spec.stems[0])),
                    (Kind::Basin, Command::Basin(a)) => a.plot.as_deref() == Some(dir.join(format!("{}.svg", spec.stems[0])).as_path()),
                    (Kind::Sweep, Command::Sweep(crate::commands::sweep::SweepCmd::Spiral(a))) => a.output.format == Format::Csv,
                    (Kind::Sagittal, Command::Sagittal(crate::commands::sagittal::SagittalCmd::Run(_))) => true,
                    (Kind::Heading | Kind::Tracking, Command::Reproduce(a)) => a.only == [spec.id],
                    _ => false,
                };
                assert!(ok, "{}: `{text}` is not the figure's command", spec.id);
            }
        }
    }
}
