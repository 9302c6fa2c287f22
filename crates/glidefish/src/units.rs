//! Quantities with explicit units.
//!
//! Vehicle files and the command line write every dimensional number with its unit
//! (`"3.88 kg"`, `30g`, `0.5cm`, `45deg`, `"-0.1 m*s/rad"`); the library works in SI.
//! [`parse_quantity`] reads such a text for an expected [`Dimension`] and returns the SI value;
//! [`format_si`] writes an SI value back with its unit.
//!
//! A unit is a product of powers of the symbols below, written with `*`, `·`, spaces or `/`,
//! exponents as `^2`, `^-1`, `²`, `⁻¹` or a trailing digit (`m2`), and parentheses
//! (`kg/(m*rad^2)`). A leading `/` or `1/` means "per" (`/rad`, `1/m`).
//!
//! | symbol | meaning | SI factor |
//! |---|---|---|
//! | `kg`, `g`, `mg` | kilogram, gram, milligram | 1, 1e-3, 1e-6 kg |
//! | `m`, `cm`, `mm`, `km` | metre, centimetre, millimetre, kilometre | 1, 1e-2, 1e-3, 1e3 m |
//! | `s`, `ms`, `min`, `h` | second, millisecond, minute, hour | 1, 1e-3, 60, 3600 s |
//! | `rad`, `deg` (`°`) | radian, degree | 1, π/180 rad |
//! | `N` | newton | 1 kg·m/s² |
//! | `Hz`, `kHz` | hertz, kilohertz (a sample rate) | 1, 1e3 1/s |
//! | `J`, `kJ`, `Wh`, `kWh` | joule, kilojoule, watt-hour, kilowatt-hour | 1, 1e3, 3600, 3.6e6 kg·m²/s² |
//! | `W`, `mW` | watt, milliwatt | 1, 1e-3 kg·m²/s³ |
//!
//! Angles are a dimension of their own: `rad/s` is an angular rate, `m/s` a speed, and a
//! coefficient "per radian" must say `1/rad`. So a value is accepted exactly when its unit
//! reduces to the same powers of kg, m, s and rad as the expected dimension; anything else is
//! an error naming what was given and what is allowed. Note that `ms` is a millisecond: a
//! metre-second is `m*s` (or `m s`).
//!
//! ```
//! use glidefish::units::{parse_quantity, Dimension};
//! assert_eq!(parse_quantity("30g", Dimension::MASS).unwrap(), 0.03);
//! assert!((parse_quantity("45deg", Dimension::ANGLE).unwrap() - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
//! assert_eq!(parse_quantity("-2 rad⁻¹", Dimension::PER_RAD).unwrap(), -2.0);
//! assert!(parse_quantity("30", Dimension::MASS).is_err()); // a mass needs its unit
//! ```

use std::f64::consts::PI;
use std::fmt;

pub mod decimal;
pub mod range;
#[cfg(feature = "serde")]
pub mod serial;

/// Powers of the base units kg, m, s, rad.
pub type Signature = [i32; 4];

/// Index of the metre in a [`Signature`].
const METRE: usize = 1;

/// The kind of quantity a number stands for: the powers of kg, m, s and rad its unit must
/// reduce to (its [`Signature`]), with a name, its SI unit and the usual spellings for
/// messages. The quantities of the model are named constants (`Dimension::MASS`,
/// `Dimension::PER_TIME`, `Dimension::ANGLE_SQUARED`, ...); [`Dimension::new`] makes any other.
/// Two dimensions with the same signature read the same units (`MASS` and `MASS_MOMENT`
/// both take `kg`) and differ only in how messages name them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dimension {
    signature: Signature,
    name: &'static str,
    si_unit: &'static str,
    accepted: &'static [&'static str],
}

