//! `glidefish reproduce`: the dissertation's tables beside the computed ones, and its figures.
//!
//! Each table reads its reference CSV (the copy embedded in the library, [`glidefish::reference`],
//! or the one in `--reference DIR`), computes every
//! row with the library, and prints the printed value, the computed value and their
//! difference, with a summary of the largest |difference| per column. What does and does
//! not reproduce, and why, is in `docs/discrepancies.md`. `reproduce figures` (and
//! `reproduce all --out DIR`) writes every figure with its data and an index (`figures.rs`).

mod figures;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use glidefish::equilibrium::NewtonOptions;
use glidefish::figures::scaling::ScalingFigure;
use glidefish::units::Dimension;
use glidefish::vehicle::builtin;
use glidefish::Vehicle;

use super::args::quantity;
use glidefish::datafile::DataFile as Csv;
use glidefish::reference::{self, Table as RefTable};
use glidefish::study::{table_4_1, table_4_2, table_5_2};
use super::identify::{self, Summary};
use glidefish::identify::file::DataSpec;
use glidefish::identify::request::{identify as run_identify, Request as IdentifyRequest};
use crate::error::{CliError, CliResult};
use crate::render::json::{self, Layout};
use crate::render::record::Format;
use crate::render::write_atomic;
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

/// Reproduce the dissertation's tables beside the computed ones, and its figures.
///
/// table-4.1: steady glides in the sagittal plane (both wing sets); table-4.2: the scaling
/// study (and, with --plot DIR, Figs 4.1–4.2); table-5.2: steady spirals; figures: every
/// figure — Figs 4.1–4.2, 5.1–5.3, 5.5–5.6, 6.2–6.6, 7.1–7.7, 8.1–8.3 — as SVG with its CSV data and
/// an index DIR/README.md (needs --out DIR); all: the three tables, and with --out DIR
/// (or --plot DIR) every figure too.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    #[command(flatten)]
    pub threads: crate::cli::Threads,
    /// Which table, or figures.
    #[arg(value_enum)]
    pub what: What,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Directory holding copies of the reference CSVs (table_4_1_steady_glide.csv, …) to use
    /// instead of the dissertation's tables built into glidefish, e.g. my-tables/.
    #[arg(long, value_name = "DIR")]
    pub reference: Option<PathBuf>,
    /// Directory for figures: with table-4.2 Figs 4.1–4.2; with figures or all every figure,
    /// its CSV data and the index README.md (--out and --plot are the same option), e.g. figs/.
    #[arg(long, visible_alias = "out", value_name = "DIR")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub figure: crate::cli::FigureArgs,
    /// Density of the figures' maps and sweeps: quick (under a second in all), default (Fig 5.2:
    /// 21×21×10 starts, Fig 5.3: 11×11×11), fine (twice as dense along every axis).
    #[arg(long, value_enum, default_value = "default")]
    pub resolution: figures::Resolution,
    /// Only these figures, comma-separated, e.g. 5.1,5.5,6.2 (ids: 4.1-4.2, 5.1a, 5.1b, 5.2,
    /// 5.3, 5.5, 5.6, 6.2, 6.3-6.4, 6.5-6.6, 7.1-7.3, 7.4-7.6, 7.7, 8.1, 8.2, 8.3; 5.1 = both
    /// panels).
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// No progress lines (one per figure, with its time) on standard error.
    #[arg(long, short)]
    pub quiet: bool,
    /// Scaling law of table-4.2: as the table's columns show (masses ∝ scale, S fixed) or
    /// geometric similarity (masses ∝ scale³, S ∝ scale²).
    #[arg(long, value_enum, default_value = "table-4.2")]
    pub scaling: Law,
    /// The mass m of eq (4.10), z_cg = m_w·r_w3/m, that turns Table 4.1's z_cg into
    /// m_w·r_w3 (default: the glider's weight in Table 4.3).
    #[arg(long, default_value = "4.2kg")]
    pub zcg_mass: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum What {
    #[value(name = "table-4.1")]
    Table41,
    #[value(name = "table-4.2")]
    Table42,
    #[value(name = "table-5.2")]
    Table52,
    /// Every figure (needs --out DIR).
    Figures,
    All,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Law {
    /// Masses and m0 ∝ scale, S unchanged, C_M and r_p1 ∝ scale (Table 4.2's columns).
    #[value(name = "table-4.2")]
    Table42,
    /// Geometric similarity: masses ∝ scale³, S ∝ scale², lengths ∝ scale.
    Geometric,
}

impl From<Law> for table_4_2::Law {
    fn from(l: Law) -> Self {
        match l {
            Law::Table42 => table_4_2::Law::Table42,
            Law::Geometric => table_4_2::Law::Geometric,
        }
    }
}

/// Where the reference tables come from.
#[derive(Debug, Clone)]
pub enum Reference {
    /// The tables built into the library ([`glidefish::reference`]).
    Embedded,
    /// Copies in a directory (`--reference DIR`).
    Dir(PathBuf),
}

impl Reference {
    /// A table's text from its source, parsed.
    pub fn load(&self, t: RefTable) -> CliResult<Csv> {
        match self {
            Reference::Embedded => Ok(t.data()?),
            Reference::Dir(d) => super::datafile::read(&d.join(t.file)),
        }
    }

    /// The option that selects this source on a command line: `""` or ` --reference DIR`.
    pub fn flag(&self) -> String {
        match self {
            Reference::Embedded => String::new(),
            Reference::Dir(d) => format!(" --reference {}", d.display()),
        }
    }
}

const DEG: f64 = std::f64::consts::PI / 180.0;

pub fn run(a: ReproduceArgs) -> CliResult {
    let dir = match &a.reference {
        Some(d) => Reference::Dir(check_reference_dir(d)?),
        None => Reference::Embedded,
    };
    let zcg_mass = quantity("--zcg-mass", &a.zcg_mass, Dimension::MASS)?;
    if !(zcg_mass > 0.0) {
        return Err(CliError::bad(format!("--zcg-mass: must be positive (got {})", a.zcg_mass)));
    }
    let with_figures = matches!(a.what, What::Figures | What::All) && a.plot.is_some();
    if a.what == What::Figures && a.plot.is_none() {
        return Err(CliError::bad("reproduce figures: give the output directory, --out DIR"));
    }
    if !a.only.is_empty() && !with_figures {
        return Err(CliError::bad("--only: selects figures; use it with `reproduce figures --out DIR` or `reproduce all --out DIR`"));
    }
    let request = match (&a.plot, with_figures) {
        (Some(p), true) => {
            let figures = figures::select(&a.only)?;
            figures::prepare_dir(p)?;
            Some(figures::Request { dir: p, reference: &dir, resolution: a.resolution, figures, quiet: a.quiet, scaling: a.scaling })
        }
        _ => None,
    };
    let which: Vec<What> = match a.what {
        What::All => vec![What::Table41, What::Table42, What::Table52],
        What::Figures => vec![],
        w => vec![w],
    };
    let mut tables = Vec::new();
    let mut failures = Vec::new();
    for w in which {
        let t = match w {
            What::Table41 => table_4_1(&dir, zcg_mass)?,
            What::Table42 => {
                let (t, study) = table_4_2(&dir, a.scaling)?;
                if let (Some(p), What::Table42) = (&a.plot, a.what) {
                    let base = builtin_vehicle("miniature-glider")?;
                    let curve = table_4_2::curve(&base, study.law, &NewtonOptions::default());
                    let files = scaling_figures(p, &glidefish::figures::scaling::data(&study, curve))?;
                    if !a.quiet {
                        eprintln!("wrote {}", files.iter().map(|f| p.join(f).display().to_string()).collect::<Vec<_>>().join(", "));
                    }
                }
                t
            }
            What::Table52 => table_5_2(&dir)?,
            What::All | What::Figures => unreachable!("expanded above"),
        };
        failures.extend(t.failures.iter().map(|f| format!("{}: {f}", t.name)));
        tables.push(t);
    }
    if !tables.is_empty() {
        crate::render::output::write_stdout(render_all(&tables, a.format).as_bytes())?;
    }
    if let Some(r) = &request {
        figures::write(r)?;
    }
    if !failures.is_empty() {
        return Err(CliError::failed(format!("{} row(s) could not be computed: {}", failures.len(), failures.join("; "))));
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Reference files

fn check_reference_dir(dir: &Path) -> CliResult<PathBuf> {
    if dir.is_dir() {
        return Ok(dir.to_path_buf());
    }
    let cwd = std::env::current_dir().map(|c| c.display().to_string()).unwrap_or_else(|_| "?".into());
    let resolved = if dir.is_absolute() { dir.to_path_buf() } else { Path::new(&cwd).join(dir) };
    Err(CliError::bad(format!(
        "reference directory not found: looked in {} (resolved from the current directory {} as {}); pass --reference DIR, the folder holding {}, {} and {} (or leave --reference out to use the tables built into glidefish)",
        dir.display(),
        cwd,
        resolved.display(),
        reference::TABLE_4_1.file,
        reference::TABLE_4_2.file,
        reference::TABLE_5_2.file
    )))
}

fn builtin_vehicle(name: &str) -> CliResult<Vehicle> {
    builtin::load(name).map_err(|e| CliError::failed(format!("built-in vehicle {name}: {e}")))
}

/// Fit `fit` to a reference table with `glidefish identify`'s code and summarise it; the
/// equivalent command is part of the summary.
fn identification(csv: &Csv, vehicle: &Vehicle, vehicle_arg: &str, fit: &[&str], select: Option<(&str, &str)>, zcg_mass: Option<f64>) -> CliResult<Summary> {
    let mut command = format!("glidefish identify {}", csv.origin);
    if let Some((c, v)) = select {
        command.push_str(&format!(" --select {c}={v}"));
    }
    if vehicle_arg != "miniature-glider" {
        command.push_str(&format!(" --vehicle {vehicle_arg}"));
    }
    for f in fit {
        command.push_str(&format!(" --fit {f}"));
    }
    if let Some(m) = zcg_mass {
        command.push_str(&format!(" --zcg-mass {}kg", glidefish::units::format_number(m)));
    }
    let spec = DataSpec { select: select.map(|(c, v)| vec![(c.to_string(), v.to_string())]).unwrap_or_default(), ..Default::default() };
    let fit = fit.iter().map(|f| identify::parse_fit(f, vehicle)).collect::<CliResult<Vec<_>>>()?;
    let outcome = run_identify(&IdentifyRequest { vehicle, data: csv, fit, spec, zcg_mass, options: Default::default() })
        .map_err(|e| CliError::failed(format!("{command}: {e}")))?;
    Ok(identify::summary(&outcome, &command))
}

// ---------------------------------------------------------------------------------------
// Result tables

#[derive(Debug, Clone)]
enum Cell {
    Num(f64, usize),
    Text(String),
    /// yes/no in the table, true/false in JSON and CSV.
    Flag(bool),
}

#[derive(Debug, Clone)]
struct Column {
    key: String,
    header: String,
    /// A difference column: summarised by max |value|.
    diff: bool,
    /// Factor from the printed unit (the dissertation's g, cm) to the unit of `key` (SI):
    /// CSV and JSON carry SI keys and values, the table the dissertation's
    /// (docs/output-conventions.md).
    si: f64,
}

impl Column {
    /// A cell as CSV and JSON carry it: in the unit of the key.
    fn machine(&self, c: &Cell) -> Cell {
        match c {
            Cell::Num(x, d) if self.si != 1.0 => Cell::Num(glidefish::units::decimal::snap(x * self.si), *d),
            c => c.clone(),
        }
    }
}

/// A group of columns printed together in the table format (the id columns repeat).
#[derive(Debug, Clone)]
struct Group {
    title: String,
    columns: std::ops::Range<usize>,
}

#[derive(Debug, Clone)]
struct Table {
    name: &'static str,
    title: String,
    columns: Vec<Column>,
    /// Number of leading id columns.
    ids: usize,
    groups: Vec<Group>,
    rows: Vec<Vec<Cell>>,
    /// Rows excluded from the second summary line (flagged as typos).
    flagged: Vec<bool>,
    notes: Vec<String>,
    failures: Vec<String>,
    /// What `glidefish identify` infers from the table (printed after the groups).
    identification: Vec<Summary>,
}

struct TableBuilder {
    t: Table,
    group_start: usize,
    group_title: Option<String>,
}

impl TableBuilder {
    fn new(name: &'static str, title: impl Into<String>) -> Self {
        TableBuilder {
            t: Table {
                name,
                title: title.into(),
                columns: Vec::new(),
                ids: 0,
                groups: Vec::new(),
                rows: Vec::new(),
                flagged: Vec::new(),
                notes: Vec::new(),
                failures: Vec::new(),
                identification: Vec::new(),
            },
            group_start: 0,
            group_title: None,
        }
    }
    fn id(&mut self, key: &str, header: &str) -> &mut Self {
        self.id_si(key, header, 1.0)
    }
    /// An id column printed in the dissertation's unit, its key and machine value in SI
    /// (`factor` from the one to the other).
    fn id_si(&mut self, key: &str, header: &str, factor: f64) -> &mut Self {
        self.t.columns.push(Column { key: key.into(), header: header.into(), diff: false, si: factor });
        self.t.ids += 1;
        self.group_start = self.t.columns.len();
        self
    }
    fn group(&mut self, title: impl Into<String>) -> &mut Self {
        self.close_group();
        self.group_title = Some(title.into());
        self.group_start = self.t.columns.len();
        self
    }
    fn close_group(&mut self) {
        if let Some(title) = self.group_title.take() {
            self.t.groups.push(Group { title, columns: self.group_start..self.t.columns.len() });
        }
    }
    fn col(&mut self, key: &str, header: &str) -> &mut Self {
        self.t.columns.push(Column { key: key.into(), header: header.into(), diff: false, si: 1.0 });
        self
    }
    fn diff(&mut self, key: &str, header: &str) -> &mut Self {
        self.t.columns.push(Column { key: key.into(), header: header.into(), diff: true, si: 1.0 });
        self
    }
    fn finish(mut self) -> Table {
        self.close_group();
        self.t
    }
}

fn num(x: f64, decimals: usize) -> Cell {
    Cell::Num(x, decimals)
}

fn text(s: impl Into<String>) -> Cell {
    Cell::Text(s.into())
}

impl Table {
    fn push(&mut self, row: Vec<Cell>, flagged: bool) {
        assert_eq!(row.len(), self.columns.len(), "{}: row width", self.name);
        self.rows.push(row);
        self.flagged.push(flagged);
    }

    /// max |value| of a difference column over the rows (optionally without the flagged ones).
    fn max_abs(&self, c: usize, skip_flagged: bool) -> Option<f64> {
        let mut m: Option<f64> = None;
        for (r, f) in self.rows.iter().zip(&self.flagged) {
            if skip_flagged && *f {
                continue;
            }
            if let Cell::Num(x, _) = r[c] {
                if x.is_finite() {
                    m = Some(m.map_or(x.abs(), |v: f64| v.max(x.abs())));
                }
            }
        }
        m
    }

    fn any_flagged(&self) -> bool {
        self.flagged.iter().any(|f| *f)
    }

    fn decimals(&self, c: usize) -> usize {
        self.rows
            .iter()
            .find_map(|r| match r[c] {
                Cell::Num(_, d) => Some(d),
                _ => None,
            })
            .unwrap_or(4)
    }
}

fn fmt_num(x: f64, d: usize) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    let s = format!("{x:.d$}");
    // no "-0.000"
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

fn cell_text(c: &Cell) -> String {
    match c {
        Cell::Num(x, d) => fmt_num(*x, *d),
        Cell::Text(t) => t.clone(),
        Cell::Flag(b) => if *b { "yes" } else { "NO" }.to_string(),
    }
}

fn render_table_text(t: &Table) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "== {} — {}", t.name, t.title);
    for n in &t.notes {
        let _ = writeln!(s, "   {n}");
    }
    let summaries: Vec<(&str, bool)> =
        if t.any_flagged() { vec![("max |Δ|", false), ("max |Δ| w/o flagged", true)] } else { vec![("max |Δ|", false)] };
    for g in &t.groups {
        let cols: Vec<usize> = (0..t.ids).chain(g.columns.clone()).collect();
        let mut lines: Vec<Vec<String>> = Vec::new();
        lines.push(cols.iter().map(|&c| t.columns[c].header.clone()).collect());
        for r in &t.rows {
            lines.push(cols.iter().map(|&c| cell_text(&r[c])).collect());
        }
        // a group without difference columns has no summary lines
        let group_summaries: &[(&str, bool)] = if cols.iter().any(|&c| t.columns[c].diff) { &summaries } else { &[] };
        for (label, skip) in group_summaries {
            let mut line: Vec<String> = Vec::new();
            for (i, &c) in cols.iter().enumerate() {
                if i == 0 {
                    line.push(label.to_string());
                } else if t.columns[c].diff {
                    line.push(t.max_abs(c, *skip).map(|m| fmt_num(m, t.decimals(c))).unwrap_or_default());
                } else {
                    line.push(String::new());
                }
            }
            lines.push(line);
        }
        let n = cols.len();
        let nsum = group_summaries.len();
        let ndata = lines.len() - nsum;
        let mut w = vec![0usize; n];
        for (li, l) in lines.iter().enumerate() {
            for (i, cell) in l.iter().enumerate() {
                // a summary label spans the id columns; it does not widen the first one
                if !(li >= ndata && i == 0) {
                    w[i] = w[i].max(cell.chars().count());
                }
            }
        }
        let label_w = summaries.iter().map(|(l, _)| l.chars().count()).max().unwrap_or(0);
        let id_span: usize = w[..t.ids].iter().sum::<usize>() + 2 * (t.ids - 1);
        if label_w > id_span {
            w[t.ids - 1] += label_w - id_span;
        }
        let _ = writeln!(s, "\n-- {}", g.title);
        let numeric: Vec<bool> = cols.iter().map(|&c| t.rows.iter().any(|r| matches!(r[c], Cell::Num(..)))).collect();
        for (li, l) in lines.iter().enumerate() {
            let summary = li >= ndata;
            if li == ndata {
                let total: usize = w.iter().sum::<usize>() + 2 * (n - 1);
                let _ = writeln!(s, "{}", "-".repeat(total));
            }
            let mut out = String::new();
            let mut i = 0;
            if summary {
                let span: usize = w[..t.ids].iter().sum::<usize>() + 2 * (t.ids - 1);
                let _ = write!(out, "{:<span$}", l[0]);
                i = t.ids;
            }
            while i < n {
                if i > 0 {
                    out.push_str("  ");
                }
                if numeric[i] {
                    let _ = write!(out, "{:>width$}", l[i], width = w[i]);
                } else {
                    let _ = write!(out, "{:<width$}", l[i], width = w[i]);
                }
                i += 1;
            }
            let _ = writeln!(s, "{}", out.trim_end());
        }
    }
    if !t.identification.is_empty() {
        let _ = writeln!(s, "\n-- identification: what the table implies (glidefish identify)");
        for id in &t.identification {
            for (i, l) in id.lines.iter().enumerate() {
                let _ = writeln!(s, "{}{l}", if i == 0 { "   " } else { "     " });
            }
        }
    }
    if !t.failures.is_empty() {
        let _ = writeln!(s, "\nfailed rows:");
        for f in &t.failures {
            let _ = writeln!(s, "   {f}");
        }
    }
    s
}

// JSON: serde through render::json (the records layout: one line); rows and the summary keep
// the columns' order.

/// A cell's JSON value: a number (null if not finite), a text or a flag.
struct CellJson<'a>(&'a Cell);

