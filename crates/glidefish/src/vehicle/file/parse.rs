//! The parser: walks the TOML document with its byte spans (`toml::de::DeTable`), so that
//! every error names the origin, the line, the field path, the value and what is allowed.

use std::ops::Range;

use toml::de::{DeString, DeTable, DeValue};
use toml::Spanned;

use std::cell::RefCell;

use super::error::{article, Location, VehicleError, VehicleWarning};
use super::schema::*;
use crate::files::toml_text::type_name;
use crate::vehicle::{Actuator, Actuators, EnergyModel, Environment, Hydrodynamics, MassProperties, OperatingLimits, Vehicle};
use crate::units::{self, Dimension, UnitError};
use crate::vehicle::validate::{self, Bound, Problem, ValidationError};

/// Parse a vehicle file. `origin` (a path, or `builtin:NAME`) is used in messages.
pub fn parse_vehicle(source: &str, origin: &str) -> Result<Vehicle, VehicleError> {
    parse_vehicle_document(source, origin).map(|d| d.vehicle)
}

/// Parse a vehicle file, keeping the header fields that [`Vehicle`] does not hold.
pub fn parse_vehicle_document(source: &str, origin: &str) -> Result<VehicleDocument, VehicleError> {
    Parser { source, origin, warnings: RefCell::default() }.document()
}

/// The byte range, in `source`, of the value of the field at the dotted `path`
/// (`"mass.mw_rw3"`, `"actuators.tail.max"`): the value exactly as written — a quoted string,
/// a number, or an inline table `{ value = ..., ... }`. `None` if the text is not TOML or has
/// no such field. For editing a vehicle file in place, keeping its comments and order
/// (`glidefish::vehicle::writer::update_vehicle_source`).
///
/// ```
/// let src = "[mass]\nmw_rw3 = { value = \"0.006 kg*m\" } # bottom-heavy\n";
/// let span = glidefish::vehicle::file::field_value_span(src, "mass.mw_rw3").unwrap();
/// assert_eq!(&src[span], "{ value = \"0.006 kg*m\" }");
/// ```
pub fn field_value_span(source: &str, path: &str) -> Option<Range<usize>> {
    let bom = if source.starts_with('\u{feff}') { '\u{feff}'.len_utf8() } else { 0 };
    let text = &source[bom..];
    let root = DeTable::parse(text).ok()?;
    let mut table: &DeTable<'_> = root.get_ref();
    let mut keys = path.split('.').peekable();
    while let Some(key) = keys.next() {
        let (_, v) = find(table, key)?;
        if keys.peek().is_none() {
            let span = v.span();
            return Some(span.start + bom..span.end + bom);
        }
        match v.get_ref() {
            DeValue::Table(t) => table = t,
            _ => return None,
        }
    }
    None
}

fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let cost = usize::from(ca != cb);
            cur[j + 1] = (prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// " (did you mean `CD0`?)" or " (`CD0` belongs in [hydrodynamics])" or "".
fn suggestion(key: &str, table: &str, allowed: &[&str]) -> String {
    let lower = key.to_lowercase();
    if let Some(best) = allowed
        .iter()
        .filter(|a| a.to_lowercase() == lower || (key.len() > 2 && edit_distance(key, a) <= 2))
        .min_by_key(|a| edit_distance(&lower, &a.to_lowercase()))
    {
        return format!(" (did you mean `{best}`?)");
    }
    if let Some((t, _)) = all_known_keys()
        .into_iter()
        .find(|(t, k)| *k == key && *t != table)
    {
        return format!(" (`{key}` belongs in [{t}])");
    }
    String::new()
}

// ---------------------------------------------------------------------------------------
// The parser.

type Entry<'a, 'i> = (&'a Spanned<DeString<'i>>, &'a Spanned<DeValue<'i>>);

struct Parser<'s> {
    source: &'s str,
    origin: &'s str,
    /// Values outside their usual band, in the order read.
    warnings: RefCell<Vec<VehicleWarning>>,
}

/// A quantity read from the file, with where its key starts (for file order).
struct Read {
    si: f64,
    key_start: usize,
    info: FieldInfo,
}


/// Entries of a table in file order.
fn entries<'a, 'i>(table: &'a DeTable<'i>) -> Vec<Entry<'a, 'i>> {
    let mut v: Vec<Entry<'a, 'i>> = table.iter().collect();
    v.sort_by_key(|(k, _)| k.span().start);
    v
}

fn find<'a, 'i>(table: &'a DeTable<'i>, key: &str) -> Option<Entry<'a, 'i>> {
    table.iter().find(|(k, _)| k.get_ref().as_ref() == key)
}

