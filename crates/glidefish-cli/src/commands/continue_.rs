//! `glidefish continue spiral|glide`: a branch of steady motions traced in one parameter by
//! pseudo-arclength continuation (the library's [`glidefish::continuation`]), with its
//! stability and special points, as a table, CSV or JSON, and as a bifurcation diagram.

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use glidefish::identify::parameter::Parameter as Coefficient;
use glidefish::units::{parse_quantity, Dimension};
use glidefish::vehicle::Control;
use glidefish::Vehicle;

use super::args::quantity;
use super::steady::check_range;
use crate::error::{CliError, CliResult};
use crate::render::record::Format;

#[derive(Debug, Subcommand)]
pub enum ContinueCmd {
    /// Continue steady spirals (5.7)–(5.8) in one parameter: the tail angle, m0, r_p1 or a
    /// vehicle coefficient.
    Spiral(ContinueArgs),
    /// Continue steady glides (4.7)–(4.9) in one parameter: m0, r_p1 or a vehicle
    /// coefficient (the glide is sagittal: no tail angle).
    Glide(ContinueArgs),
}

/// Trace a branch of steady motions through folds, with the stability of every point and
/// its special points (LP fold, H Hopf point, BP branch point, ZC real eigenvalue crossing).
///
/// Exit status: 0 when the branch was traced to the end of the interval (or closed on
/// itself), 1 when it stopped early (the rows traced so far are still written, the message
/// says where and why), 2 for bad input.
#[derive(Debug, Args)]
pub struct ContinueArgs {
    /// What to vary and over which interval: NAME=FROM..TO with units, e.g. tail=5deg..60deg,
    /// m0=5g..40g, rp1=0.1cm..0.9cm, or a vehicle coefficient (the names of `identify`, e.g.
    /// KL_alpha=2kg/m/rad..4kg/m/rad, mw_rw3=...). The branch starts at FROM.
    #[arg(long, allow_hyphen_values = true)]
    pub vary: String,
    /// Built-in vehicle name or vehicle file.
    #[arg(long, default_value = "miniature-glider")]
    pub vehicle: String,
    /// Excess mass while it is not varied [default: 15g].
    #[arg(long, allow_hyphen_values = true)]
    pub m0: Option<String>,
    /// Movable-mass position while it is not varied [default: 0.3cm].
    #[arg(long, allow_hyphen_values = true)]
    pub rp1: Option<String>,
    /// Tail angle of a spiral while it is not varied [default: 45deg].
    #[arg(long, allow_hyphen_values = true)]
    pub tail: Option<String>,
    /// Output format on standard output, or of --out when its extension does not say
    /// (.csv, .json).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Write the branch to this file instead of standard output (.csv or .json; `-`:
    /// standard output).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Draw the bifurcation diagram (.svg or .png): the --y quantities against the
    /// parameter, stable parts solid, unstable dashed, special points marked.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// The quantities of the diagram, comma-separated, one panel each: theta, phi, w3, V,
    /// alpha, beta (a glide: theta, V, alpha) [default: theta,phi,V; a glide: theta,V].
    #[arg(long)]
    pub y: Option<String>,
    /// Most points of the branch (2 to 1000000).
    #[arg(long, default_value_t = 20_000)]
    pub max_points: usize,
    /// Largest arclength step, in the scaled variables (the unknowns in SI, the parameter
    /// as a fraction of the interval), from 1e-6 to 1 [default: 0.05].
    #[arg(long, allow_hyphen_values = true)]
    pub step: Option<String>,
}

/// Which motion is continued.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    Spiral,
    Glide,
}

impl Motion {
    fn name(self) -> &'static str {
        match self {
            Motion::Spiral => "spiral",
            Motion::Glide => "glide",
        }
    }
    /// The plottable quantities: (name, column key, label, factor from SI).
    fn quantities(self) -> &'static [Quantity] {
        match self {
            Motion::Spiral => &SPIRAL_QUANTITIES,
            Motion::Glide => &GLIDE_QUANTITIES,
        }
    }
    fn default_y(self) -> &'static str {
        match self {
            Motion::Spiral => "theta,phi,V",
            Motion::Glide => "theta,V",
        }
    }
}