impl Serialize for CellJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.0 {
            Cell::Num(x, _) => s.serialize_f64(*x),
            Cell::Text(t) => s.serialize_str(t),
            Cell::Flag(b) => s.serialize_bool(*b),
        }
    }
}

/// One row: every column's key and value, then `flagged`.
struct RowJson<'a>(&'a Table, usize);

impl Serialize for RowJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (t, i) = (self.0, self.1);
        let mut m = s.serialize_map(Some(t.columns.len() + 1))?;
        for (c, v) in t.columns.iter().zip(&t.rows[i]) {
            m.serialize_entry(&c.key, &CellJson(&c.machine(v)))?;
        }
        m.serialize_entry("flagged", &t.flagged[i])?;
        m.end()
    }
}

/// `max_abs_KEY` of every difference column (and `max_abs_KEY_without_flagged` when rows are
/// flagged).
struct SummaryJson<'a>(&'a Table);

impl Serialize for SummaryJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let t = self.0;
        let mut m = s.serialize_map(None)?;
        for (c, col) in t.columns.iter().enumerate() {
            if col.diff {
                m.serialize_entry(&format!("max_abs_{}", col.key), &t.max_abs(c, false))?;
                if t.any_flagged() {
                    m.serialize_entry(&format!("max_abs_{}_without_flagged", col.key), &t.max_abs(c, true))?;
                }
            }
        }
        m.end()
    }
}