const QUANTITY_EXPECTED: &str = "a quantity with its unit as a string (e.g. \"3.88 kg\") or an inline table { value = \"3.88 kg\", provenance = \"printed\", note = \"...\" }";

impl<'s> Parser<'s> {
    fn at(&self, span: Range<usize>) -> Location {
        let end = span.start.min(self.source.len());
        let line = self.source.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        Location {
            origin: self.origin.to_string(),
            line: Some(line),
        }
    }

    fn nowhere(&self) -> Location {
        Location {
            origin: self.origin.to_string(),
            line: None,
        }
    }

    fn literal(&self, span: Range<usize>) -> String {
        self.source.get(span).unwrap_or("").trim().to_string()
    }

    fn document(&self) -> Result<VehicleDocument, VehicleError> {
        // A byte-order mark holds no newline: line numbers are unaffected by dropping it.
        let text = self.source.strip_prefix('\u{feff}').unwrap_or(self.source);
        let parser = Parser {
            source: text,
            origin: self.origin,
            warnings: RefCell::default(),
        };
        if text.trim().is_empty() {
            return Err(VehicleError::Empty { at: self.nowhere() });
        }
        let root = match DeTable::parse(text) {
            Ok(root) => root,
            Err(e) => {
                let at = match e.span() {
                    Some(span) => parser.at(span),
                    None => self.nowhere(),
                };
                return Err(VehicleError::Syntax {
                    at,
                    message: e.message().trim().to_string(),
                });
            }
        };
        let root = root.get_ref();
        if root.is_empty() {
            return Err(VehicleError::Empty { at: self.nowhere() });
        }
        parser.root(root)
    }

    fn unknown(
        &self,
        path: String,
        key_span: Range<usize>,
        kind: &'static str,
        table: &str,
        allowed: &[&str],
    ) -> VehicleError {
        let key = path.rsplit('.').next().unwrap_or(&path).to_string();
        let candidates: &[&str] = if table.is_empty() {
            &ROOT_KEYS
        } else {
            allowed
        };
        let hint = suggestion(&key, table, candidates);
        let listed = if table.is_empty() {
            format!("the tables {}", table_list())
        } else if table == "actuators" {
            let t: Vec<String> = allowed.iter().map(|a| format!("[actuators.{a}]")).collect();
            format!("the tables {}", t.join(", "))
        } else {
            allowed.join(", ")
        };
        let place = if table.is_empty() {
            "at the top level".to_string()
        } else {
            format!("in [{table}]")
        };
        VehicleError::UnknownField {
            at: self.at(key_span),
            path,
            kind,
            allowed: format!("allowed {place}: {listed}{hint}"),
        }
    }

    /// Check that every key of `table` is in `allowed`.
    fn only_keys(
        &self,
        table_path: &str,
        table: &DeTable<'_>,
        allowed: &[&str],
    ) -> Result<(), VehicleError> {
        for (k, _) in entries(table) {
            let key = k.get_ref().as_ref();
            if !allowed.contains(&key) {
                return Err(self.unknown(
                    format!("{table_path}.{key}"),
                    k.span(),
                    "field",
                    table_path,
                    allowed,
                ));
            }
        }
        Ok(())
    }

    /// The sub-table `name` of `parent`, required.
    fn table<'a, 'i>(
        &self,
        parent: &'a DeTable<'i>,
        parent_path: &str,
        name: &str,
        holds: &str,
    ) -> Result<(&'a DeTable<'i>, Range<usize>), VehicleError> {
        let path = if parent_path.is_empty() {
            name.to_string()
        } else {
            format!("{parent_path}.{name}")
        };
        match find(parent, name) {
            None => Err(VehicleError::MissingField {
                at: self.nowhere(),
                path: path.clone(),
                kind: "table",
                expected: format!("add a [{path}] table with {holds}"),
            }),
            Some((k, v)) => match v.get_ref() {
                DeValue::Table(t) => Ok((t, k.span())),
                other => Err(VehicleError::WrongType {
                    at: self.at(v.span()),
                    path: path.clone(),
                    expected: format!("a table [{path}] holding {holds}"),
                    found: type_name(other).to_string(),
                }),
            },
        }
    }