/// A quantity of a branch point: its `--y` name, its index in the family's unknowns, its
/// column key and the factor from SI to the column's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity {
    pub name: &'static str,
    pub index: usize,
    pub key: &'static str,
    pub factor: f64,
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// The spiral's unknowns x = (θ, φ, ω3, V, α, β).
const SPIRAL_QUANTITIES: [Quantity; 6] = [
    Quantity { name: "theta", index: 0, key: "theta_deg", factor: DEG },
    Quantity { name: "phi", index: 1, key: "phi_deg", factor: DEG },
    Quantity { name: "w3", index: 2, key: "w3_rad_s", factor: 1.0 },
    Quantity { name: "V", index: 3, key: "V_m_s", factor: 1.0 },
    Quantity { name: "alpha", index: 4, key: "alpha_deg", factor: DEG },
    Quantity { name: "beta", index: 5, key: "beta_deg", factor: DEG },
];

/// The glide's unknowns x = (θ, V, α).
const GLIDE_QUANTITIES: [Quantity; 3] = [
    Quantity { name: "theta", index: 0, key: "theta_deg", factor: DEG },
    Quantity { name: "V", index: 1, key: "V_m_s", factor: 1.0 },
    Quantity { name: "alpha", index: 2, key: "alpha_deg", factor: DEG },
];

/// What `--vary` names.
#[derive(Debug, Clone, PartialEq)]
pub enum Varied {
    Control(Control),
    Coefficient(Coefficient),
}

impl Varied {
    /// The column name's stem and the unit shown, with the factor from SI to it.
    pub fn display(&self) -> (String, &'static str, f64) {
        match self {
            Varied::Control(c) => {
                let (unit, f) = c.display_unit();
                (c.name().to_string(), unit, f)
            }
            Varied::Coefficient(p) => (p.name.clone(), p.unit(), 1.0),
        }
    }
}

/// A parsed `--vary NAME=FROM..TO`: what, and the interval's ends (SI), the branch starting
/// at `from`.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    pub what: Varied,
    pub from: f64,
    pub to: f64,
}

/// The control names `--vary` accepts, with their aliases.
const CONTROL_NAMES: [(&str, Control); 6] =
    [("tail", Control::Tail), ("delta", Control::Tail), ("m0", Control::M0), ("rp1", Control::RP1), ("r_p1", Control::RP1), ("rp_1", Control::RP1)];

fn control_dimension(c: Control) -> Dimension {
    match c {
        Control::M0 => Dimension::MASS,
        Control::RP1 => Dimension::LENGTH,
        Control::Tail => Dimension::ANGLE,
    }
}

fn allowed_names(motion: Motion) -> String {
    let controls = match motion {
        Motion::Spiral => "tail, m0, rp1",
        Motion::Glide => "m0, rp1",
    };
    format!("{controls}, or a vehicle coefficient: {}", Coefficient::names().into_iter().filter(|n| *n != "zcg_mass").collect::<Vec<_>>().join(", "))
}

/// Read `--vary NAME=FROM..TO` for `motion` on `vehicle`: a control (inside the vehicle's
/// actuator range) or a vehicle coefficient, the ends with units, and distinct.
pub fn parse_vary(text: &str, motion: Motion, vehicle: &Vehicle) -> CliResult<Vary> {
    let shape = || CliError::bad(format!("--vary: \"{text}\" is not NAME=FROM..TO (e.g. tail=5deg..60deg)"));
    let (name, range) = text.split_once('=').ok_or_else(shape)?;
    let (a, b) = range.split_once("..").ok_or_else(shape)?;
    let name = name.trim();
    let what = match CONTROL_NAMES.iter().find(|(n, _)| *n == name) {
        Some((_, Control::Tail)) if motion == Motion::Glide => {
            return Err(CliError::bad(format!("--vary {name}: a glide is sagittal and has no tail angle; vary {}", allowed_names(Motion::Glide))))
        }
        Some((_, c)) => Varied::Control(*c),
        None if name == "zcg_mass" => return Err(CliError::bad(format!("--vary zcg_mass: not a vehicle coefficient (it belongs to identify's observations); vary {}", allowed_names(motion)))),
        None => match Coefficient::parse(name, vehicle) {
            Ok(p) => Varied::Coefficient(p),
            Err(glidefish::identify::IdentifyError::UnknownParameter { reason, .. }) if reason.starts_with("allowed:") => {
                return Err(CliError::bad(format!("--vary: unknown name \"{name}\"; vary {}", allowed_names(motion))))
            }
            Err(e) => return Err(CliError::bad(format!("--vary {name}: {e}"))),
        },
    };
    let dim = match &what {
        Varied::Control(c) => control_dimension(*c),
        Varied::Coefficient(p) => p.dimension,
    };
    let end = |t: &str| parse_quantity(t, dim).map_err(|e| CliError::bad(format!("--vary {name}: {e}")));
    let (from, to) = (end(a)?, end(b)?);
    if from == to {
        return Err(CliError::bad(format!("--vary {name}: the interval {}..{} is empty; give two different ends", a.trim(), b.trim())));
    }
    if let Varied::Control(c) = what {
        for v in [from, to] {
            vehicle.check_control(c, v).map_err(|e| CliError::bad(format!("--vary {name}: {e}")))?;
        }
    }
    Ok(Vary { what, from, to })
}

