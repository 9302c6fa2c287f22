//! `glidefish.Vehicle`: a validated vehicle and the text of its file. Attributes are the
//! file's fields in SI; `replace(**fields)` edits the text with the library's writer
//! (`vehicle::writer::update_vehicle_source`) and parses it again, so a modified copy is
//! checked exactly as a file would be.

use glidefish::vehicle::file::{parse_vehicle_document, VehicleDocument};
use glidefish::vehicle::writer::{update_vehicle_source, FieldUpdate};
use glidefish::vehicle::{builtin, FieldInfo};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::convert::{dimension_of, quantity};
use crate::errors::bad;
use crate::steady;

/// A vehicle (SI inside), built in or read from a TOML vehicle file (docs/vehicle-file.md).
#[pyclass(module = "glidefish", frozen)]
pub struct Vehicle {
    pub source: String,
    pub origin: String,
    pub doc: VehicleDocument,
}

impl Vehicle {
    pub fn parse(source: String, origin: String) -> PyResult<Self> {
        let doc = parse_vehicle_document(&source, &origin).map_err(|e| bad(e.to_string()))?;
        Ok(Vehicle { source, origin, doc })
    }

    pub fn vehicle(&self) -> &glidefish::Vehicle {
        &self.doc.vehicle
    }

    /// The field a Python name means: a dotted path (`"mass.mw_rw3"`), the path with `__`
    /// for the dots (`mass__mw_rw3`, usable as a keyword), or a key that only one field has
    /// (`mw_rw3`, `CD0`).
    pub fn field(&self, name: &str) -> PyResult<&FieldInfo> {
        let fields = &self.doc.vehicle.fields;
        let path = name.replace("__", ".");
        if let Some(f) = fields.iter().find(|f| f.path == path) {
            return Ok(f);
        }
        let by_symbol: Vec<&FieldInfo> = fields.iter().filter(|f| f.symbol == name).collect();
        match by_symbol.as_slice() {
            [f] => Ok(f),
            [] => Err(bad(format!(
                "{name}: the vehicle has no such field; fields: {}",
                fields.iter().map(|f| f.path.as_str()).collect::<Vec<_>>().join(", ")
            ))),
            many => Err(bad(format!(
                "{name}: several fields have this key ({}); name one by its path with __ for the dots, e.g. {}",
                many.iter().map(|f| f.path.as_str()).collect::<Vec<_>>().join(", "),
                many[0].path.replace('.', "__")
            ))),
        }
    }
}