    fn root(&self, root: &DeTable<'_>) -> Result<VehicleDocument, VehicleError> {
        for (k, v) in entries(root) {
            let key = k.get_ref().as_ref();
            if !ROOT_KEYS.contains(&key) {
                let kind = if matches!(v.get_ref(), DeValue::Table(_)) {
                    "table"
                } else {
                    "field"
                };
                return Err(self.unknown(key.to_string(), k.span(), kind, "", &TABLES));
            }
        }
        let mut fields: Vec<(usize, FieldInfo)> = Vec::new();

        // [vehicle]
        let (vt, vspan) = self.table(root, "", "vehicle", "name, description, reference")?;
        self.only_keys("vehicle", vt, &VEHICLE_KEYS)?;
        let name = match self.text(vt, "vehicle", "name")? {
            Some((name, span)) => {
                if name.trim().is_empty() {
                    return Err(VehicleError::OutOfRange {
                        at: self.at(span),
                        path: "vehicle.name".into(),
                        written: name,
                        allowed: "the name must not be empty".into(),
                    });
                }
                name
            }
            None => {
                return Err(VehicleError::MissingField {
                    at: self.at(vspan),
                    path: "vehicle.name".into(),
                    kind: "field",
                    expected: "name = \"...\" (a short identifier for the vehicle)".into(),
                })
            }
        };
        let description = self
            .text(vt, "vehicle", "description")?
            .map(|t| t.0)
            .unwrap_or_default();
        let reference = self
            .text(vt, "vehicle", "reference")?
            .map(|t| t.0)
            .unwrap_or_default();

        // [environment]
        let (et, espan) = self.table(root, "", "environment", "g, rho")?;
        let env = self.quantities(et, espan, "environment", &ENVIRONMENT, &mut fields)?;
        let environment = Environment {
            g: env[0],
            rho: env[1],
        };

        // [mass]
        let (mt, mspan) = self.table(root, "", "mass", &keys_of(&MASS).join(", "))?;
        let m = self.quantities(mt, mspan, "mass", &MASS, &mut fields)?;
        let mass = MassProperties {
            m: [m[0], m[1], m[2]],
            movable: m[3],
            rp_fixed: [m[4], m[5]],
            mw_rw: [m[6], m[7], m[8]],
            inertia: [m[9], m[10], m[11]],
        };

        // [hydrodynamics]
        let (ht, hspan) = self.table(
            root,
            "",
            "hydrodynamics",
            "form = \"dimensionless\" or \"dimensional\" and its coefficients",
        )?;
        let (hydro_form, hydro) = self.hydrodynamics(ht, hspan, &environment, &mut fields)?;

        // [actuators.*]
        let (at, _) = self.table(
            root,
            "",
            "actuators",
            "the tables [actuators.m0], [actuators.rp1], [actuators.tail]",
        )?;
        for (k, v) in entries(at) {
            let key = k.get_ref().as_ref();
            if !ACTUATOR_NAMES.contains(&key) {
                let kind = if matches!(v.get_ref(), DeValue::Table(_)) {
                    "table"
                } else {
                    "field"
                };
                return Err(self.unknown(
                    format!("actuators.{key}"),
                    k.span(),
                    kind,
                    "actuators",
                    &ACTUATOR_NAMES,
                ));
            }
        }
        let m0 = self.actuator(at, &ACTUATORS[0], &mut fields)?;
        let r_p1 = self.actuator(at, &ACTUATORS[1], &mut fields)?;
        let tail = self.actuator(at, &ACTUATORS[2], &mut fields)?;

        // [energy] (optional; absent fields take the assumed defaults) and [limits]
        // (optional; absent fields are not known)
        let energy = match self.optional_table(root, "energy", &ENERGY)? {
            Some(t) => self.energy(t, &mut fields)?,
            None => EnergyModel::default(),
        };
        let limits = match self.optional_table(root, "limits", &LIMITS)? {
            Some(t) => self.limits(t, &mut fields)?,
            None => OperatingLimits::default(),
        };

        fields.sort_by_key(|(start, _)| *start);
        let vehicle = Vehicle {
            name,
            description,
            mass,
            environment,
            hydro,
            actuators: Actuators { m0, r_p1, tail },
            energy,
            limits,
            fields: fields.iter().map(|(_, f)| f.clone()).collect(),
        };
        let mut warnings = self.warnings.take();
        match vehicle.validate() {
            Err(e) => return Err(self.invalid(e, hydro_form, &fields)),
            // the hydrodynamic coefficients were checked in the file's own form, above
            Ok(unusual) => warnings.extend(
                unusual
                    .into_iter()
                    .filter(|u| !u.path.starts_with("hydrodynamics."))
                    .map(|u| {
                        let (at, written) = self.where_is(u.path, &fields);
                        VehicleWarning { at, path: u.path.to_string(), written, usual: u.usual }
                    }),
            ),
        }
        warnings.sort_by_key(|w| w.at.line);
        Ok(VehicleDocument {
            vehicle,
            reference,
            hydro_form,
            warnings,
        })
    }

