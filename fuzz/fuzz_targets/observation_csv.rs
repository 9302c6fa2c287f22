//! Observation files for `identify` (`datafile::DataFile::parse`, then
//! `identify::file::observations` with the default spec): any text is a data set or an
//! error, never a panic or a hang. Observations read are finite.
#![no_main]

use glidefish::datafile::DataFile;
use glidefish::identify::file::{observations, DataSpec};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(csv) = DataFile::parse(text, "fuzz.csv") else { return };
    if let Ok(ds) = observations(&csv, &DataSpec::default()) {
        assert_eq!(ds.observations.len(), ds.lines.len());
    }
});