impl Dimension {
    /// A dimension of these powers of (kg, m, s, rad), named `name` in messages, with its SI
    /// unit and the usual spellings (the first being SI; `si_unit` must read back as
    /// `signature` with factor 1).
    pub const fn new(signature: Signature, name: &'static str, si_unit: &'static str, accepted: &'static [&'static str]) -> Self {
        Dimension { signature, name, si_unit, accepted }
    }

    /// A pure number (drag coefficient C_D0, ...).
    pub const DIMENSIONLESS: Dimension = Dimension::new([0, 0, 0, 0], "dimensionless number", "", &["(no unit)", "1"]);
    /// kg.
    pub const MASS: Dimension = Dimension::new([1, 0, 0, 0], "mass", "kg", &["kg", "g", "mg"]);
    /// m.
    pub const LENGTH: Dimension = Dimension::new([0, 1, 0, 0], "length", "m", &["m", "cm", "mm"]);
    /// s.
    pub const TIME: Dimension = Dimension::new([0, 0, 1, 0], "time", "s", &["s", "ms", "min"]);
    /// rad.
    pub const ANGLE: Dimension = Dimension::new([0, 0, 0, 1], "angle", "rad", &["rad", "deg"]);
    /// m/s.
    pub const SPEED: Dimension = Dimension::new([0, 1, -1, 0], "speed", "m/s", &["m/s", "cm/s", "mm/s"]);
    /// rad/s.
    pub const ANGULAR_RATE: Dimension = Dimension::new([0, 0, -1, 1], "angular rate", "rad/s", &["rad/s", "deg/s"]);
    /// kg/s (pumping rate of the excess mass).
    pub const MASS_RATE: Dimension = Dimension::new([1, 0, -1, 0], "mass rate", "kg/s", &["kg/s", "g/s"]);
    /// m/s² (gravity).
    pub const ACCELERATION: Dimension = Dimension::new([0, 1, -2, 0], "acceleration", "m/s^2", &["m/s^2"]);
    /// kg/m³.
    pub const DENSITY: Dimension = Dimension::new([1, -3, 0, 0], "density", "kg/m^3", &["kg/m^3", "g/cm^3"]);
    /// m² (characteristic area S).
    pub const AREA: Dimension = Dimension::new([0, 2, 0, 0], "area", "m^2", &["m^2", "cm^2"]);
    /// kg·m² (moments of inertia).
    pub const INERTIA: Dimension = Dimension::new([1, 2, 0, 0], "moment of inertia", "kg*m^2", &["kg*m^2", "g*cm^2"]);
    /// kg·m (point mass times its position, m_w·r_w).
    pub const MASS_LENGTH: Dimension = Dimension::new([1, 1, 0, 0], "mass times length", "kg*m", &["kg*m", "g*cm"]);
    /// 1/rad (C_L^α, C_S^β, ...).
    pub const PER_RAD: Dimension = Dimension::new([0, 0, 0, -1], "coefficient per radian", "1/rad", &["1/rad", "rad^-1", "1/deg"]);
    /// 1/rad² (C_D^α, C_D^δ).
    pub const PER_RAD2: Dimension = Dimension::new([0, 0, 0, -2], "coefficient per radian squared", "1/rad^2", &["1/rad^2", "rad^-2"]);
    /// m/rad (dimensionless-form moment slopes C_MP^α, C_MR^β, ...).
    pub const LENGTH_PER_RAD: Dimension = Dimension::new([0, 1, 0, -1], "length per radian", "m/rad", &["m/rad", "cm/rad"]);
    /// m·s/rad (dimensionless-form rotational damping K_q).
    pub const LENGTH_TIME_PER_RAD: Dimension = Dimension::new([0, 1, 1, -1], "length times time per radian", "m*s/rad", &["m*s/rad"]);
    /// kg/m (dimensional force coefficients K_D0, K_L0).
    pub const MASS_PER_LENGTH: Dimension = Dimension::new([1, -1, 0, 0], "mass per length", "kg/m", &["kg/m"]);
    /// kg/(m·rad) (K_Lα, K_Sβ, K_Sδ).
    pub const MASS_PER_LENGTH_PER_RAD: Dimension = Dimension::new([1, -1, 0, -1], "mass per length per radian", "kg/m/rad", &["kg/m/rad"]);
    /// kg/(m·rad²) (K_Dα, K_Dδ).
    pub const MASS_PER_LENGTH_PER_RAD2: Dimension = Dimension::new([1, -1, 0, -2], "mass per length per radian squared", "kg/m/rad^2", &["kg/m/rad^2"]);
    /// kg, as a moment coefficient N·m/(m/s)² (K_M0).
    pub const MASS_MOMENT: Dimension = Dimension::new([1, 0, 0, 0], "moment coefficient (N*m per (m/s)^2)", "kg", &["kg", "N*m*s^2/m^2"]);
    /// kg/rad (K_MPα, K_MRβ, K_MYβ, K_MYδ).
    pub const MASS_PER_RAD: Dimension = Dimension::new([1, 0, 0, -1], "mass per radian", "kg/rad", &["kg/rad"]);
    /// kg·s/rad (dimensional rotational damping K_q).
    pub const MASS_TIME_PER_RAD: Dimension = Dimension::new([1, 0, 1, -1], "mass times time per radian", "kg*s/rad", &["kg*s/rad"]);
    /// 1/m (curvature, torsion).
    pub const PER_LENGTH: Dimension = Dimension::new([0, -1, 0, 0], "curvature (per length)", "1/m", &["1/m", "1/cm"]);
    /// 1/s (integral gains K_i, eigenvalues).
    pub const PER_TIME: Dimension = Dimension::new([0, 0, -1, 0], "rate (per time)", "1/s", &["1/s", "/s"]);
    /// A frequency, such as a sensor's sample rate (Hz; the same powers as [`Self::PER_TIME`],
    /// named for messages).
    pub const FREQUENCY: Dimension = Dimension::new([0, 0, -1, 0], "frequency", "Hz", &["Hz", "kHz", "1/s"]);
    /// rad² (the variance of an angle measurement).
    pub const ANGLE_SQUARED: Dimension = Dimension::new([0, 0, 0, 2], "squared angle", "rad^2", &["rad^2", "deg^2"]);

    // --- energy and power (issue 14: missions, the vehicle's [energy] table) ---
    /// J (battery energy, energy use). `Wh` is 3600 J.
    pub const ENERGY: Dimension = Dimension::new([1, 2, -2, 0], "energy", "J", &["J", "kJ", "Wh"]);
    /// W (hotel load, servo and propulsion power).
    pub const POWER: Dimension = Dimension::new([1, 2, -3, 0], "power", "W", &["W", "mW"]);
    /// J/kg (pump energy per mass of ballast moved; a file writes J/g).
    pub const ENERGY_PER_MASS: Dimension = Dimension::new([0, 2, -2, 0], "energy per mass", "J/kg", &["J/kg", "J/g"]);
    /// J/m (movable-mass actuator energy per travel; a file writes J/cm). The same powers as a
    /// force (N).
    pub const ENERGY_PER_LENGTH: Dimension = Dimension::new([1, 1, -2, 0], "energy per length", "J/m", &["J/m", "J/cm"]);
    /// J/(kg·m) (the pump's pressure term: energy per mass moved per metre of depth; a file
    /// writes J/g/m). The same powers as an acceleration.
    pub const ENERGY_PER_MASS_DEPTH: Dimension = Dimension::new([0, 1, -2, 0], "energy per mass per depth", "J/kg/m", &["J/kg/m", "J/g/m"]);
    // --- end of energy and power ---

    /// Every named dimension.
    pub const ALL: [Dimension; 32] = [
        Dimension::DIMENSIONLESS,
        Dimension::MASS,
        Dimension::LENGTH,
        Dimension::TIME,
        Dimension::ANGLE,
        Dimension::SPEED,
        Dimension::ANGULAR_RATE,
        Dimension::MASS_RATE,
        Dimension::ACCELERATION,
        Dimension::DENSITY,
        Dimension::AREA,
        Dimension::INERTIA,
        Dimension::MASS_LENGTH,
        Dimension::PER_RAD,
        Dimension::PER_RAD2,
        Dimension::LENGTH_PER_RAD,
        Dimension::LENGTH_TIME_PER_RAD,
        Dimension::MASS_PER_LENGTH,
        Dimension::MASS_PER_LENGTH_PER_RAD,
        Dimension::MASS_PER_LENGTH_PER_RAD2,
        Dimension::MASS_MOMENT,
        Dimension::MASS_PER_RAD,
        Dimension::MASS_TIME_PER_RAD,
        Dimension::PER_LENGTH,
        Dimension::PER_TIME,
        Dimension::ANGLE_SQUARED,
        Dimension::FREQUENCY,
        // energy and power (issue 14)
        Dimension::ENERGY,
        Dimension::POWER,
        Dimension::ENERGY_PER_MASS,
        Dimension::ENERGY_PER_LENGTH,
        Dimension::ENERGY_PER_MASS_DEPTH,
    ];

    /// The powers of (kg, m, s, rad).
    pub fn signature(self) -> Signature {
        self.signature
    }

    /// The SI unit, in a spelling that [`parse_quantity`] accepts ("" for dimensionless).
    pub fn si_unit(self) -> &'static str {
        self.si_unit
    }

    /// The usual spellings of units for this dimension (the first is SI). Any other spelling
    /// that reduces to the same powers of kg, m, s and rad is accepted as well.
    pub fn accepted(self) -> &'static [&'static str] {
        self.accepted
    }

    /// A short description for messages ("mass", "angular rate", ...).
    pub fn name(self) -> &'static str {
        self.name
    }

    /// "a mass", "an angle".
    fn with_article(self) -> String {
        let name = self.name();
        let article = if name.starts_with(['a', 'e', 'i', 'o', 'u']) {
            "an"
        } else {
            "a"
        };
        format!("{article} {name}")
    }

    fn from_signature(sig: Signature) -> Option<Dimension> {
        Dimension::ALL
            .iter()
            .copied()
            .find(|d| d.signature() == sig)
    }

    /// The accepted spellings joined for a message: "kg, g, mg".
    fn accepted_list(self) -> String {
        self.accepted().join(", ")
    }

    /// The number written with each accepted unit, for a number that lacks one: `"10kg",
    /// "10g" or "10mg"`. Every choice is listed, none guessed (issue 15, defect 3: "10 kg"
    /// for `--m0 10`, "-80 rad" for an angle, misled).
    fn choices(self, number: &str) -> String {
        let all: Vec<String> = self.accepted().iter().map(|u| format!("\"{number}{u}\"")).collect();
        match all.as_slice() {
            [] => format!("\"{number}\""),
            [one] => one.clone(),
            [init @ .., last] => format!("{} or {last}", init.join(", ")),
        }
    }

    /// An example of a well-formed value, for messages.
    fn example(self, number: &str) -> String {
        let number = if number.is_empty() { "1" } else { number };
        match self {
            Dimension::DIMENSIONLESS => number.to_string(),
            _ => format!("{number} {}", self.accepted()[0]),
        }
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a quantity could not be read. Every message quotes the text and says what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UnitError {
    /// Nothing was written.
    #[error("empty value; {} is written like \"{}\"", .expected.with_article(), .expected.example(""))]
    Empty { expected: Dimension },
    /// The text does not start with a number.
    #[error("\"{text}\" is not a number with a unit; {} is written like \"{}\"", .expected.with_article(), .expected.example(""))]
    NotANumber { text: String, expected: Dimension },
    /// The number is NaN or infinite (or overflows once converted to SI).
    #[error("\"{text}\" is not a finite number")]
    NonFinite { text: String },
    /// A dimensional quantity was written without its unit.
    #[error("\"{text}\" has no unit; {}; write it after the number: {} (no unit is assumed)", needs(*.expected), .expected.choices(.text))]
    MissingUnit { text: String, expected: Dimension },
    /// The unit contains a symbol that is not a unit.
    #[error("\"{text}\": unknown unit \"{symbol}\"; {}", needs(*.expected))]
    UnknownUnit {
        text: String,
        symbol: String,
        expected: Dimension,
    },
    /// The unit is not well formed (unbalanced parentheses, dangling operator, ...).
    #[error("\"{text}\": cannot read the unit \"{unit}\" ({reason}); {}", needs(*.expected))]
    MalformedUnit {
        text: String,
        unit: String,
        reason: String,
        expected: Dimension,
    },
    /// The unit is a unit, but of another kind of quantity.
    #[error("\"{text}\": \"{unit}\" is {found}, but {}{}", needs(*.expected), ms_hint(.unit, *.expected))]
    WrongUnit {
        text: String,
        unit: String,
        /// What the given unit measures ("a length unit", "a unit of kg·m^-1").
        found: String,
        expected: Dimension,
    },
}

/// "a mass needs one of: kg, g, mg" / "a dimensionless number takes no unit (or "1")".
fn needs(d: Dimension) -> String {
    match d {
        Dimension::DIMENSIONLESS => format!("{} takes no unit (or \"1\")", d.with_article()),
        _ => format!("{} needs one of: {}", d.with_article(), d.accepted_list()),
    }
}

fn ms_hint(unit: &str, expected: Dimension) -> &'static str {
    let has_ms = unit
        .split(|c: char| !c.is_ascii_alphabetic())
        .any(|w| w == "ms");
    if has_ms && expected.signature()[METRE] != 0 {
        " (\"ms\" is a millisecond; write \"m*s\" for metre-seconds)"
    } else {
        ""
    }
}