    /// The location and written text of the field at `path` (the table's location if the
    /// field is absent from the file, e.g. an actuator's optional `time_constant`).
    fn where_is(&self, path: &str, fields: &[(usize, FieldInfo)]) -> (Location, String) {
        match fields.iter().find(|(_, f)| f.path == path) {
            Some((start, f)) => (self.at(*start..*start), f.written.clone()),
            None => {
                let table = path.rsplit_once('.').map_or(path, |(t, _)| t);
                match fields.iter().find(|(_, f)| f.path.starts_with(&format!("{table}."))) {
                    Some((start, _)) => (self.at(*start..*start), String::new()),
                    None => (self.nowhere(), String::new()),
                }
            }
        }
    }

    /// A [`Vehicle::validate`] failure, located at the file field it is about. In the
    /// dimensionless form, a coefficient K = ½ρS·C is reported at its C.
    fn invalid(&self, e: ValidationError, form: HydroForm, fields: &[(usize, FieldInfo)]) -> VehicleError {
        let (path, problem) = match (form, e.path.strip_prefix("hydrodynamics.")) {
            (HydroForm::Dimensionless, Some(key)) => {
                let i = HYDRO_DIMENSIONAL.iter().position(|s| s.key == key).unwrap_or(0);
                let c = HYDRO_DIMENSIONLESS[i + 1].key;
                let derived = HYDRO_DERIVED[i];
                (
                    format!("hydrodynamics.{c}"),
                    Problem::Derived { derived, value: e.value, unit: e.unit, problem: Box::new(e.problem) },
                )
            }
            _ => (e.path.to_string(), e.problem),
        };
        let (at, written) = self.where_is(&path, fields);
        VehicleError::Implausible { at, path, written, problem: Box::new(problem) }
    }

    /// An optional string field of `[vehicle]`.
    fn text(
        &self,
        table: &DeTable<'_>,
        table_path: &str,
        key: &str,
    ) -> Result<Option<(String, Range<usize>)>, VehicleError> {
        match find(table, key) {
            None => Ok(None),
            Some((_, v)) => match v.get_ref() {
                DeValue::String(s) => Ok(Some((s.to_string(), v.span()))),
                other => Err(VehicleError::WrongType {
                    at: self.at(v.span()),
                    path: format!("{table_path}.{key}"),
                    expected: "a string".into(),
                    found: type_name(other).to_string(),
                }),
            },
        }
    }

    /// Read every field of `specs` from `table` (all required, no others allowed).
    fn quantities(
        &self,
        table: &DeTable<'_>,
        table_span: Range<usize>,
        table_path: &str,
        specs: &[Spec],
        fields: &mut Vec<(usize, FieldInfo)>,
    ) -> Result<Vec<f64>, VehicleError> {
        self.only_keys(table_path, table, &keys_of(specs))?;
        let mut values = Vec::with_capacity(specs.len());
        for spec in specs {
            let read = self.required(table, table_span.clone(), table_path, spec)?;
            values.push(read.si);
            fields.push((read.key_start, read.info));
        }
        Ok(values)
    }

    fn required(
        &self,
        table: &DeTable<'_>,
        table_span: Range<usize>,
        table_path: &str,
        spec: &Spec,
    ) -> Result<Read, VehicleError> {
        match self.optional(table, table_path, spec)? {
            Some(read) => Ok(read),
            None => Err(VehicleError::MissingField {
                at: self.at(table_span),
                path: format!("{table_path}.{}", spec.key),
                kind: "field",
                expected: format!(
                    "{} ({}, e.g. {} = \"{}\") in [{table_path}]",
                    spec.description,
                    article(spec.dim),
                    spec.key,
                    example(spec.dim)
                ),
            }),
        }
    }