/// A table as JSON: name, title, notes, rows, summary, identification, failures.
struct TableJson<'a>(&'a Table);

impl Serialize for TableJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let t = self.0;
        let mut m = s.serialize_map(Some(7))?;
        m.serialize_entry("table", t.name)?;
        m.serialize_entry("title", &t.title)?;
        m.serialize_entry("notes", &t.notes)?;
        let rows: Vec<RowJson> = (0..t.rows.len()).map(|i| RowJson(t, i)).collect();
        m.serialize_entry("rows", &rows)?;
        m.serialize_entry("summary", &SummaryJson(t))?;
        let ids: Vec<&identify::SummaryJson> = t.identification.iter().map(|i| &i.json).collect();
        m.serialize_entry("identification", &ids)?;
        m.serialize_entry("failures", &t.failures)?;
        m.end()
    }
}

#[derive(Serialize)]
struct AllJson<'a> {
    tables: Vec<TableJson<'a>>,
}

fn csv_cell(c: &Cell) -> String {
    match c {
        Cell::Num(x, _) if x.is_finite() => format!("{x:?}"),
        Cell::Num(..) => String::new(),
        Cell::Text(t) if t.contains(',') || t.contains('"') => format!("\"{}\"", t.replace('"', "\"\"")),
        Cell::Text(t) => t.clone(),
        Cell::Flag(b) => b.to_string(),
    }
}