/// Read `text` as a number followed by a unit of dimension `dim`; return the SI value.
///
/// The number and the unit may be separated by spaces or not (`30g`, `30 g`). Unicode
/// spellings (`·`, `²`, `³`, `⁻¹`, `°`, the minus sign `−`) are accepted. A dimensionless
/// quantity takes no unit (or `1`). Never panics.
pub fn parse_quantity(text: &str, dim: Dimension) -> Result<f64, UnitError> {
    parse_in_unit(text, dim).map(|(number, factor)| number * factor)
}

/// The unit of a quantity as written (normalised: `"30 g"` → `g`, `"45°"` → `deg`) and its SI
/// factor, if `text` is a readable quantity of dimension `dim` with a unit.
pub fn written_unit(text: &str, dim: Dimension) -> Option<(String, f64)> {
    let (_, factor) = parse_in_unit(text, dim).ok()?;
    let norm = normalise(text);
    let unit = split_number(norm.trim()).1.trim().to_string();
    (!unit.is_empty()).then_some((unit, factor))
}

/// Read `text` as [`parse_quantity`] does, and return the number as written and the SI factor
/// of its unit (`"15g"` → (15, 0.001)); their product is the SI value, checked finite.
pub fn parse_in_unit(text: &str, dim: Dimension) -> Result<(f64, f64), UnitError> {
    let norm = normalise(text);
    let trimmed = norm.trim();
    if trimmed.is_empty() {
        return Err(UnitError::Empty { expected: dim });
    }
    let (number_text, unit_text) = split_number(trimmed);
    if number_text.is_empty() {
        let lower = trimmed.to_ascii_lowercase();
        let word = lower.trim_start_matches(['+', '-']);
        if word.starts_with("nan") || word.starts_with("inf") {
            return Err(UnitError::NonFinite {
                text: text.trim().to_string(),
            });
        }
        return Err(UnitError::NotANumber {
            text: text.trim().to_string(),
            expected: dim,
        });
    }
    let number: f64 = match number_text.parse() {
        Ok(x) => x,
        Err(_) => {
            return Err(UnitError::NotANumber {
                text: text.trim().to_string(),
                expected: dim,
            })
        }
    };
    if !number.is_finite() {
        return Err(UnitError::NonFinite {
            text: text.trim().to_string(),
        });
    }
    let unit = unit_text.trim();
    let (factor, sig) = if unit.is_empty() {
        if dim != Dimension::DIMENSIONLESS {
            return Err(UnitError::MissingUnit {
                text: text.trim().to_string(),
                expected: dim,
            });
        }
        (1.0, [0; 4])
    } else {
        match parse_unit(unit) {
            Ok(u) => u,
            Err(UnitSyntax::UnknownSymbol(symbol)) => {
                return Err(UnitError::UnknownUnit {
                    text: text.trim().to_string(),
                    symbol,
                    expected: dim,
                })
            }
            Err(UnitSyntax::Malformed(reason)) => {
                return Err(UnitError::MalformedUnit {
                    text: text.trim().to_string(),
                    unit: unit.to_string(),
                    reason,
                    expected: dim,
                })
            }
        }
    };
    if sig != dim.signature() {
        return Err(UnitError::WrongUnit {
            text: text.trim().to_string(),
            unit: unit.to_string(),
            found: describe_signature(sig),
            expected: dim,
        });
    }
    let value = number * factor;
    if !value.is_finite() {
        return Err(UnitError::NonFinite {
            text: text.trim().to_string(),
        });
    }
    Ok((number, factor))
}