    fn optional(
        &self,
        table: &DeTable<'_>,
        table_path: &str,
        spec: &Spec,
    ) -> Result<Option<Read>, VehicleError> {
        let Some((k, v)) = find(table, spec.key) else {
            return Ok(None);
        };
        let path = format!("{table_path}.{}", spec.key);
        let (written, value_span, provenance, note) = match v.get_ref() {
            DeValue::Table(t) => self.value_table(t, &path, v.span(), spec.dim)?,
            other => {
                let w = self.scalar(other, v.span(), &path, spec.dim)?;
                (w, v.span(), Provenance::Unspecified, String::new())
            }
        };
        let si = units::parse_quantity(&written, spec.dim).map_err(|error| VehicleError::Unit {
            at: self.at(value_span.clone()),
            path: path.clone(),
            error: Box::new(error),
        })?;
        let bad = match spec.rule {
            Rule::Any => None,
            Rule::Positive if si <= 0.0 => Some("must be greater than 0"),
            Rule::NonNegative if si < 0.0 => Some("must be 0 or greater"),
            _ => None,
        };
        if let Some(allowed) = bad {
            let allowed = match spec.key {
                "rate_limit" => format!("{allowed} (leave rate_limit out for an unlimited rate)"),
                "time_constant" => format!("{allowed} (0 or absent: an ideal actuator)"),
                _ => format!("{allowed} ({})", spec.description),
            };
            return Err(VehicleError::OutOfRange {
                at: self.at(value_span),
                path,
                written,
                allowed,
            });
        }
        if let Some(b) = spec.bound {
            let b = Bound { unit: spec.dim.si_unit(), ..b };
            if !b.contains(si) {
                return Err(VehicleError::Implausible {
                    at: self.at(value_span),
                    path,
                    written,
                    problem: Box::new(Problem::OutOfBounds { bound: b, subnormal: si.is_subnormal() }),
                });
            }
            if !b.usual(si) {
                self.warnings.borrow_mut().push(VehicleWarning {
                    at: self.at(value_span.clone()),
                    path: path.clone(),
                    written: written.clone(),
                    usual: validate::usual_text(&b),
                });
            }
        }
        Ok(Some(Read {
            si,
            key_start: k.span().start,
            info: FieldInfo {
                path,
                symbol: spec.key.to_string(),
                written,
                si_value: si,
                si_unit: spec.dim.si_unit(),
                provenance,
                note,
                description: spec.description,
            },
        }))
    }

    /// A string or number value: its text as written.
    fn scalar(
        &self,
        v: &DeValue<'_>,
        span: Range<usize>,
        path: &str,
        dim: Dimension,
    ) -> Result<String, VehicleError> {
        match v {
            DeValue::String(s) => Ok(s.to_string()),
            DeValue::Integer(_) | DeValue::Float(_) => {
                let lit = self.literal(span.clone());
                if dim != Dimension::DIMENSIONLESS {
                    return Err(VehicleError::BareNumber {
                        at: self.at(span),
                        path: path.to_string(),
                        written: lit,
                        expected: dim,
                    });
                }
                // A TOML number for a dimensionless value: normalise the literal so that
                // parse_quantity reads it (underscores, hex integers, inf/nan).
                let value = match v {
                    DeValue::Integer(i) => {
                        i64::from_str_radix(&i.as_str().replace('_', ""), i.radix())
                            .map(|x| x as f64)
                            .unwrap_or(f64::NAN)
                    }
                    DeValue::Float(f) => f
                        .as_str()
                        .replace('_', "")
                        .parse::<f64>()
                        .unwrap_or(f64::NAN),
                    _ => f64::NAN,
                };
                if value.is_finite() {
                    // Keep the file's spelling when it reads back to the same number.
                    if lit.parse::<f64>().ok() == Some(value) {
                        Ok(lit)
                    } else {
                        Ok(format!("{value}"))
                    }
                } else {
                    Err(VehicleError::Unit {
                        at: self.at(span),
                        path: path.to_string(),
                        error: Box::new(UnitError::NonFinite { text: lit }),
                    })
                }
            }
            other => Err(VehicleError::WrongType {
                at: self.at(span),
                path: path.to_string(),
                expected: QUANTITY_EXPECTED.to_string(),
                found: type_name(other).to_string(),
            }),
        }
    }