/// The controls held fixed: `--m0`, `--rp1`, `--tail` or their defaults (15 g, 0.3 cm,
/// 45°; a glide's tail is 0), each inside the vehicle's actuator range. The varied control
/// may not be given as well; it is set from `--vary` by the continuation.
pub fn fixed_controls(a: &ContinueArgs, motion: Motion, varied: &Varied, vehicle: &Vehicle) -> CliResult<glidefish::dynamics::Controls> {
    let given = |o: &Option<String>, flag: &str, c: Control| -> CliResult<Option<String>> {
        if o.is_some() && *varied == Varied::Control(c) {
            return Err(CliError::bad(format!("{flag}: {} is varied (--vary {}); give only its interval", c.name(), a.vary.trim())));
        }
        Ok(o.clone())
    };
    let m0 = given(&a.m0, "--m0", Control::M0)?;
    let rp1 = given(&a.rp1, "--rp1", Control::RP1)?;
    let tail = given(&a.tail, "--tail", Control::Tail)?;
    if motion == Motion::Glide && tail.is_some() {
        return Err(CliError::bad("--tail: a glide is sagittal and has no tail angle; drop --tail"));
    }
    let read = |o: Option<String>, flag: &str, default: &str, c: Control| -> CliResult<f64> {
        let v = match &o {
            Some(t) => quantity(flag, t, control_dimension(c))?,
            None => parse_quantity(default, control_dimension(c)).expect("the defaults are well formed"),
        };
        if *varied != Varied::Control(c) {
            check_range(vehicle, c.name(), v).map_err(|e| match o {
                Some(_) => CliError::bad(format!("{flag}: {e}")),
                None => CliError::bad(format!("{flag} (default {default}): {e}; give {flag}")),
            })?;
        }
        Ok(v)
    };
    let m0 = read(m0, "--m0", "15g", Control::M0)?;
    let rp1 = read(rp1, "--rp1", "0.3cm", Control::RP1)?;
    let tail = match motion {
        Motion::Spiral => read(tail, "--tail", "45deg", Control::Tail)?,
        Motion::Glide => 0.0,
    };
    Ok(glidefish::dynamics::Controls::new(m0, rp1, tail))
}

/// The `--y` quantities for `motion`, in order, each once.
pub fn parse_y(text: Option<&str>, motion: Motion) -> CliResult<Vec<Quantity>> {
    let text = text.unwrap_or(motion.default_y());
    let all = motion.quantities();
    let names = || all.iter().map(|q| q.name).collect::<Vec<_>>().join(", ");
    let mut out: Vec<Quantity> = Vec::new();
    for part in text.split(',').map(str::trim) {
        let q = all
            .iter()
            .find(|q| q.name == part || q.key == part)
            .ok_or_else(|| CliError::bad(format!("--y: \"{part}\" is not a quantity of a {}; choose from {}", motion.name(), names())))?;
        if !out.contains(q) {
            out.push(*q);
        }
    }
    Ok(out)
}

/// Where the branch goes and in which format.
#[derive(Debug, Clone, PartialEq)]
pub struct Destination {
    pub format: Format,
    /// `None`: standard output.
    pub file: Option<PathBuf>,
}

/// `--out` and `--format`: a file's format from its extension (.csv, .json; a stream or `-`
/// takes `--format`); an explicit `--format` that contradicts the extension is bad input.
pub fn destination(out: Option<&Path>, format: Option<Format>) -> CliResult<Destination> {
    let Some(path) = out else { return Ok(Destination { format: format.unwrap_or_default(), file: None }) };
    let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    let by_ext = match ext.as_deref() {
        Some("csv") => Some(Format::Csv),
        Some("json") => Some(Format::Json),
        _ if crate::render::output::is_stream(path) => None,
        _ => {
            return Err(CliError::bad(format!(
                "--out {}: unknown output extension {}; accepted: .csv, .json (or `-` for standard output)",
                path.display(),
                ext.map_or("(none)".to_string(), |e| format!("\".{e}\""))
            )))
        }
    };
    let format = match (by_ext, format) {
        (Some(e), Some(f)) if e != f => {
            return Err(CliError::bad(format!("--format {} contradicts --out {} (its extension says {})", format_name(f), path.display(), format_name(e))))
        }
        (Some(e), _) => e,
        (None, f) => f.unwrap_or_default(),
    };
    let file = (!crate::render::output::is_stdout(path)).then(|| path.to_path_buf());
    Ok(Destination { format, file })
}