/// CSV: a header, one line per row, and summary lines whose first cell names them
/// (`max_abs_diff`, `max_abs_diff_without_flagged`) with values in the difference columns,
/// then the identification results as `# identification: ...` comment lines.
fn render_table_csv(t: &Table) -> String {
    let mut s = String::new();
    let mut header: Vec<&str> = t.columns.iter().map(|c| c.key.as_str()).collect();
    header.push("flagged");
    let _ = writeln!(s, "{}", header.join(","));
    for (r, f) in t.rows.iter().zip(&t.flagged) {
        let mut cells: Vec<String> = r.iter().zip(&t.columns).map(|(c, col)| csv_cell(&col.machine(c))).collect();
        cells.push(f.to_string());
        let _ = writeln!(s, "{}", cells.join(","));
    }
    let mut summaries = vec![("max_abs_diff", false)];
    if t.any_flagged() {
        summaries.push(("max_abs_diff_without_flagged", true));
    }
    for (label, skip) in summaries {
        let mut cells = Vec::new();
        for (c, col) in t.columns.iter().enumerate() {
            if c == 0 {
                cells.push(label.to_string());
            } else if col.diff {
                cells.push(t.max_abs(c, skip).map(|m| format!("{m:?}")).unwrap_or_default());
            } else {
                cells.push(String::new());
            }
        }
        cells.push(String::new());
        let _ = writeln!(s, "{}", cells.join(","));
    }
    // what identification infers, as comment lines (CSV readers that skip `#` ignore them)
    for id in &t.identification {
        for l in &id.lines {
            let _ = writeln!(s, "# identification: {l}");
        }
    }
    s
}