    /// `{ value = "...", provenance = "...", note = "..." }`.
    fn value_table(
        &self,
        t: &DeTable<'_>,
        path: &str,
        span: Range<usize>,
        dim: Dimension,
    ) -> Result<(String, Range<usize>, Provenance, String), VehicleError> {
        for (k, _) in entries(t) {
            let key = k.get_ref().as_ref();
            if !VALUE_KEYS.contains(&key) {
                let hint = suggestion(key, "", &VALUE_KEYS);
                return Err(VehicleError::UnknownField {
                    at: self.at(k.span()),
                    path: format!("{path}.{key}"),
                    kind: "field",
                    allowed: format!("a value table takes: value, provenance, note{hint}"),
                });
            }
        }
        let (written, vspan) = match find(t, "value") {
            None => {
                return Err(VehicleError::MissingField {
                    at: self.at(span),
                    path: format!("{path}.value"),
                    kind: "field",
                    expected: format!(
                        "the table needs value = \"{}\" (provenance and note are optional)",
                        example(dim)
                    ),
                })
            }
            Some((_, v)) => match v.get_ref() {
                DeValue::Table(_) => {
                    return Err(VehicleError::WrongType {
                        at: self.at(v.span()),
                        path: format!("{path}.value"),
                        expected: "a quantity with its unit as a string (e.g. \"3.88 kg\")".into(),
                        found: "a table".into(),
                    })
                }
                other => (
                    self.scalar(other, v.span(), &format!("{path}.value"), dim)?,
                    v.span(),
                ),
            },
        };
        let provenance = match find(t, "provenance") {
            None => Provenance::Unspecified,
            Some((_, v)) => match v.get_ref() {
                DeValue::String(s) => {
                    Provenance::from_file(s).ok_or_else(|| VehicleError::UnknownProvenance {
                        at: self.at(v.span()),
                        path: format!("{path}.provenance"),
                        written: s.to_string(),
                    })?
                }
                other => {
                    return Err(VehicleError::WrongType {
                        at: self.at(v.span()),
                        path: format!("{path}.provenance"),
                        expected: format!(
                            "a string, one of: {}",
                            Provenance::FILE_SPELLINGS.join(", ")
                        ),
                        found: type_name(other).to_string(),
                    })
                }
            },
        };
        let note = match find(t, "note") {
            None => String::new(),
            Some((_, v)) => match v.get_ref() {
                DeValue::String(s) => s.to_string(),
                other => {
                    return Err(VehicleError::WrongType {
                        at: self.at(v.span()),
                        path: format!("{path}.note"),
                        expected: "a string".into(),
                        found: type_name(other).to_string(),
                    })
                }
            },
        };
        Ok((written, vspan, provenance, note))
    }

    fn hydrodynamics(
        &self,
        table: &DeTable<'_>,
        table_span: Range<usize>,
        env: &Environment,
        fields: &mut Vec<(usize, FieldInfo)>,
    ) -> Result<(HydroForm, Hydrodynamics), VehicleError> {
        let form = match find(table, "form") {
            None => {
                return Err(VehicleError::MissingField {
                    at: self.at(table_span),
                    path: "hydrodynamics.form".into(),
                    kind: "field",
                    expected: "form = \"dimensionless\" (S and the C coefficients of eqs 3.9–3.14) or form = \"dimensional\" (the K coefficients, force = K·V²)".into(),
                })
            }
            Some((_, v)) => match v.get_ref() {
                DeValue::String(s) if s.as_ref() == "dimensionless" => HydroForm::Dimensionless,
                DeValue::String(s) if s.as_ref() == "dimensional" => HydroForm::Dimensional,
                DeValue::String(s) => {
                    return Err(VehicleError::OutOfRange {
                        at: self.at(v.span()),
                        path: "hydrodynamics.form".into(),
                        written: s.to_string(),
                        allowed: "must be \"dimensionless\" or \"dimensional\"".into(),
                    })
                }
                other => {
                    return Err(VehicleError::WrongType {
                        at: self.at(v.span()),
                        path: "hydrodynamics.form".into(),
                        expected: "the string \"dimensionless\" or \"dimensional\"".into(),
                        found: type_name(other).to_string(),
                    })
                }
            },
        };
        let (specs, other_specs, other_name): (&[Spec], &[Spec], &'static str) = match form {
            HydroForm::Dimensionless => (&HYDRO_DIMENSIONLESS, &HYDRO_DIMENSIONAL, "dimensional"),
            HydroForm::Dimensional => (&HYDRO_DIMENSIONAL, &HYDRO_DIMENSIONLESS, "dimensionless"),
        };
        let mut allowed = vec!["form"];
        allowed.extend(keys_of(specs));
        for (k, _) in entries(table) {
            let key = k.get_ref().as_ref();
            if allowed.contains(&key) {
                continue;
            }
            if other_specs.iter().any(|s| s.key == key) {
                return Err(VehicleError::OtherForm {
                    at: self.at(k.span()),
                    path: format!("hydrodynamics.{key}"),
                    form: form.as_str(),
                    other: other_name,
                    allowed: keys_of(specs).join(", "),
                });
            }
            return Err(self.unknown(
                format!("hydrodynamics.{key}"),
                k.span(),
                "field",
                "hydrodynamics",
                &allowed,
            ));
        }
        let mut c = Vec::with_capacity(specs.len());
        for spec in specs {
            let read = self.required(table, table_span.clone(), "hydrodynamics", spec)?;
            c.push(read.si);
            fields.push((read.key_start, read.info));
        }
        let hydro = match form {
            // K = ½ρS·C (eqs 3.9–3.14 written as force = K·V²).
            HydroForm::Dimensionless => {
                let h = 0.5 * env.rho * c[0];
                Hydrodynamics {
                    k_d0: h * c[1],
                    k_d_alpha: h * c[2],
                    k_d_delta: h * c[3],
                    k_s_beta: h * c[4],
                    k_s_delta: h * c[5],
                    k_l0: h * c[6],
                    k_l_alpha: h * c[7],
                    k_m0: h * c[8],
                    k_mp_alpha: h * c[9],
                    k_mr_beta: h * c[10],
                    k_my_beta: h * c[11],
                    k_my_delta: h * c[12],
                    k_q: [h * c[13], h * c[14], h * c[15]],
                }
            }
            HydroForm::Dimensional => Hydrodynamics {
                k_d0: c[0],
                k_d_alpha: c[1],
                k_d_delta: c[2],
                k_s_beta: c[3],
                k_s_delta: c[4],
                k_l0: c[5],
                k_l_alpha: c[6],
                k_m0: c[7],
                k_mp_alpha: c[8],
                k_mr_beta: c[9],
                k_my_beta: c[10],
                k_my_delta: c[11],
                k_q: [c[12], c[13], c[14]],
            },
        };
        Ok((form, hydro))
    }