#[pymethods]
impl Vehicle {
    /// The built-in vehicle `name` (see `Vehicle.builtin_names()`).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        let source = builtin::source(name).ok_or_else(|| bad(format!("name: no built-in vehicle \"{name}\"; built-in vehicles: {}", builtin::names().join(", "))))?;
        Vehicle::parse(source.to_string(), builtin::origin(name))
    }

    /// The names of the built-in vehicles.
    #[staticmethod]
    fn builtin_names() -> Vec<&'static str> {
        builtin::names().to_vec()
    }

    /// Read a vehicle file (TOML, at most 16 MiB).
    #[staticmethod]
    fn from_file(path: std::path::PathBuf) -> PyResult<Self> {
        let text = glidefish::files::input::read_text(&path).map_err(|e| bad(format!("path: {e}")))?;
        Vehicle::parse(text, path.display().to_string())
    }

    /// A vehicle from the text of a vehicle file; `origin` names it in messages.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_toml(text: String, origin: &str) -> PyResult<Self> {
        Vehicle::parse(text, origin.to_string())
    }

    /// A built-in name or a vehicle file path (as the CLI's `--vehicle`).
    #[staticmethod]
    fn resolve(name_or_path: &str) -> PyResult<Self> {
        if builtin::source(name_or_path).is_some() {
            return Vehicle::builtin(name_or_path);
        }
        if std::path::Path::new(name_or_path).exists() {
            return Vehicle::from_file(name_or_path.into());
        }
        Err(bad(format!("vehicle: no vehicle file `{name_or_path}` and no built-in vehicle of that name; built-in vehicles: {}", builtin::names().join(", "))))
    }

    /// The vehicle file's text (comments and provenance kept).
    fn to_toml(&self) -> String {
        self.source.clone()
    }

    /// A modified copy: `replace(mw_rw3=0.0061, CD0="0.5", mass__m1="3.9kg")`. A value is a
    /// number in the field's SI unit or a string with a unit; the copy is validated as a
    /// vehicle file is (a value outside its hard bound is a `ValueError` naming the field).
    #[pyo3(signature = (**fields))]
    fn replace(&self, fields: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut updates = Vec::new();
        if let Some(fields) = fields {
            for (k, v) in fields.iter() {
                let name: String = k.extract()?;
                let f = self.field(&name)?;
                let dim = dimension_of(f.si_unit).ok_or_else(|| bad(format!("{}: unit {} not known", f.path, f.si_unit)))?;
                let si_value = quantity(&f.path, &v, dim)?;
                updates.push(FieldUpdate { path: f.path.clone(), si_value, note: "set by Vehicle.replace".into() });
            }
        }
        let source = update_vehicle_source(&self.source, &self.origin, &updates).map_err(|e| bad(e.to_string()))?;
        Vehicle::parse(source, format!("{} (replaced)", self.origin))
    }

    #[getter]
    fn name(&self) -> String {
        self.doc.vehicle.name.clone()
    }

    #[getter]
    fn description(&self) -> String {
        self.doc.vehicle.description.clone()
    }

    /// Where the vehicle came from (`builtin:NAME` or the path).
    #[getter]
    fn origin(&self) -> String {
        self.origin.clone()
    }

    /// Every field's SI value by dotted path (`{"mass.m1": 3.88, ...}`).
    #[getter]
    fn fields<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for f in &self.doc.vehicle.fields {
            d.set_item(&f.path, f.si_value)?;
        }
        Ok(d)
    }

    /// A field as the file wrote it: path, key, written value, SI value and unit, provenance,
    /// note and description.
    fn info<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyDict>> {
        let f = self.field(name)?;
        let d = PyDict::new(py);
        d.set_item("path", &f.path)?;
        d.set_item("symbol", &f.symbol)?;
        d.set_item("written", &f.written)?;
        d.set_item("si_value", f.si_value)?;
        d.set_item("si_unit", f.si_unit)?;
        d.set_item("provenance", f.provenance.as_str())?;
        d.set_item("note", &f.note)?;
        d.set_item("description", f.description)?;
        Ok(d)
    }

    /// Values inside their hard bounds but outside the usual band, as messages.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.doc.warnings.iter().map(|w| w.to_string()).collect()
    }

    /// A field's SI value by key or `__` path: `v.mw_rw3`, `v.actuators__tail__max`.
    fn __getattr__(&self, name: &str) -> PyResult<f64> {
        if name.starts_with('_') {
            return Err(pyo3::exceptions::PyAttributeError::new_err(name.to_string()));
        }
        self.field(name).map(|f| f.si_value).map_err(|e| pyo3::exceptions::PyAttributeError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        format!("Vehicle({:?}, origin={:?})", self.doc.vehicle.name, self.origin)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Vehicle>().is_ok_and(|o| o.get().source == self.source)
    }

    /// Pickled as its file text (for Dask workers).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let ctor = py.get_type::<Vehicle>().getattr("from_toml")?;
        let me = slf.get();
        Ok((ctor, PyTuple::new(py, [me.source.clone(), me.origin.clone()])?))
    }

    /// A steady glide (§4.1–4.2): `glide(m0=, r_p1=)` forward, or
    /// `glide(glide_angle=, speed=)` inverse. Numbers are SI; strings carry units.
    #[pyo3(signature = (*, m0 = None, r_p1 = None, glide_angle = None, speed = None, damping = "trust-region", max_iterations = None, tolerance = None))]
    #[allow(clippy::too_many_arguments)]
    fn glide(
        &self,
        py: Python<'_>,
        m0: Option<&Bound<'_, PyAny>>,
        r_p1: Option<&Bound<'_, PyAny>>,
        glide_angle: Option<&Bound<'_, PyAny>>,
        speed: Option<&Bound<'_, PyAny>>,
        damping: &str,
        max_iterations: Option<usize>,
        tolerance: Option<f64>,
    ) -> PyResult<steady::GlideResult> {
        let opts = steady::newton_options(damping, max_iterations, tolerance)?;
        steady::glide(py, self.vehicle(), m0, r_p1, glide_angle, speed, &opts)
    }

    /// A steady spiral (§5.1–5.2): `spiral(m0=, r_p1=, tail=)` forward, or
    /// `spiral(curvature=, torsion=, speed=)` inverse (§8.3.1; `turn=-1` for a negative yaw
    /// rate). `as_printed=True` adds the eigenvalues of the recipe (5.24).
    #[pyo3(signature = (*, m0 = None, r_p1 = None, tail = None, curvature = None, torsion = None, speed = None, turn = 1.0, as_printed = false, damping = "trust-region", max_iterations = None, tolerance = None))]
    #[allow(clippy::too_many_arguments)]
    fn spiral(
        &self,
        py: Python<'_>,
        m0: Option<&Bound<'_, PyAny>>,
        r_p1: Option<&Bound<'_, PyAny>>,
        tail: Option<&Bound<'_, PyAny>>,
        curvature: Option<&Bound<'_, PyAny>>,
        torsion: Option<&Bound<'_, PyAny>>,
        speed: Option<&Bound<'_, PyAny>>,
        turn: f64,
        as_printed: bool,
        damping: &str,
        max_iterations: Option<usize>,
        tolerance: Option<f64>,
    ) -> PyResult<steady::SpiralResult> {
        let opts = steady::newton_options(damping, max_iterations, tolerance)?;
        steady::spiral(py, self.vehicle(), steady::SpiralAsk { m0, r_p1, tail, curvature, torsion, speed, turn, as_printed }, &opts)
    }

    /// The 6-DOF model of Chapter 3 for this vehicle.
    fn model(&self) -> crate::model::PyModel {
        crate::model::PyModel::new(self.vehicle())
    }
}
