//! Scenario files (`sim::scenario::parse`): any text is a scenario or a `ScenarioError`,
//! never a panic or a hang. The message of an error must format.
#![no_main]

use glidefish::sim::scenario::parse;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Err(e) = parse(text) {
        let _ = e.to_string();
        let _ = (e.line(), e.field());
    }
});