    /// The `[energy]` table: every field optional, defaults from [`EnergyModel::default`].
    fn energy(&self, table: &DeTable<'_>, fields: &mut Vec<(usize, FieldInfo)>) -> Result<EnergyModel, VehicleError> {
        self.only_keys("energy", table, &keys_of(&ENERGY))?;
        let mut e = EnergyModel::default();
        for spec in &ENERGY {
            let Some(read) = self.optional(table, "energy", spec)? else { continue };
            let slot = match spec.key {
                "pump" => &mut e.pump,
                "pump_per_depth" => &mut e.pump_per_depth,
                "movable_mass" => &mut e.movable_mass,
                "servo_power" => &mut e.servo_power,
                "hotel_power" => &mut e.hotel_power,
                "surface_speed" => &mut e.surface_speed,
                _ => &mut e.surface_power,
            };
            *slot = read.si;
            fields.push((read.key_start, read.info));
        }
        Ok(e)
    }

    /// The optional top-level table `name` holding the fields `specs`: `None` if absent, an
    /// error if `name` is not a table.
    fn optional_table<'a, 'i>(&self, root: &'a DeTable<'i>, name: &str, specs: &[Spec]) -> Result<Option<&'a DeTable<'i>>, VehicleError> {
        match find(root, name) {
            None => Ok(None),
            Some((_, v)) => match v.get_ref() {
                DeValue::Table(t) => Ok(Some(t)),
                other => Err(VehicleError::WrongType {
                    at: self.at(v.span()),
                    path: name.into(),
                    expected: format!("a table [{name}] holding {}", keys_of(specs).join(", ")),
                    found: type_name(other).to_string(),
                }),
            },
        }
    }

    fn limits(&self, table: &DeTable<'_>, fields: &mut Vec<(usize, FieldInfo)>) -> Result<OperatingLimits, VehicleError> {
        self.only_keys("limits", table, &keys_of(&LIMITS))?;
        let mut l = OperatingLimits::default();
        for spec in &LIMITS {
            let Some(read) = self.optional(table, "limits", spec)? else { continue };
            let slot = match spec.key {
                "depth_rating" => &mut l.depth_rating,
                _ => &mut l.fitted_alpha_max,
            };
            *slot = Some(read.si);
            fields.push((read.key_start, read.info));
        }
        Ok(l)
    }

