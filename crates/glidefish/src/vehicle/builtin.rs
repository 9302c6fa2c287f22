//! The built-in vehicles: the files under `vehicles/` compiled into the library.
//!
//! | name | what |
//! |---|---|
//! | `miniature-glider` | lab miniature underwater glider, large wings (Table 5.1, unrounded CFD of §3.2.2) |
//! | `miniature-glider-small-wings` | the same body with the small wings of §3.2.2 |
//! | `grace` | gliding robotic fish "Grace" (Table 7.1) |
//!
//! ```
//! let v = glidefish::vehicle::builtin::load("miniature-glider").unwrap();
//! assert_eq!(v.mass.m[0], 3.88);
//! ```

use super::file::Location;
use super::{parse_vehicle, Vehicle, VehicleError};

/// (name, file text), in the order `glidefish vehicle list` shows them.
const BUILTIN: [(&str, &str); 3] = [
    (
        "miniature-glider",
        include_str!("../../vehicles/miniature-glider.toml"),
    ),
    (
        "miniature-glider-small-wings",
        include_str!("../../vehicles/miniature-glider-small-wings.toml"),
    ),
    ("grace", include_str!("../../vehicles/grace.toml")),
];

const NAMES: [&str; 3] = [BUILTIN[0].0, BUILTIN[1].0, BUILTIN[2].0];

/// Names of the built-in vehicles.
pub fn names() -> &'static [&'static str] {
    &NAMES
}

/// The TOML text of a built-in vehicle.
pub fn source(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, s)| *s)
}

/// The origin string used in messages for a built-in vehicle: `builtin:NAME`.
pub fn origin(name: &str) -> String {
    format!("builtin:{name}")
}

/// Parse a built-in vehicle; [`VehicleError::UnknownBuiltin`] (listing the built-ins) if there
/// is none of that name.
pub fn load(name: &str) -> Result<Vehicle, VehicleError> {
    let s = source(name).ok_or_else(|| VehicleError::UnknownBuiltin {
        at: Location { origin: origin(name), line: None },
        name: name.to_string(),
        known: names().to_vec(),
    })?;
    parse_vehicle(s, &origin(name))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::Provenance;

    #[test]
    fn every_builtin_parses() {
        for name in names() {
            let v = load(name).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(&v.name, name, "file name and [vehicle] name agree");
            assert!(!v.description.is_empty());
            // Every value in a built-in file states where it comes from.
            for f in &v.fields {
                assert_ne!(f.provenance, Provenance::Unspecified, "{name}: {}", f.path);
                assert!(!f.note.is_empty(), "{name}: {} has no note", f.path);
            }
        }
        let e = load("no-such-vehicle").unwrap_err();
        assert_eq!(e.to_string(), "no built-in vehicle `no-such-vehicle`; built-in vehicles: miniature-glider, miniature-glider-small-wings, grace");
    }

    #[test]
    fn miniature_glider_numbers() {
        let v = load("miniature-glider").unwrap();
        // K_D0 = ½·1000·0.012·0.45275 = 2.7165 kg/m.
        assert!((v.hydro.k_d0 - 2.7165).abs() < 1e-12);
        assert!((v.hydro.k_l_alpha - 0.5 * 1000.0 * 0.012 * 19.5777).abs() < 1e-12);
        assert!((v.hydro.k_m0 - 0.5 * 1000.0 * 0.012 * 0.0075719).abs() < 1e-15);
        assert_eq!(v.mass_matrix_diag(), [3.88 + 0.8, 9.9 + 0.8, 5.32 + 0.8]);
        assert_eq!(v.actuators.tail.time_constant, 0.0);
        assert_eq!(v.actuators.tail.rate_limit, f64::INFINITY);
        assert!((v.actuators.tail.max - 60f64.to_radians()).abs() < 1e-15);
    }

    #[test]
    fn grace_numbers() {
        let v = load("grace").unwrap();
        assert_eq!(v.mass.m, [8.0, 19.8, 10.8]);
        assert!((v.hydro.k_s_beta - 0.5 * 1000.0 * 0.019 * -2.0).abs() < 1e-12);
        assert!((v.actuators.tail.time_constant - 0.01).abs() < 1e-15);
        assert!(v.actuators.tail.has_lag());
    }
}