/// Write an SI value with its unit, to 6 significant digits: `format_si(0.012, Area)` is
/// `"0.012 m^2"`. The result is accepted by [`parse_quantity`].
pub fn format_si(value: f64, dim: Dimension) -> String {
    let number = format_number(value);
    let unit = dim.si_unit();
    if unit.is_empty() {
        number
    } else {
        format!("{number} {unit}")
    }
}

/// `x` rounded to 6 significant digits, for messages (0 and non-finite values unchanged).
pub fn round6(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let d = 6 - x.abs().log10().ceil() as i32;
    let p = 10f64.powi(d);
    (x * p).round() / p
}

/// A number to 6 significant digits without trailing zeros; scientific notation outside
/// 1e-4 ≤ |x| < 1e6.
pub fn format_number(value: f64) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    if value == 0.0 {
        return "0".to_string();
    }
    let magnitude = value.abs();
    if (1e-4..1e6).contains(&magnitude) {
        let exponent = magnitude.log10().floor() as i32;
        let decimals = (5 - exponent).clamp(0, 12) as usize;
        let s = format!("{value:.decimals$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        if s == "-0" {
            "0".to_string()
        } else {
            s
        }
    } else {
        let s = format!("{value:.5e}");
        match s.split_once('e') {
            Some((mantissa, exp)) => {
                let mantissa = if mantissa.contains('.') {
                    mantissa.trim_end_matches('0').trim_end_matches('.')
                } else {
                    mantissa
                };
                format!("{mantissa}e{exp}")
            }
            None => s,
        }
    }
}

/// Describe a unit's powers for a message: "a length unit", "a unit of kg*m^-1*s^2".
fn describe_signature(sig: Signature) -> String {
    match Dimension::from_signature(sig) {
        Some(Dimension::DIMENSIONLESS) => "dimensionless".to_string(),
        Some(d) => format!("{} unit", d.with_article()),
        None => {
            let names = ["kg", "m", "s", "rad"];
            let parts: Vec<String> = sig
                .iter()
                .zip(names)
                .filter(|(e, _)| **e != 0)
                .map(|(e, n)| {
                    if *e == 1 {
                        n.to_string()
                    } else {
                        format!("{n}^{e}")
                    }
                })
                .collect();
            format!("a unit of {}", parts.join("*"))
        }
    }
}

/// Replace Unicode spellings by ASCII ones: `·` → `*`, `²` → `^2`, `⁻¹` → `^-1`, `°` → `deg`,
/// `−` → `-`, `**` → `^`, non-breaking spaces → spaces.
fn normalise(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 8);
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if let Some(first) = superscript(c) {
            out.push('^');
            out.push(first);
            while let Some(&n) = chars.peek() {
                match superscript(n) {
                    Some(d) => {
                        out.push(d);
                        chars.next();
                    }
                    None => break,
                }
            }
            continue;
        }
        match c {
            '·' | '⋅' | '•' | '×' | '∙' => out.push('*'),
            '°' => out.push_str("deg"),
            '−' | '‒' | '–' => out.push('-'),
            '\u{a0}' | '\u{2009}' | '\u{202f}' | '\u{2002}' | '\u{2003}' | '\t' => out.push(' '),
            '*' if chars.peek() == Some(&'*') => {
                chars.next();
                out.push('^');
            }
            _ => out.push(c),
        }
    }
    out
}

fn superscript(c: char) -> Option<char> {
    Some(match c {
        '⁰' => '0',
        '¹' => '1',
        '²' => '2',
        '³' => '3',
        '⁴' => '4',
        '⁵' => '5',
        '⁶' => '6',
        '⁷' => '7',
        '⁸' => '8',
        '⁹' => '9',
        '⁻' => '-',
        '⁺' => '+',
        _ => return None,
    })
}

/// Split `"3.88 kg"` into `("3.88", " kg")`: the longest prefix that is a decimal number
/// (sign, digits, point, exponent). The prefix is ASCII, so the split is on a char boundary.
fn split_number(s: &str) -> (&str, &str) {
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let int_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut digits = i - int_start;
    if i < b.len() && b[i] == b'.' {
        let frac_start = i + 1;
        let mut j = frac_start;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        if digits > 0 || j > frac_start {
            digits += j - frac_start;
            i = j;
        }
    }
    if digits == 0 {
        return ("", s);
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        let exp_start = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        if j > exp_start {
            i = j;
        }
    }
    (&s[..i], &s[i..])
}

enum UnitSyntax {
    UnknownSymbol(String),
    Malformed(String),
}

#[derive(Debug, Clone, PartialEq)]
enum Token {
    /// A unit symbol with an optional exponent written right after it (`m2`).
    Symbol(String, Option<i32>),
    /// A bare integer (only `1` is meaningful, as in `1/rad`).
    Number(String),
    Caret,
    Times,
    Per,
    Open,
    Close,
    Minus,
    Plus,
}

const MAX_EXPONENT: i32 = 12;

fn symbol(name: &str) -> Option<(f64, Signature)> {
    Some(match name {
        "kg" => (1.0, [1, 0, 0, 0]),
        "g" => (1e-3, [1, 0, 0, 0]),
        "mg" => (1e-6, [1, 0, 0, 0]),
        "m" => (1.0, [0, 1, 0, 0]),
        "cm" => (1e-2, [0, 1, 0, 0]),
        "mm" => (1e-3, [0, 1, 0, 0]),
        "km" => (1e3, [0, 1, 0, 0]),
        "s" => (1.0, [0, 0, 1, 0]),
        "ms" => (1e-3, [0, 0, 1, 0]),
        "min" => (60.0, [0, 0, 1, 0]),
        "h" => (3600.0, [0, 0, 1, 0]),
        "rad" | "radian" | "radians" => (1.0, [0, 0, 0, 1]),
        "deg" | "degree" | "degrees" => (PI / 180.0, [0, 0, 0, 1]),
        "N" => (1.0, [1, 1, -2, 0]),
        "Hz" => (1.0, [0, 0, -1, 0]),
        "kHz" => (1e3, [0, 0, -1, 0]),
        // energy and power (issue 14)
        "J" => (1.0, [1, 2, -2, 0]),
        "kJ" => (1e3, [1, 2, -2, 0]),
        "Wh" => (3600.0, [1, 2, -2, 0]),
        "kWh" => (3.6e6, [1, 2, -2, 0]),
        "W" => (1.0, [1, 2, -3, 0]),
        "mW" => (1e-3, [1, 2, -3, 0]),
        _ => return None,
    })
}