    fn actuator(
        &self,
        actuators: &DeTable<'_>,
        spec: &ActuatorSpec,
        fields: &mut Vec<(usize, FieldInfo)>,
    ) -> Result<Actuator, VehicleError> {
        let path = format!("actuators.{}", spec.name);
        let (t, tspan) = self.table(
            actuators,
            "actuators",
            spec.name,
            "min, max and optionally rate_limit, time_constant",
        )?;
        self.only_keys(&path, t, &ACTUATOR_KEYS)?;
        let min = self.required(t, tspan.clone(), &path, &spec.min)?;
        let max = self.required(t, tspan.clone(), &path, &spec.max)?;
        let rate = self.optional(t, &path, &spec.rate_limit)?;
        let tau = self.optional(t, &path, &spec.time_constant)?;
        if min.si > max.si {
            return Err(VehicleError::Inconsistent {
                at: self.at(min.key_start..min.key_start),
                path: path.clone(),
                message: format!(
                    "min = \"{}\" is greater than max = \"{}\"; the range needs min ≤ max",
                    min.info.written, max.info.written
                ),
            });
        }
        let time_constant = tau.as_ref().map_or(0.0, |r| r.si);
        if let Some(rate) = &rate {
            if time_constant == 0.0 {
                return Err(VehicleError::Inconsistent {
                    at: self.at(rate.key_start..rate.key_start),
                    path: format!("{path}.rate_limit"),
                    message: format!(
                        "rate_limit = \"{}\" is given but the actuator is ideal (time_constant {}): an ideal actuator follows its command at once and cannot be rate-limited; give time_constant > 0 (e.g. time_constant = \"0.1 s\") or remove rate_limit",
                        rate.info.written,
                        if tau.is_some() { "= 0" } else { "absent" }
                    ),
                });
            }
        }
        let actuator = Actuator {
            min: min.si,
            max: max.si,
            rate_limit: rate.as_ref().map_or(f64::INFINITY, |r| r.si),
            time_constant,
        };
        for read in [Some(min), Some(max), rate, tau].into_iter().flatten() {
            fields.push((read.key_start, read.info));
        }
        Ok(actuator)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINI: &str = include_str!("../../../vehicles/miniature-glider.toml");

    #[test]
    fn miniature_glider_converts_to_dimensional() {
        let v = parse_vehicle(MINI, "builtin:miniature-glider").unwrap();
        // K_D0 = ½·1000·0.012·0.45275 = 2.7165 kg/m.
        assert!((v.hydro.k_d0 - 2.7165).abs() < 1e-12, "{}", v.hydro.k_d0);
        assert!((v.hydro.k_q[1] - 0.5 * 1000.0 * 0.012 * -0.5).abs() < 1e-12);
        assert_eq!(v.mass.m, [3.88, 9.9, 5.32]);
        assert_eq!(v.mass.movable, 0.8);
        assert_eq!(v.mass.mw_rw[2], 0.006);
        assert_eq!(v.environment.g, 9.8);
    }

    #[test]
    fn fields_are_in_file_order_and_complete() {
        let v = parse_vehicle(MINI, "x").unwrap();
        let paths: Vec<&str> = v.fields.iter().map(|f| f.path.as_str()).collect();
        assert_eq!(paths[0], "environment.g");
        assert_eq!(paths[2], "mass.m1");
        let pos = |p: &str| paths.iter().position(|q| *q == p).unwrap();
        assert!(pos("mass.J3") < pos("hydrodynamics.S"));
        assert!(pos("hydrodynamics.Kq3") < pos("actuators.m0.min"));
        // 2 environment + 12 mass + 16 hydrodynamics + actuators (2..4 each).
        assert!(v.fields.len() >= 2 + 12 + 16 + 6);
        let m1 = &v.fields[pos("mass.m1")];
        assert_eq!(m1.symbol, "m1");
        assert_eq!(m1.written, "3.88 kg");
        assert_eq!(m1.si_unit, "kg");
        assert_eq!(m1.provenance, Provenance::Printed);
    }

    #[test]
    fn line_numbers_are_one_based() {
        let src = "[vehicle]\nname = \"x\"\n\n[environment]\ng = \"-9.8 m/s^2\"\n";
        let e = parse_vehicle(src, "f.toml").unwrap_err();
        assert_eq!(e.line(), Some(5), "{e}");
        assert_eq!(e.path(), Some("environment.g"));
        assert!(e.to_string().starts_with("f.toml:5: environment.g"), "{e}");
    }

    #[test]
    fn garbage_never_panics() {
        let mut state = 0x1234_5678_9abc_def0_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let lines: Vec<&str> = MINI.lines().collect();
        for _ in 0..300 {
            // Drop, duplicate and mangle lines of a valid file.
            let mut text = String::new();
            for line in &lines {
                match next() % 23 {
                    0 => {}
                    1 => {
                        text.push_str(line);
                        text.push('\n');
                        text.push_str(line);
                    }
                    2 => text.push_str(&line.replace('"', "")),
                    3 => text.push_str(&line.replace("kg", "cm")),
                    4 => text.push_str(&line.replace('=', "")),
                    5 => text.push_str(&line.replace('[', "")),
                    _ => text.push_str(line),
                }
                text.push('\n');
            }
            if let Err(e) = parse_vehicle(&text, "fuzz") {
                assert!(e.to_string().starts_with("fuzz"), "{e}");
            }
        }
    }
}
