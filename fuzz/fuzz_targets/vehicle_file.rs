//! Vehicle files (`vehicle::file::parse_vehicle_document`): any text is a vehicle or a
//! `VehicleError`, never a panic or a hang. A vehicle read has finite parameters.
#![no_main]

use glidefish::vehicle::file::parse_vehicle_document;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(doc) = parse_vehicle_document(text, "fuzz.toml") {
        let m = doc.vehicle.mass_matrix_diag();
        assert!(m.iter().all(|x| x.is_finite()), "mass matrix {m:?}");
    }
});