fn tokenize(unit: &str) -> Result<Vec<Token>, UnitSyntax> {
    let mut tokens = Vec::new();
    let chars: Vec<char> = unit.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_alphabetic() {
            let start = i;
            while i < chars.len() && chars[i].is_ascii_alphabetic() {
                i += 1;
            }
            let name: String = chars[start..i].iter().collect();
            let dstart = i;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            let exponent = if i > dstart {
                let digits: String = chars[dstart..i].iter().collect();
                Some(parse_exponent_digits(&digits)?)
            } else {
                None
            };
            tokens.push(Token::Symbol(name, exponent));
        } else if c.is_ascii_digit() {
            let start = i;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            tokens.push(Token::Number(chars[start..i].iter().collect()));
        } else {
            tokens.push(match c {
                '^' => Token::Caret,
                '*' => Token::Times,
                '/' => Token::Per,
                '(' => Token::Open,
                ')' => Token::Close,
                '-' => Token::Minus,
                '+' => Token::Plus,
                other => {
                    // Collect the rest of a non-ASCII word so the message quotes it whole.
                    let start = i;
                    while i < chars.len()
                        && !chars[i].is_whitespace()
                        && !"^*/()".contains(chars[i])
                    {
                        i += 1;
                    }
                    let word: String = chars[start..i.max(start + 1)].iter().collect();
                    return Err(if other.is_alphabetic() {
                        UnitSyntax::UnknownSymbol(word)
                    } else {
                        UnitSyntax::Malformed(format!("unexpected character '{other}'"))
                    });
                }
            });
            i += 1;
        }
    }
    Ok(tokens)
}

fn parse_exponent_digits(digits: &str) -> Result<i32, UnitSyntax> {
    match digits.parse::<i32>() {
        Ok(e) if e <= MAX_EXPONENT => Ok(e),
        _ => Err(UnitSyntax::Malformed(format!(
            "exponent {digits} is too large"
        ))),
    }
}

/// Recursive-descent parser over the tokens:
/// `expr := ['/'] term { ('*' | '/' | juxtaposition) term }`,
/// `term := atom ['^' ['+'|'-'] int | '^' '(' ['+'|'-'] int ')']`,
/// `atom := symbol | '1' | '(' expr ')'`.
struct Parser {
    tokens: Vec<Token>,
    pos: usize,
    depth: usize,
}

type Unit = (f64, Signature);

fn combine(a: Unit, b: Unit, sign: i32) -> Result<Unit, UnitSyntax> {
    let mut out = a.1;
    for (o, e) in out.iter_mut().zip(b.1) {
        *o += sign * e;
        if o.abs() > 4 * MAX_EXPONENT {
            return Err(UnitSyntax::Malformed("exponent too large".into()));
        }
    }
    let factor = if sign > 0 { a.0 * b.0 } else { a.0 / b.0 };
    Ok((factor, out))
}

impl Parser {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.pos)
    }

    fn next(&mut self) -> Option<Token> {
        let t = self.tokens.get(self.pos).cloned();
        if t.is_some() {
            self.pos += 1;
        }
        t
    }

    fn expr(&mut self) -> Result<Unit, UnitSyntax> {
        self.depth += 1;
        if self.depth > 16 {
            return Err(UnitSyntax::Malformed("too deeply nested".into()));
        }
        let mut acc: Unit = if self.peek() == Some(&Token::Per) {
            self.next();
            let t = self.term()?;
            combine((1.0, [0; 4]), t, -1)?
        } else {
            self.term()?
        };
        loop {
            match self.peek() {
                Some(Token::Times) => {
                    self.next();
                    let t = self.term()?;
                    acc = combine(acc, t, 1)?;
                }
                Some(Token::Per) => {
                    self.next();
                    let t = self.term()?;
                    acc = combine(acc, t, -1)?;
                }
                Some(Token::Symbol(..)) | Some(Token::Open) => {
                    let t = self.term()?;
                    acc = combine(acc, t, 1)?;
                }
                _ => break,
            }
        }
        self.depth -= 1;
        Ok(acc)
    }

    fn term(&mut self) -> Result<Unit, UnitSyntax> {
        let (factor, sig) = self.atom()?;
        let exponent = if self.peek() == Some(&Token::Caret) {
            self.next();
            let parenthesised = if self.peek() == Some(&Token::Open) {
                self.next();
                true
            } else {
                false
            };
            let sign = match self.peek() {
                Some(Token::Minus) => {
                    self.next();
                    -1
                }
                Some(Token::Plus) => {
                    self.next();
                    1
                }
                _ => 1,
            };
            let e = match self.next() {
                Some(Token::Number(d)) => parse_exponent_digits(&d)?,
                _ => {
                    return Err(UnitSyntax::Malformed(
                        "'^' must be followed by an integer".into(),
                    ))
                }
            };
            if parenthesised && self.next() != Some(Token::Close) {
                return Err(UnitSyntax::Malformed(
                    "missing ')' after the exponent".into(),
                ));
            }
            sign * e
        } else {
            1
        };
        if exponent == 1 {
            return Ok((factor, sig));
        }
        Ok((factor.powi(exponent), sig.map(|s| s * exponent)))
    }

    fn atom(&mut self) -> Result<Unit, UnitSyntax> {
        match self.next() {
            Some(Token::Symbol(name, exp)) => {
                let (factor, sig) =
                    symbol(&name).ok_or_else(|| UnitSyntax::UnknownSymbol(name.clone()))?;
                let e = exp.unwrap_or(1);
                Ok((factor.powi(e), sig.map(|s| s * e)))
            }
            Some(Token::Number(d)) if d == "1" => Ok((1.0, [0; 4])),
            Some(Token::Number(d)) => Err(UnitSyntax::Malformed(format!(
                "a number {d} inside the unit (only 1, as in 1/rad, is allowed)"
            ))),
            Some(Token::Open) => {
                let inner = self.expr()?;
                if self.next() != Some(Token::Close) {
                    return Err(UnitSyntax::Malformed("missing ')'".into()));
                }
                Ok(inner)
            }
            Some(Token::Close) => Err(UnitSyntax::Malformed("unexpected ')'".into())),
            Some(_) => Err(UnitSyntax::Malformed(
                "an operator where a unit belongs".into(),
            )),
            None => Err(UnitSyntax::Malformed(
                "the unit ends with an operator".into(),
            )),
        }
    }
}