fn render_all(tables: &[Table], f: Format) -> String {
    match f {
        Format::Table => tables.iter().map(render_table_text).collect::<Vec<_>>().join("\n"),
        Format::Json => {
            if tables.len() == 1 {
                json::to_string(&TableJson(&tables[0]), Layout::Records) + "\n"
            } else {
                json::to_string(&AllJson { tables: tables.iter().map(TableJson).collect() }, Layout::Records) + "\n"
            }
        }
        Format::Csv => {
            if tables.len() == 1 {
                render_table_csv(&tables[0])
            } else {
                tables
                    .iter()
                    .map(|t| format!("# {}: {}\n{}", t.name, t.title, render_table_csv(t)))
                    .collect::<Vec<_>>()
                    .join("\n")
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Table 4.1


fn table_4_1(dir: &Reference, zcg_mass: f64) -> CliResult<Table> {
    let csv = dir.load(reference::TABLE_4_1)?;
    let opts = NewtonOptions::default();
    let mut large = builtin_vehicle("miniature-glider")?;
    let mut small = builtin_vehicle("miniature-glider-small-wings")?;
    large.name = "large".into();
    small.name = "small".into();

    let study = table_4_1::compare(&large, &small, &reference::glide_rows(&csv)?, zcg_mass, &opts).map_err(|e| CliError::failed(e.to_string()))?;
    let (cd0_large, cd0_small) = (study.cd0_large, study.cd0_small);

    let mut b = TableBuilder::new("table-4.1", "steady glides in the sagittal plane (Table 4.1), eqs (4.7)–(4.9)");
    b.id("wings", "wings").id_si("z_cg_m", "z_cg cm", 1e-2).id_si("r_p1_m", "r_p1 cm", 1e-2).id_si("m0_kg", "m0 g", 1e-3);
    b.group(format!(
        "A. computed with the built-in vehicles (printed §3.2.2 coefficients), m_w·r_w3 = {zcg_mass} kg × z_cg (eq 4.10)"
    ))
    .col("V_table_m_s", "V table")
    .col("V_m_s", "V comp")
    .diff("dV_m_s", "ΔV m/s")
    .col("alpha_table_deg", "α table")
    .col("alpha_deg", "α comp")
    .diff("dalpha_deg", "Δα deg")
    .col("theta_g_table_deg", "θg table")
    .col("theta_g_deg", "θg comp")
    .diff("dtheta_g_deg", "Δθg deg");
    b.group("B. the table's own states read through the force balance (4.7)–(4.8) and the pitch balance (4.9)")
        .col("CD_implied", "C_D impl")
        .col("CD0_implied", "C_D0 impl")
        .col("CD0_printed", "C_D0 §3.2.2")
        .diff("dCD0", "ΔC_D0")
        .col("CL_implied", "C_L impl")
        .col("CL_law", "C_L0+C_Lα·α")
        .diff("dCL", "ΔC_L")
        .col("mw_rw3_implied_kg_m", "m_w·r_w3 impl kg·m")
        .col("mass_implied_kg", "m = m_w·r_w3/z_cg kg")
        .col("note", "note");
    b.group(format!(
        "C. computed with C_D0 replaced by the mean the force balance implies ({cd0_large:.5} large, {cd0_small:.5} small), m_w·r_w3 as in A"
    ))
    .col("V_cd0fit_m_s", "V comp")
    .diff("dV_cd0fit_m_s", "ΔV m/s")
    .col("alpha_cd0fit_deg", "α comp")
    .diff("dalpha_cd0fit_deg", "Δα deg")
    .col("theta_g_cd0fit_deg", "θg comp")
    .diff("dtheta_g_cd0fit_deg", "Δθg deg");
    let mut t = b.finish();
    t.notes.push(format!(
        "z_cg → m_w·r_w3 with m = {zcg_mass} kg (Table 4.3: the glider's weight; eq 4.10's mass is illegible). Table 4.1 does not follow from the printed coefficients: see docs/discrepancies.md."
    ));
    t.notes.push(format!(
        "Rows flagged 'typo?': α contradicts the row's own force balance (implied C_L off the printed law by > {}× the rounding of V).",
        table_4_1::CL_TYPO_FACTOR
    ));

    t.failures = study.failures;
    for row in &study.rows {
        let (r, rd) = (&row.table, &row.reading);
        // the id columns through SI and back, as every computed value is
        let mut cells = vec![text(r.wings.as_str()), num(r.z_cg_cm * 1e-2 * 1e2, 1), num(r.r_p1_cm * 1e-2 * 1e2, 1), num(r.m0_g * 1e-3 * 1e3, 0)];
        let glide = |g: Option<table_4_1::ComputedGlide>| -> [Cell; 6] {
            match g {
                Some(g) => [
                    num(g.speed_m_s, 4),
                    num(g.dspeed_m_s, 4),
                    num(g.alpha_deg, 4),
                    num(g.dalpha_deg, 4),
                    num(g.theta_g_deg, 4),
                    num(g.dtheta_g_deg, 4),
                ],
                None => std::array::from_fn(|_| num(f64::NAN, 4)),
            }
        };
        let a = glide(row.printed_coefficients);
        let c = glide(row.fitted_cd0);
        let (alpha, tg) = (r.alpha_deg * DEG, r.theta_g_deg * DEG);
        cells.extend([num(r.v_m_s, 4), a[0].clone(), a[1].clone(), num(alpha / DEG, 4), a[2].clone(), a[3].clone(), num(tg / DEG, 4), a[4].clone(), a[5].clone()]);
        cells.extend([
            num(rd.forces.drag, 4),
            num(rd.cd0, 4),
            num(row.cd0_printed, 5),
            num(rd.cd0 - row.cd0_printed, 4),
            num(rd.forces.lift, 4),
            num(rd.lift_law, 4),
            num(rd.forces.lift - rd.lift_law, 4),
            num(rd.mw_rw3, 5),
            num(rd.mw_rw3 / (r.z_cg_cm * 1e-2), 3),
            text(if row.flagged { "typo? α inconsistent with its C_L" } else { "" }),
        ]);
        cells.extend(c);
        t.push(cells, row.flagged);
    }
    // What the table implies: C_D0 with the pitch balance's free constants (the mass M of
    // eq 4.10 and C_MP^α), one wing set at a time.
    for (wings, name) in [("large", "miniature-glider"), ("small", "miniature-glider-small-wings")] {
        let v = builtin_vehicle(name)?;
        match identification(&csv, &v, name, &["CD0", "zcg_mass", "CMP_alpha"], Some(("wings", wings)), Some(zcg_mass)) {
            Ok(s) => t.identification.push(s),
            Err(e) => t.failures.push(e.to_string()),
        }
    }
    Ok(t)
}

// ---------------------------------------------------------------------------------------
// Table 4.2

fn table_4_2(dir: &Reference, law: Law) -> CliResult<(Table, table_4_2::Reproduction)> {
    let csv = dir.load(reference::TABLE_4_2)?;
    let base = builtin_vehicle("miniature-glider")?;
    let law = table_4_2::Law::from(law);

    let mut b = TableBuilder::new("table-4.2", "steady glides of the scaled large-wing glider (Table 4.2, §4.3)");
    b.id("scale", "scale");
    b.group(format!("A. computed: {}; 1:1 = built-in miniature-glider, m0 = 30 g, r_p1 = 5 mm", law.describe()))
        .col("mass_table_kg", "mass table")
        .col("mass_kg", "mass comp")
        .col("m0_table_kg", "m0 table")
        .col("m0_kg", "m0 comp")
        .col("V_h_table_m_s", "V_h table")
        .col("V_h_m_s", "V_h comp")
        .diff("dV_h_m_s", "ΔV_h")
        .col("V_v_table_m_s", "V_v table")
        .col("V_v_m_s", "V_v comp")
        .diff("dV_v_m_s", "ΔV_v")
        .col("cost_index_table_per_kg", "index table")
        .col("cost_index_per_kg", "V_h/(V_v·m0)")
        .diff("dcost_index_per_kg", "Δ")
        .col("cost_index_as_printed_per_kg", "V/(V_v·m0)")
        .diff("dcost_index_as_printed_per_kg", "Δ")
        .col("glide_ratio_table", "GR table")
        .col("glide_ratio", "GR comp")
        .diff("dglide_ratio", "ΔGR")
        .col("alpha_deg", "α comp deg");
    b.group("B. the table's own columns: the index formula, and the force balance (4.7)–(4.8) at γ = −asin(1/(index·m0)) with the 1:1 coefficients and S = 0.012 m²")
        .col("index_from_own_Vh_Vv", "V_h/(V_v·m0) own")
        .col("index_as_printed_from_own", "V/(V_v·m0) own")
        .col("glide_ratio_from_own", "V_h/V_v own")
        .col("gamma_from_index_deg", "γ deg")
        .col("alpha_force_balance_deg", "α deg")
        .col("V_h_force_balance_m_s", "V_h")
        .diff("dV_h_force_balance_m_s", "ΔV_h")
        .col("V_v_force_balance_m_s", "V_v")
        .diff("dV_v_force_balance_m_s", "ΔV_v")
        .col("mw_rw3_needed_kg_m", "m_w·r_w3 for (4.9)")
        .col("mw_rw3_law_kg_m", "m_w·r_w3 law");
    let mut t = b.finish();
    let study = table_4_2::compare(&base, &reference::scaling_rows(&csv)?, law, &NewtonOptions::default()).map_err(|e| match e {
        table_4_2::Table42Error::NonPositiveScale { line, scale } => CliError::bad(format!("{}:{line}: scale must be positive (got {scale})", csv.origin)),
        e => CliError::failed(e.to_string()),
    })?;
    t.notes = study.notes.clone();
    t.failures = study.failures.clone();
    for row in &study.rows {
        let r = &row.table;
        let mut cells = vec![num(r.scale, 2)];
        match &row.computed {
            Some(c) => cells.extend([
                num(r.mass_kg, 2),
                num(c.mass_kg, 3),
                num(r.m0_kg, 4),
                num(c.m0_kg, 5),
                num(r.v_h_m_s, 3),
                num(c.horizontal_speed_m_s, 4),
                num(c.dhorizontal_speed_m_s, 4),
                num(r.v_v_m_s, 3),
                num(c.vertical_speed_m_s, 4),
                num(c.dvertical_speed_m_s, 4),
                num(r.cost_index_per_kg, 2),
                num(c.cost_index_per_kg, 2),
                num(c.dcost_index_per_kg, 2),
                num(c.cost_index_as_printed_per_kg, 2),
                num(c.dcost_index_as_printed_per_kg, 2),
                num(r.glide_ratio, 2),
                num(c.glide_ratio, 3),
                num(c.dglide_ratio, 3),
                num(c.alpha_deg, 3),
            ]),
            None => {
                cells.extend([num(r.mass_kg, 2), num(f64::NAN, 3), num(r.m0_kg, 4)]);
                cells.extend((0..16).map(|_| num(f64::NAN, 3)));
            }
        }
        // B: the table's own columns
        let o = &row.own;
        cells.extend([num(o.index_from_own_vh_vv, 2), num(o.index_as_printed_from_own, 2), num(o.glide_ratio_from_own, 3), num(o.gamma_from_index_deg, 3)]);
        match &o.force_balance {
            Some(fb) => cells.extend([
                num(fb.alpha_deg, 3),
                num(fb.horizontal_speed_m_s, 4),
                num(fb.dhorizontal_speed_m_s, 4),
                num(fb.vertical_speed_m_s, 4),
                num(fb.dvertical_speed_m_s, 4),
                num(fb.mw_rw3_needed_kg_m, 5),
                num(fb.mw_rw3_law_kg_m, 5),
            ]),
            None => cells.extend((0..7).map(|_| num(f64::NAN, 4))),
        }
        t.push(cells, false);
    }
    Ok((t, study))
}

// ---------------------------------------------------------------------------------------
// Table 5.2

fn table_5_2(dir: &Reference) -> CliResult<Table> {
    let csv = dir.load(reference::TABLE_5_2)?;
    let opts = NewtonOptions::default();
    let v = builtin_vehicle("miniature-glider")?;
    let mut b = TableBuilder::new("table-5.2", "steady spirals of the miniature glider (Table 5.2), eqs (5.7)–(5.8)");
    b.id_si("m0_kg", "m0 g", 1e-3).id_si("r_p1_m", "r_p1 cm", 1e-2).id("delta_deg", "δ deg");
    b.group("A. states: table, computed (built-in miniature-glider, spiral::solve), difference");
    let states = [
        ("theta_deg", "θ", 2),
        ("phi_deg", "φ", 2),
        ("w3_rad_s", "ω3", 4),
        ("V_m_s", "V", 4),
        ("alpha_deg", "α", 3),
        ("beta_deg", "β", 3),
    ];
    for (k, h, _) in states {
        b.col(&format!("{k}_table"), &format!("{h} table")).col(k, &format!("{h} comp")).diff(&format!("d{k}"), &format!("Δ{h}"));
    }
    b.group("B. vertical speed and radius: table; computed physically (with v2) and as the dissertation computed them (without v2)")
        .col("V_vertical_table_m_s", "V_vert table")
        .col("V_vertical_m_s", "V_vert phys")
        .diff("dV_vertical_m_s", "Δ phys")
        .col("V_vertical_dissertation_m_s", "V_vert diss")
        .diff("dV_vertical_dissertation_m_s", "Δ diss")
        .col("R_table_m", "R table")
        .col("R_m", "R phys")
        .diff("dR_m", "Δ phys")
        .col("R_dissertation_m", "R diss")
        .diff("dR_dissertation_m", "Δ diss")
        .col("start", "start used")
        .col("note", "note");
    b.group("C. local stability (§5.2.3): true linearisation of the 8 states (φ, θ, v, ω), and the recipe (5.24) as printed (not a true Jacobian)")
        .col("stable", "stable (true)")
        .col("max_re_eigenvalue_per_s", "max Re λ 1/s")
        .col("fastest_eigenvalue_per_s", "min Re λ 1/s")
        .col("slowest_time_constant_s", "slowest τ s")
        .col("stable_as_printed", "stable (5.24)")
        .col("max_re_eigenvalue_as_printed_per_s", "max Re λ (5.24)")
        .col("fastest_eigenvalue_as_printed_per_s", "min Re λ (5.24)");
    let mut t = b.finish();
    let study = table_5_2::compare(&v, &reference::spiral_rows(&csv)?, &opts);
    t.notes = study.notes;
    t.failures = study.failures;
    for row in &study.rows {
        // one flat record per row (study::table_5_2::FlatRow), as the Python bindings return it
        let f = row.flat();
        let o = |x: Option<f64>| x.unwrap_or(f64::NAN);
        let mut cells = vec![num(f.m0_kg * 1e3, 0), num(f.r_p1_m * 1e2, 1), num(f.delta_deg, 0)];
        let per_state = [
            (f.theta_deg_table, f.theta_deg, f.dtheta_deg),
            (f.phi_deg_table, f.phi_deg, f.dphi_deg),
            (f.w3_rad_s_table, f.w3_rad_s, f.dw3_rad_s),
            (f.V_m_s_table, f.V_m_s, f.dV_m_s),
            (f.alpha_deg_table, f.alpha_deg, f.dalpha_deg),
            (f.beta_deg_table, f.beta_deg, f.dbeta_deg),
        ];
        for ((_, _, d), (table, computed, diff)) in states.iter().zip(per_state) {
            cells.extend([num(table, *d), num(o(computed), *d + 1), num(o(diff), *d + 1)]);
        }
        cells.extend([
            num(f.V_vertical_table_m_s, 3),
            num(o(f.V_vertical_m_s), 4),
            num(o(f.dV_vertical_m_s), 4),
            num(o(f.V_vertical_dissertation_m_s), 4),
            num(o(f.dV_vertical_dissertation_m_s), 4),
            num(f.R_table_m, 3),
            num(o(f.R_m), 4),
            num(o(f.dR_m), 4),
            num(o(f.R_dissertation_m), 4),
            num(o(f.dR_dissertation_m), 4),
            text(f.start),
            text(f.note),
        ]);
        let verdict = |stable: Option<bool>| stable.map_or_else(|| text("—"), Cell::Flag);
        cells.extend([verdict(f.stable), num(o(f.max_re_eigenvalue_per_s), 4), num(o(f.fastest_eigenvalue_per_s), 3), num(o(f.slowest_time_constant_s), 1)]);
        cells.extend([verdict(f.stable_as_printed), num(o(f.max_re_eigenvalue_as_printed_per_s), 4), num(o(f.fastest_eigenvalue_as_printed_per_s), 3)]);
        t.push(cells, row.flagged);
    }
    match identification(&csv, &v, "miniature-glider", &["mw_rw3"], None, None) {
        Ok(s) => t.identification.push(s),
        Err(e) => t.failures.push(e.to_string()),
    }
    Ok(t)
}

// ---------------------------------------------------------------------------------------
// Figures 4.1 and 4.2

/// Write Figs 4.1 and 4.2 (SVG) and the data behind them (CSV) into `dir`; return the file
/// names.
pub(crate) fn scaling_figures(dir: &Path, f: &ScalingFigure) -> CliResult<Vec<String>> {
    std::fs::create_dir_all(dir).map_err(|e| CliError::bad(format!("cannot create the plot directory {}: {e}", dir.display())))?;
    crate::render::plot::ensure_font().map_err(CliError::failed)?;
    let table_idx: Vec<(f64, f64)> = f.table.iter().map(|p| (p.scale, p.cost_index_per_kg)).collect();
    let table_vh: Vec<(f64, f64)> = f.table.iter().map(|p| (p.scale, p.horizontal_speed_m_s)).collect();
    let law_label = f.law.curve_label();
    let c = &f.curve;
    let idx_curves = vec![
        (format!("{law_label}: V_h/(V_v·m0), eq 4.14"), c.iter().map(|p| (p.scale, p.cost_index_per_kg)).collect::<Vec<_>>()),
        (format!("{law_label}: V/(V_v·m0)"), c.iter().map(|p| (p.scale, p.cost_index_as_printed_per_kg)).collect()),
    ];
    let vh_curves = vec![(law_label.to_string(), c.iter().map(|p| (p.scale, p.horizontal_speed_m_s)).collect::<Vec<_>>())];
    let svg = chart_svg(
        "Fig. 4.1: cost performance index against scale",
        "cost performance index (1/kg)",
        true,
        &table_idx,
        &idx_curves,
    )?;
    let f1 = "fig_4_1_cost_index";
    write_atomic(&dir.join(format!("{f1}.svg")), svg.as_bytes())?;
    let svg = chart_svg("Fig. 4.2: horizontal speed against scale", "horizontal speed V_h (m/s)", false, &table_vh, &vh_curves)?;
    let f2 = "fig_4_2_horizontal_speed";
    write_atomic(&dir.join(format!("{f2}.svg")), svg.as_bytes())?;
    // the data: the table's points, then the computed curve
    let mut csv1 = String::from("source,scale,cost_index_per_kg,cost_index_V_over_Vv_m0_per_kg\n");
    let mut csv2 = String::from("source,scale,V_h_m_s\n");
    for p in &f.table {
        csv1 += &format!("table-4.2,{:?},{:?},\n", p.scale, p.cost_index_per_kg);
        csv2 += &format!("table-4.2,{:?},{:?}\n", p.scale, p.horizontal_speed_m_s);
    }
    for p in c {
        csv1 += &format!("computed,{:?},{:?},{:?}\n", p.scale, p.cost_index_per_kg, p.cost_index_as_printed_per_kg);
        csv2 += &format!("computed,{:?},{:?}\n", p.scale, p.horizontal_speed_m_s);
    }
    write_atomic(&dir.join(format!("{f1}.csv")), csv1.as_bytes())?;
    write_atomic(&dir.join(format!("{f2}.csv")), csv2.as_bytes())?;
    Ok([f1, f2].iter().flat_map(|f| [format!("{f}.svg"), format!("{f}.csv")]).collect())
}

fn chart_svg(title: &str, y_label: &str, log_y: bool, points: &[(f64, f64)], curves: &[(String, Vec<(f64, f64)>)]) -> CliResult<String> {
    // single column, 0.7 of its width high, in the figure style (render::style)
    let st = crate::render::lines::style();
    let size = (st.width_u(), st.uu(0.7 * st.width_pt()));
    crate::render::canvas::svg_string(size, crate::render::style::UNITS_PER_PT, |root| draw_chart(root, &st, title, y_label, log_y, points, curves)).map_err(|e| CliError::failed(format!("cannot draw {title}: {e}")))
}

/// A tick label: six decimals at most, no trailing zeros.
fn tidy(v: f64) -> String {
    format!("{}", (v * 1e6).round() / 1e6)
}

/// One figure: the dissertation's points and the computed curves against the scale (log x).
fn draw_chart<DB: plotters::prelude::DrawingBackend>(
    root: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    st: &crate::render::style::Style,
    title: &str,
    y_label: &str,
    log_y: bool,
    points: &[(f64, f64)],
    curves: &[(String, Vec<(f64, f64)>)],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    use crate::render::style::Text as Role;
    use plotters::prelude::*;
    let (key, line, dot) = (st.u(10.0), st.line(), st.u(2.5));
    const BLUE: RGBColor = RGBColor(0, 114, 178);
    const VERMILION: RGBColor = RGBColor(213, 94, 0);
    const GREEN: RGBColor = RGBColor(0, 158, 115);
    let colours = [BLUE, GREEN];
    let all_y = points.iter().map(|p| p.1).chain(curves.iter().flat_map(|c| c.1.iter().map(|p| p.1))).filter(|y| y.is_finite() && (!log_y || *y > 0.0));
    let (mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY);
    for y in all_y {
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !(y0 < y1) {
        return Err("nothing to plot".into());
    }
    let e = |x: &dyn std::fmt::Display| x.to_string();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let x_range = (0.2f64..10.0f64).log_scale().with_key_points(vec![0.25, 0.5, 1.0, 2.0, 4.0, 8.0]);
    let mut builder = ChartBuilder::on(root);
    builder.caption(title, st.font(Role::Title)).margin(st.u(6.0)).margin_right(st.u(10.0)).x_label_area_size(st.u(22.0)).y_label_area_size(st.u(36.0));
    // The two y axes (log, linear) are different coordinate types: one body for both.
    macro_rules! body {
        ($chart:expr) => {{
            let chart = $chart;
            chart
                .configure_mesh()
                .x_desc("scale (length ratio to the 1:1 model, log axis)")
                .y_desc(y_label)
                .label_style(st.font(Role::Tick))
                .axis_desc_style(st.font(Role::Axis))
                .x_label_formatter(&|x| tidy(*x))
                .y_label_formatter(&|y| tidy(*y))
                .light_line_style(WHITE)
                .set_all_tick_mark_size(st.u(2.0))
                .axis_style(BLACK.mix(0.7).stroke_width(st.axis_line()))
                .bold_line_style(BLACK.mix(0.12).stroke_width(st.uu(0.4)))
                .draw()
                .map_err(|x| e(&x))?;
            for (i, (label, pts)) in curves.iter().enumerate() {
                let col = colours[i % colours.len()];
                let pts: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.1.is_finite()).collect();
                if i == 0 {
                    chart.draw_series(LineSeries::new(pts, col.stroke_width(st.line()))).map_err(|x| e(&x))?
                } else {
                    chart.draw_series(DashedLineSeries::new(pts, st.uu(3.0), st.uu(1.8), col.stroke_width(st.line()))).map_err(|x| e(&x))?
                }
                .label(label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + key, y)], col.stroke_width(line)));
            }
            chart
                .draw_series(points.iter().filter(|p| p.1.is_finite()).map(|&p| Circle::new(p, dot, VERMILION.filled())))
                .map_err(|x| e(&x))?
                .label("dissertation (Table 4.2)")
                .legend(move |(x, y)| Circle::new((x + key / 2, y), dot, VERMILION.filled()));
            chart
                .configure_series_labels()
                .position(if log_y { SeriesLabelPosition::UpperRight } else { SeriesLabelPosition::UpperLeft })
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK.mix(0.3))
                .label_font(st.font(Role::Tick))
                .draw()
                .map_err(|x| e(&x))?;
        }};
    }
    if log_y {
        let pad = (y1 / y0).powf(0.05);
        let (lo, hi) = (y0 / pad, y1 * pad);
        // 1-2-5 ticks of the log axis inside the range
        let ticks: Vec<f64> = (-3..6)
            .flat_map(|p| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(p)))
            .filter(|v| *v >= lo && *v <= hi)
            .collect();
        let mut chart = builder.build_cartesian_2d(x_range, (lo..hi).log_scale().with_key_points(ticks)).map_err(|x| e(&x))?;
        body!(&mut chart);
    } else {
        let pad = 0.06 * (y1 - y0);
        let mut chart = builder.build_cartesian_2d(x_range, (y0 - pad).min(0.0)..(y1 + pad)).map_err(|x| e(&x))?;
        body!(&mut chart);
    }
    Ok(())
}
