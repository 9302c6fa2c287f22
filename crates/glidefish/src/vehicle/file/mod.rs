//! The vehicle file: TOML with units and provenance, and its validating parser.
//!
//! The format is documented field by field in `docs/vehicle-file.md`; in short:
//!
//! ```toml
//! [vehicle]
//! name = "miniature-glider"
//! description = "Lab miniature underwater glider (Table 5.1)"
//! reference = "F. Zhang, dissertation, Table 5.1"
//!
//! [environment]
//! g = "9.8 m/s^2"
//! rho = "1000 kg/m^3"
//!
//! [mass]
//! m1 = { value = "3.88 kg", provenance = "printed", note = "Table 5.1" }
//! # ... m2, m3, movable, rp2, rp3, mw_rw1, mw_rw2, mw_rw3, J1, J2, J3
//!
//! [hydrodynamics]
//! form = "dimensionless"          # or "dimensional"
//! S = "0.012 m^2"
//! CD0 = 0.45275
//! # ... CD_alpha, CD_delta, CS_beta, CS_delta, CL0, CL_alpha, CM0, CMP_alpha,
//! #     CMR_beta, CMY_beta, CMY_delta, Kq1, Kq2, Kq3
//!
//! [actuators.m0]
//! min = "-50 g"
//! max = "50 g"
//! rate_limit = "2 g/s"            # optional; needs time_constant > 0
//! time_constant = "0.5 s"         # optional; absent = ideal actuator
//! # [actuators.rp1], [actuators.tail] alike
//! ```
//!
//! Every dimensional value carries its unit. A value is a string (`"3.88 kg"`) or an inline
//! table `{ value = "3.88 kg", provenance = "printed", note = "Table 5.1" }`; dimensionless
//! coefficients may also be plain TOML numbers. The parser walks the TOML document with its
//! byte spans (`toml::de::DeTable`), so every error names the origin, the line, the field path,
//! the offending value and what is allowed. It never panics.
//!
//! The module is in three parts: [`error`] (what can be wrong, and where), [`schema`] (the
//! format: tables, fields, units and the rules each value must follow) and [`parse`] (the
//! walk over the TOML document). Everything public is re-exported here.

mod error;
mod parse;
mod schema;

pub use error::{Location, VehicleError, VehicleWarning};
pub use parse::{field_value_span, parse_vehicle, parse_vehicle_document};
pub use schema::{FieldInfo, HydroForm, Provenance, VehicleDocument};