fn format_name(f: Format) -> &'static str {
    match f {
        Format::Table => "table",
        Format::Json => "json",
        Format::Csv => "csv",
    }
}

/// `--step`: a positive number from 1e-6 to 1.
pub fn parse_step(text: Option<&str>) -> CliResult<Option<f64>> {
    let Some(t) = text else { return Ok(None) };
    match t.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && (1e-6..=1.0).contains(&v) => Ok(Some(v)),
        _ => Err(CliError::bad(format!("--step: \"{t}\" is not a number from 1e-6 to 1 (the largest arclength step, scaled)"))),
    }
}

/// `--max-points`: 2 to 1,000,000.
pub fn check_max_points(n: usize) -> CliResult<usize> {
    if (2..=1_000_000).contains(&n) {
        Ok(n)
    } else {
        Err(CliError::bad(format!("--max-points: {n} is outside the allowed range 2 to 1000000")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glider() -> Vehicle {
        glidefish::vehicle::builtin::load("miniature-glider").unwrap()
    }

    fn bad(r: CliResult<impl std::fmt::Debug>) -> String {
        match r {
            Err(e) => {
                assert_eq!(e.exit_code(), 2, "{e}");
                e.to_string()
            }
            Ok(v) => panic!("accepted: {v:?}"),
        }
    }

    #[test]
    fn vary_controls_and_coefficients() {
        let v = glider();
        let t = parse_vary("tail=5deg..60deg", Motion::Spiral, &v).unwrap();
        assert_eq!(t.what, Varied::Control(Control::Tail));
        assert!((t.from - 5f64.to_radians()).abs() < 1e-15 && (t.to - 60f64.to_radians()).abs() < 1e-15);
        let m = parse_vary(" m0 = 40g..5g ", Motion::Glide, &v).unwrap();
        assert_eq!(m.what, Varied::Control(Control::M0));
        assert!((m.from - 0.04).abs() < 1e-15 && (m.to - 0.005).abs() < 1e-15);
        assert_eq!(parse_vary("r_p1=0.1cm..0.5cm", Motion::Spiral, &v).unwrap().what, Varied::Control(Control::RP1));
        let k = parse_vary("mw_rw3=1e-4kg*m..2e-4kg*m", Motion::Spiral, &v).unwrap();
        assert!(matches!(&k.what, Varied::Coefficient(p) if p.name == "mw_rw3"));
        assert_eq!(k.what.display(), ("mw_rw3".to_string(), "kg*m", 1.0));
        assert_eq!(t.what.display(), ("tail".to_string(), "deg", DEG));
    }

    #[test]
    fn bad_vary_names_the_field_value_and_what_is_allowed() {
        let v = glider();
        let e = bad(parse_vary("tail 5deg..60deg", Motion::Spiral, &v));
        assert!(e.contains("NAME=FROM..TO") && e.contains("tail 5deg..60deg"), "{e}");
        let e = bad(parse_vary("tail=5deg", Motion::Spiral, &v));
        assert!(e.contains("NAME=FROM..TO"), "{e}");
        let e = bad(parse_vary("wings=1..2", Motion::Spiral, &v));
        assert!(e.contains("\"wings\"") && e.contains("tail, m0, rp1") && e.contains("KL_alpha"), "{e}");
        let e = bad(parse_vary("tail=5..60deg", Motion::Spiral, &v));
        assert!(e.contains("--vary tail") && e.contains("\"5\""), "{e}");
        let e = bad(parse_vary("tail=5g..60deg", Motion::Spiral, &v));
        assert!(e.contains("--vary tail") && e.contains("5g"), "{e}");
        let e = bad(parse_vary("tail=30deg..30deg", Motion::Spiral, &v));
        assert!(e.contains("empty"), "{e}");
        let e = bad(parse_vary("tail=5deg..120deg", Motion::Spiral, &v));
        assert!(e.contains("--vary tail") && e.contains("120"), "{e}");
        let e = bad(parse_vary("tail=5deg..60deg", Motion::Glide, &v));
        assert!(e.contains("no tail angle") && e.contains("m0, rp1"), "{e}");
        let e = bad(parse_vary("zcg_mass=1g..2g", Motion::Spiral, &v));
        assert!(e.contains("zcg_mass"), "{e}");
        let e = bad(parse_vary("m0=10g..nang", Motion::Spiral, &v));
        assert!(e.contains("--vary m0"), "{e}");
    }

    fn args(vary: &str) -> ContinueArgs {
        ContinueArgs {
            vary: vary.into(),
            vehicle: "miniature-glider".into(),
            m0: None,
            rp1: None,
            tail: None,
            format: None,
            out: None,
            plot: None,
            y: None,
            max_points: 20_000,
            step: None,
        }
    }

    #[test]
    fn fixed_controls_take_flags_or_defaults() {
        let v = glider();
        let a = args("tail=5deg..60deg");
        let u = fixed_controls(&a, Motion::Spiral, &Varied::Control(Control::Tail), &v).unwrap();
        assert!((u.m0 - 0.015).abs() < 1e-15 && (u.r_p1 - 0.003).abs() < 1e-15 && (u.tail - 45f64.to_radians()).abs() < 1e-15);
        let a = ContinueArgs { m0: Some("20g".into()), ..args("rp1=0.1cm..0.5cm") };
        let u = fixed_controls(&a, Motion::Glide, &Varied::Control(Control::RP1), &v).unwrap();
        assert!((u.m0 - 0.02).abs() < 1e-15 && u.tail == 0.0);
        let a = ContinueArgs { tail: Some("30deg".into()), ..args("tail=5deg..60deg") };
        let e = bad(fixed_controls(&a, Motion::Spiral, &Varied::Control(Control::Tail), &v));
        assert!(e.contains("--tail") && e.contains("varied"), "{e}");
        let a = ContinueArgs { tail: Some("30deg".into()), ..args("m0=5g..40g") };
        let e = bad(fixed_controls(&a, Motion::Glide, &Varied::Control(Control::M0), &v));
        assert!(e.contains("--tail") && e.contains("glide"), "{e}");
        let a = ContinueArgs { m0: Some("15kg".into()), ..args("tail=5deg..60deg") };
        let e = bad(fixed_controls(&a, Motion::Spiral, &Varied::Control(Control::Tail), &v));
        assert!(e.contains("--m0") && e.contains("15"), "{e}");
        let a = ContinueArgs { rp1: Some("0.3".into()), ..args("tail=5deg..60deg") };
        let e = bad(fixed_controls(&a, Motion::Spiral, &Varied::Control(Control::Tail), &v));
        assert!(e.contains("--rp1") && e.contains("\"0.3\""), "{e}");
    }

    #[test]
    fn y_quantities() {
        let y = parse_y(None, Motion::Spiral).unwrap();
        assert_eq!(y.iter().map(|q| q.name).collect::<Vec<_>>(), ["theta", "phi", "V"]);
        let y = parse_y(Some("V, theta_deg,V"), Motion::Glide).unwrap();
        assert_eq!(y.iter().map(|q| (q.name, q.index)).collect::<Vec<_>>(), [("V", 1), ("theta", 0)]);
        let e = bad(parse_y(Some("phi"), Motion::Glide));
        assert!(e.contains("\"phi\"") && e.contains("theta, V, alpha"), "{e}");
        let e = bad(parse_y(Some(""), Motion::Spiral));
        assert!(e.contains("\"\""), "{e}");
    }

    #[test]
    fn destinations() {
        assert_eq!(destination(None, None).unwrap(), Destination { format: Format::Table, file: None });
        assert_eq!(destination(None, Some(Format::Csv)).unwrap().format, Format::Csv);
        let d = destination(Some(Path::new("b.JSON")), None).unwrap();
        assert_eq!(d, Destination { format: Format::Json, file: Some("b.JSON".into()) });
        assert_eq!(destination(Some(Path::new("b.csv")), Some(Format::Csv)).unwrap().format, Format::Csv);
        assert_eq!(destination(Some(Path::new("-")), Some(Format::Json)).unwrap(), Destination { format: Format::Json, file: None });
        let e = bad(destination(Some(Path::new("b.csv")), Some(Format::Json)));
        assert!(e.contains("--format json") && e.contains("b.csv"), "{e}");
        let e = bad(destination(Some(Path::new("b.txt")), None));
        assert!(e.contains("\".txt\"") && e.contains(".csv, .json"), "{e}");
    }

    #[test]
    fn steps_and_point_limits() {
        assert_eq!(parse_step(None).unwrap(), None);
        assert_eq!(parse_step(Some("0.01")).unwrap(), Some(0.01));
        for t in ["0", "-1", "2", "nan", "1e-9", "x"] {
            assert!(bad(parse_step(Some(t))).contains(&format!("\"{t}\"")));
        }
        assert_eq!(check_max_points(500).unwrap(), 500);
        assert!(bad(check_max_points(1)).contains("--max-points: 1"));
        assert!(bad(check_max_points(2_000_000)).contains("2000000"));
    }
}