/// Parse a unit expression into its SI factor and powers of kg, m, s, rad.
fn parse_unit(unit: &str) -> Result<Unit, UnitSyntax> {
    let tokens = tokenize(unit)?;
    if tokens.is_empty() {
        return Ok((1.0, [0; 4]));
    }
    let mut p = Parser {
        tokens,
        pos: 0,
        depth: 0,
    };
    let u = p.expr()?;
    if p.pos != p.tokens.len() {
        return Err(UnitSyntax::Malformed(match p.peek() {
            Some(Token::Close) => "unbalanced ')'".to_string(),
            _ => "unexpected text after the unit".to_string(),
        }));
    }
    if !u.0.is_finite() || u.0 == 0.0 {
        return Err(UnitSyntax::Malformed("the unit's scale overflows".into()));
    }
    Ok(u)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
    }

    fn ok(text: &str, dim: Dimension, expected: f64) {
        match parse_quantity(text, dim) {
            Ok(v) => assert!(
                close(v, expected),
                "{text:?} as {dim:?}: got {v}, want {expected}"
            ),
            Err(e) => panic!("{text:?} as {dim:?}: unexpected error {e}"),
        }
    }

    #[test]
    fn examples_from_the_design() {
        ok("30g", Dimension::MASS, 0.03);
        ok("0.5cm", Dimension::LENGTH, 0.005);
        ok("45deg", Dimension::ANGLE, PI / 4.0);
        ok("120s", Dimension::TIME, 120.0);
        ok("0.3m/s", Dimension::SPEED, 0.3);
        ok("3.88 kg", Dimension::MASS, 3.88);
        ok("0.8 kg*m^2", Dimension::INERTIA, 0.8);
        ok("0.8 kg·m²", Dimension::INERTIA, 0.8);
        ok("2 1/rad", Dimension::PER_RAD, 2.0);
        ok("2 rad^-1", Dimension::PER_RAD, 2.0);
        ok("2/rad", Dimension::PER_RAD, 2.0);
        ok("-0.1 m*s/rad", Dimension::LENGTH_TIME_PER_RAD, -0.1);
        ok("1000 kg/m^3", Dimension::DENSITY, 1000.0);
        ok("9.8 m/s^2", Dimension::ACCELERATION, 9.8);
        ok("1.2/m", Dimension::PER_LENGTH, 1.2);
        ok("-2 rad^-1", Dimension::PER_RAD, -2.0);
        ok("1e-3 kg", Dimension::MASS, 1e-3);
    }

    #[test]
    fn unicode_and_spacing() {
        ok("0.8 kg⋅m²", Dimension::INERTIA, 0.8);
        ok("−2 rad⁻¹", Dimension::PER_RAD, -2.0);
        ok("17.59 rad⁻²", Dimension::PER_RAD2, 17.59);
        ok("1000 kg/m³", Dimension::DENSITY, 1000.0);
        ok("1000 kg m^-3", Dimension::DENSITY, 1000.0);
        ok("45°", Dimension::ANGLE, PI / 4.0);
        ok("  3.88\u{a0}kg  ", Dimension::MASS, 3.88);
        ok("9.8 m s^-2", Dimension::ACCELERATION, 9.8);
        ok("9.8 m/s**2", Dimension::ACCELERATION, 9.8);
        ok("9.8 m/s2", Dimension::ACCELERATION, 9.8);
        ok("0.5 m s/rad", Dimension::LENGTH_TIME_PER_RAD, 0.5);
        ok("2.7 kg/(m*rad^2)", Dimension::MASS_PER_LENGTH_PER_RAD2, 2.7);
        ok("2.7 kg/m/rad^2", Dimension::MASS_PER_LENGTH_PER_RAD2, 2.7);
        ok("2.7 kg*m^-1*rad^(-2)", Dimension::MASS_PER_LENGTH_PER_RAD2, 2.7);
        ok("0.45", Dimension::DIMENSIONLESS, 0.45);
        ok("0.45 1", Dimension::DIMENSIONLESS, 0.45);
        ok("+7", Dimension::DIMENSIONLESS, 7.0);
        ok(".5", Dimension::DIMENSIONLESS, 0.5);
        ok("5.", Dimension::DIMENSIONLESS, 5.0);
    }

    #[test]
    fn non_si_units_convert() {
        ok("25 g", Dimension::MASS, 0.025);
        ok("800 mg", Dimension::MASS, 8e-4);
        ok("7 mm", Dimension::LENGTH, 0.007);
        ok("10 ms", Dimension::TIME, 0.01);
        ok("2 min", Dimension::TIME, 120.0);
        ok("90 deg/s", Dimension::ANGULAR_RATE, PI / 2.0);
        ok("2 g/s", Dimension::MASS_RATE, 0.002);
        ok("1.5 cm/s", Dimension::SPEED, 0.015);
        ok("1 g/cm^3", Dimension::DENSITY, 1000.0);
        ok("120 cm^2", Dimension::AREA, 0.012);
        ok("600 g*cm", Dimension::MASS_LENGTH, 0.006);
        ok("1 /deg", Dimension::PER_RAD, 180.0 / PI);
        ok("2.7 N*s^2/m^2", Dimension::MASS_PER_LENGTH, 2.7);
        ok("0.39 N*m*s^2/m^2", Dimension::MASS_MOMENT, 0.39);
    }

    #[test]
    fn bare_number_message_lists_units() {
        let e = parse_quantity("30", Dimension::MASS).unwrap_err();
        assert!(matches!(e, UnitError::MissingUnit { .. }));
        let msg = e.to_string();
        assert!(msg.contains("\"30\" has no unit"), "{msg}");
        assert!(msg.contains("a mass needs one of: kg, g, mg"), "{msg}");
        let msg = parse_quantity("45", Dimension::ANGLE).unwrap_err().to_string();
        assert!(msg.contains("an angle needs one of: rad, deg"), "{msg}");
    }

    /// Issue 15, defect 3: a bare number lists every unit it could carry, without guessing
    /// one (it said "30 kg" for a ballast mass and "-80 rad" for a roll angle).
    #[test]
    fn bare_number_hint_lists_the_choices_without_guessing() {
        let msg = parse_quantity("10", Dimension::MASS).unwrap_err().to_string();
        assert_eq!(msg, "\"10\" has no unit; a mass needs one of: kg, g, mg; write it after the number: \"10kg\", \"10g\" or \"10mg\" (no unit is assumed)");
        let msg = parse_quantity("-80", Dimension::ANGLE).unwrap_err().to_string();
        assert!(msg.contains("\"-80rad\" or \"-80deg\""), "{msg}");
        assert!(!msg.contains("e.g. \"-80 rad\""), "{msg}");
        let msg = parse_quantity("0.5", Dimension::LENGTH).unwrap_err().to_string();
        assert!(msg.contains("\"0.5m\", \"0.5cm\" or \"0.5mm\""), "{msg}");
    }

    #[test]
    fn wrong_unit_message_says_what_was_given() {
        let e = parse_quantity("3 cm", Dimension::MASS).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, UnitError::WrongUnit { .. }));
        assert!(msg.contains("\"cm\" is a length unit"), "{msg}");
        assert!(msg.contains("a mass needs one of: kg, g, mg"), "{msg}");
        let msg = parse_quantity("0.45 rad", Dimension::DIMENSIONLESS)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("no unit"), "{msg}");
        let msg = parse_quantity("-0.1 ms/rad", Dimension::LENGTH_TIME_PER_RAD)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("millisecond"), "{msg}");
        let msg = parse_quantity("1 kg/m^2", Dimension::MASS).unwrap_err().to_string();
        assert!(msg.contains("kg*m^-2"), "{msg}");
        // Angles are not dimensionless: an angular rate needs rad, not 1/s.
        assert!(parse_quantity("1 1/s", Dimension::ANGULAR_RATE).is_err());
        assert!(parse_quantity("1 m/s", Dimension::ANGULAR_RATE).is_err());
    }

    #[test]
    fn other_errors_have_their_own_variants() {
        assert!(matches!(
            parse_quantity("", Dimension::MASS),
            Err(UnitError::Empty { .. })
        ));
        assert!(matches!(
            parse_quantity("   ", Dimension::MASS),
            Err(UnitError::Empty { .. })
        ));
        assert!(matches!(
            parse_quantity("heavy", Dimension::MASS),
            Err(UnitError::NotANumber { .. })
        ));
        assert!(matches!(
            parse_quantity("kg", Dimension::MASS),
            Err(UnitError::NotANumber { .. })
        ));
        assert!(matches!(
            parse_quantity("NaN kg", Dimension::MASS),
            Err(UnitError::NonFinite { .. })
        ));
        assert!(matches!(
            parse_quantity("inf", Dimension::DIMENSIONLESS),
            Err(UnitError::NonFinite { .. })
        ));
        assert!(matches!(
            parse_quantity("-Infinity g", Dimension::MASS),
            Err(UnitError::NonFinite { .. })
        ));
        assert!(matches!(
            parse_quantity("1e999 kg", Dimension::MASS),
            Err(UnitError::NonFinite { .. })
        ));
        assert!(matches!(
            parse_quantity("1e308 km", Dimension::LENGTH),
            Err(UnitError::NonFinite { .. })
        ));
        assert!(matches!(
            parse_quantity("3 lb", Dimension::MASS),
            Err(UnitError::UnknownUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("3 kg^", Dimension::MASS),
            Err(UnitError::MalformedUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("3 (kg", Dimension::MASS),
            Err(UnitError::MalformedUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("3 kg)", Dimension::MASS),
            Err(UnitError::MalformedUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("3 kg/", Dimension::MASS),
            Err(UnitError::MalformedUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("3 2kg", Dimension::MASS),
            Err(UnitError::MalformedUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("3 kg^99999999999", Dimension::MASS),
            Err(UnitError::MalformedUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("3 kg#", Dimension::MASS),
            Err(UnitError::MalformedUnit { .. })
        ));
        let msg = parse_quantity("3 克", Dimension::MASS).unwrap_err().to_string();
        assert!(msg.contains("克"), "{msg}");
    }

    #[test]
    fn every_accepted_unit_parses_for_its_dimension() {
        for dim in Dimension::ALL {
            for unit in dim.accepted() {
                let unit = if *unit == "(no unit)" { "" } else { unit };
                let text = format!("2.5 {unit}");
                let v = parse_quantity(&text, dim);
                assert!(v.is_ok(), "{text:?} as {dim:?}: {v:?}");
                // Glued to the number (not for units starting with a digit: "2.51/rad").
                if !unit.starts_with(|c: char| c.is_ascii_digit()) {
                    let glued = format!("2.5{unit}");
                    assert_eq!(parse_quantity(&glued, dim), v, "{glued:?}");
                }
            }
            // The SI unit has factor 1.
            let text = format!("2.5 {}", dim.si_unit());
            assert_eq!(parse_quantity(&text, dim), Ok(2.5), "{text}");
        }
    }

    #[test]
    fn dimensions_reject_each_others_si_units() {
        for a in Dimension::ALL {
            for b in Dimension::ALL {
                let text = format!("1.5 {}", b.si_unit());
                let r = parse_quantity(&text, a);
                if a.signature() == b.signature() {
                    assert_eq!(r, Ok(1.5), "{text} as {a:?}");
                } else {
                    let e = r.expect_err(&format!("{text} as {a:?} must fail"));
                    let msg = e.to_string();
                    assert!(msg.contains(a.accepted()[0]) || a == Dimension::DIMENSIONLESS, "{msg}");
                }
            }
        }
    }

    #[test]
    fn format_round_trips() {
        let values = [
            0.0, 1.0, -1.0, 0.012, 2.7165, 17.5948, -0.1, 1e-7, 3.5e8, 123456.7, 0.00012345,
            -0.0075719, 9.8, 1000.0, 0.5665,
        ];
        for dim in Dimension::ALL {
            for &v in &values {
                let s = format_si(v, dim);
                let back = parse_quantity(&s, dim).unwrap_or_else(|e| panic!("{s}: {e}"));
                assert!(
                    (back - v).abs() <= 1e-5 * v.abs(),
                    "{s} -> {back}, want {v}"
                );
            }
        }
        assert_eq!(format_si(0.012, Dimension::AREA), "0.012 m^2");
        assert_eq!(
            format_si(0.5 * 1000.0 * 0.012 * 0.45275, Dimension::MASS_PER_LENGTH),
            "2.7165 kg/m"
        );
        assert_eq!(format_si(0.45275, Dimension::DIMENSIONLESS), "0.45275");
        assert_eq!(format_number(-1.0e-9), "-1e-9");
        assert_eq!(format_number(2.5e6), "2.5e6");
        assert_eq!(format_number(100.0), "100");
    }

    #[test]
    fn many_numbers_and_spacings() {
        // Property-style: for many numbers, prefixes and spacings, the SI value is the
        // number times the unit's factor.
        let numbers = [
            "0",
            "1",
            "-1",
            "3.88",
            "-0.0075719",
            "1e-3",
            "2.5E+2",
            "+12",
            ".25",
            "7.",
        ];
        let units: [(&str, Dimension, f64); 12] = [
            ("kg", Dimension::MASS, 1.0),
            ("g", Dimension::MASS, 1e-3),
            ("mg", Dimension::MASS, 1e-6),
            ("cm", Dimension::LENGTH, 1e-2),
            ("mm", Dimension::LENGTH, 1e-3),
            ("deg", Dimension::ANGLE, PI / 180.0),
            ("ms", Dimension::TIME, 1e-3),
            ("cm/s", Dimension::SPEED, 1e-2),
            ("deg/s", Dimension::ANGULAR_RATE, PI / 180.0),
            ("g/s", Dimension::MASS_RATE, 1e-3),
            ("g*cm", Dimension::MASS_LENGTH, 1e-5),
            ("kg*m^2", Dimension::INERTIA, 1.0),
        ];
        let seps = ["", " ", "  ", "\t", "\u{a0}"];
        for n in numbers {
            let x: f64 = n.parse().unwrap();
            for (u, dim, factor) in units {
                for sep in seps {
                    let text = format!("{n}{sep}{u}");
                    let v = parse_quantity(&text, dim).unwrap_or_else(|e| panic!("{text:?}: {e}"));
                    assert!(
                        (v - x * factor).abs() <= 1e-15 * (x * factor).abs(),
                        "{text:?}"
                    );
                    // And the bare number is always refused for a dimensional quantity.
                    assert!(matches!(
                        parse_quantity(n, dim),
                        Err(UnitError::MissingUnit { .. })
                    ));
                }
            }
        }
    }

    /// A small deterministic generator (xorshift64*), so the fuzz tests need no dependency.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
        }
        fn below(&mut self, n: usize) -> usize {
            (self.next() % n as u64) as usize
        }
    }

    #[test]
    fn fuzz_random_bytes_never_panic() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for _ in 0..10_000 {
            let len = rng.below(24);
            let bytes: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
            let text = String::from_utf8_lossy(&bytes);
            for dim in [Dimension::MASS, Dimension::DIMENSIONLESS, Dimension::LENGTH_TIME_PER_RAD, Dimension::PER_RAD2] {
                if let Err(e) = parse_quantity(&text, dim) {
                    let _ = e.to_string();
                }
            }
        }
    }

    #[test]
    fn fuzz_token_soup_never_panics() {
        let pieces = [
            "1",
            "2",
            "0.5",
            "-",
            "+",
            "e",
            "E",
            "9",
            ".",
            "kg",
            "g",
            "m",
            "s",
            "rad",
            "deg",
            "^",
            "*",
            "/",
            "(",
            ")",
            " ",
            "²",
            "⁻",
            "¹",
            "·",
            "°",
            "**",
            "ms",
            "min",
            "N",
            "nan",
            "inf",
            "x",
            "é",
            "12345678901234567890",
        ];
        let mut rng = Rng(12345);
        for _ in 0..10_000 {
            let n = rng.below(10);
            let text: String = (0..n).map(|_| pieces[rng.below(pieces.len())]).collect();
            for dim in Dimension::ALL {
                match parse_quantity(&text, dim) {
                    Ok(v) => assert!(v.is_finite(), "{text:?} gave {v}"),
                    Err(e) => assert!(!e.to_string().is_empty()),
                }
            }
        }
    }

    #[test]
    fn rates_squared_angles_and_custom_dimensions_need_no_hand_parsing() {
        assert_eq!(parse_quantity("0.1/s", Dimension::PER_TIME).unwrap(), 0.1);
        assert_eq!(parse_quantity("1.2 1/s", Dimension::PER_TIME).unwrap(), 1.2);
        assert!(close(parse_quantity("60/min", Dimension::PER_TIME).unwrap(), 1.0));
        assert!(close(parse_quantity("0.1deg^2", Dimension::ANGLE_SQUARED).unwrap(), 0.1 * (PI / 180.0).powi(2)));
        assert_eq!(parse_quantity("0.1rad²", Dimension::ANGLE_SQUARED).unwrap(), 0.1);
        assert!(parse_quantity("0.1rad", Dimension::ANGLE_SQUARED).is_err());
        assert!(parse_quantity("0.1", Dimension::PER_TIME).is_err());
        // any other combination of kg, m, s, rad
        const JERK: Dimension = Dimension::new([0, 1, -3, 0], "jerk", "m/s^3", &["m/s^3"]);
        assert_eq!(parse_quantity("2 cm/s^3", JERK).unwrap(), 0.02);
        let msg = parse_quantity("2 m/s", JERK).unwrap_err().to_string();
        assert!(msg.contains("a jerk needs one of: m/s^3"), "{msg}");
        assert_eq!(JERK.signature(), [0, 1, -3, 0]);
    }

    #[test]
    fn energy_and_power_units() {
        assert_eq!(parse_quantity("20 Wh", Dimension::ENERGY).unwrap(), 72_000.0);
        assert_eq!(parse_quantity("1.5kJ", Dimension::ENERGY).unwrap(), 1500.0);
        assert_eq!(parse_quantity("3 W*s", Dimension::ENERGY).unwrap(), 3.0);
        assert_eq!(parse_quantity("250 mW", Dimension::POWER).unwrap(), 0.25);
        assert!(close(parse_quantity("3 J/g", Dimension::ENERGY_PER_MASS).unwrap(), 3000.0));
        assert!(close(parse_quantity("2 J/cm", Dimension::ENERGY_PER_LENGTH).unwrap(), 200.0));
        assert!(close(parse_quantity("0.04 J/g/m", Dimension::ENERGY_PER_MASS_DEPTH).unwrap(), 40.0));
        // a power is not an energy, and a bare number has no unit
        let msg = parse_quantity("20 W", Dimension::ENERGY).unwrap_err().to_string();
        assert!(msg.contains("an energy needs one of: J, kJ, Wh"), "{msg}");
        assert!(matches!(parse_quantity("20", Dimension::ENERGY), Err(UnitError::MissingUnit { .. })));
    }

    #[test]
    fn hertz_is_a_frequency_and_not_an_angular_rate() {
        assert_eq!(parse_quantity("10 Hz", Dimension::FREQUENCY).unwrap(), 10.0);
        assert_eq!(parse_quantity("10Hz", Dimension::FREQUENCY).unwrap(), 10.0);
        assert_eq!(parse_quantity("0.2 kHz", Dimension::FREQUENCY).unwrap(), 200.0);
        assert_eq!(parse_quantity("10 1/s", Dimension::FREQUENCY).unwrap(), 10.0);
        assert!(close(parse_quantity("60/min", Dimension::FREQUENCY).unwrap(), 1.0));
        // a period is not a frequency, nor is a frequency an angular rate
        let msg = parse_quantity("100 ms", Dimension::FREQUENCY).unwrap_err().to_string();
        assert!(msg.contains("a frequency needs one of: Hz, kHz, 1/s"), "{msg}");
        assert!(matches!(parse_quantity("1 Hz", Dimension::ANGULAR_RATE), Err(UnitError::WrongUnit { .. })));
        // the case matters: "hz" is no unit
        assert!(matches!(parse_quantity("10 hz", Dimension::FREQUENCY), Err(UnitError::UnknownUnit { .. })));
    }
}
