//! The vehicle file's optional `[energy]` table (issue 14, item 2): units, provenance, the
//! assumed defaults when absent, bad values named.

use glidefish::vehicle::{builtin, parse_vehicle, EnergyModel, Provenance};

const GRACE: &str = include_str!("../vehicles/grace.toml");

fn with_energy(table: &str) -> String {
    format!("{GRACE}\n[energy]\n{table}\n")
}

#[test]
fn built_in_vehicles_have_the_assumed_defaults() {
    for name in builtin::names() {
        let v = builtin::load(name).unwrap();
        assert_eq!(v.energy, EnergyModel::default(), "{name}");
        // no [energy] in the built-in files: nothing new among the fields `vehicle show` lists
        assert!(v.fields.iter().all(|f| !f.path.starts_with("energy.")));
    }
    let e = EnergyModel::default();
    assert_eq!((e.pump, e.pump_per_depth, e.movable_mass), (3000.0, 40.0, 200.0));
    assert_eq!((e.servo_power, e.hotel_power, e.surface_speed, e.surface_power), (4.0, 1.5, 0.15, 6.0));
}

#[test]
fn an_energy_table_is_read_with_units_and_provenance() {
    let src = with_energy(
        r#"pump = { value = "5 J/g", provenance = "assumed", note = "a smaller pump" }
pump_per_depth = "0.02 J/g/m"
movable_mass = "1.5 J/cm"
servo_power = "2500 mW"
hotel_power = "2 W"
surface_speed = "20 cm/s"
surface_power = "8 W""#,
    );
    let v = parse_vehicle(&src, "grace-energy.toml").unwrap();
    let e = &v.energy;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    assert!(close(e.pump, 5000.0) && close(e.pump_per_depth, 20.0) && close(e.movable_mass, 150.0));
    assert!(close(e.servo_power, 2.5) && close(e.hotel_power, 2.0) && close(e.surface_speed, 0.2) && close(e.surface_power, 8.0));
    let pump = v.fields.iter().find(|f| f.path == "energy.pump").unwrap();
    assert_eq!(pump.provenance, Provenance::Assumed);
    assert_eq!(pump.si_unit, "J/kg");
    assert_eq!(pump.written, "5 J/g");
    // a partial table: the rest keeps the defaults
    let v = parse_vehicle(&with_energy(r#"hotel_power = "3 W""#), "x").unwrap();
    assert_eq!(v.energy, EnergyModel { hotel_power: 3.0, ..EnergyModel::default() });
}

#[test]
fn bad_energy_values_are_named() {
    let cases = [
        (r#"pump = "3""#, "energy.pump", "has no unit"),
        (r#"hotel_power = "3 J""#, "energy.hotel_power", "a power needs one of: W, mW"),
        (r#"servo_power = "-1 W""#, "energy.servo_power", "must be 0 or greater"),
        (r#"surface_speed = "0 m/s""#, "energy.surface_speed", "must be greater than 0"),
        (r#"hotel_power = "1e6 W""#, "energy.hotel_power", "100 kW is no small robot"),
        (r#"pumps = "3 J/g""#, "energy.pumps", "did you mean `pump`?"),
    ];
    for (table, path, want) in cases {
        let e = parse_vehicle(&with_energy(table), "bad.toml").unwrap_err();
        let msg = e.to_string();
        assert_eq!(e.path(), Some(path), "{msg}");
        assert!(msg.contains(want), "{msg}");
        assert!(msg.starts_with("bad.toml:"), "{msg}");
    }
    let e = parse_vehicle(&format!("energy = 3\n{GRACE}"), "bad.toml").unwrap_err();
    assert!(e.to_string().contains("a table [energy]"), "{e}");
}

/// `energy` or `limits` written as a value, not a table: an error naming the table and its keys.
#[test]
fn optional_tables_that_are_not_tables_are_named() {
    let base = glidefish::vehicle::builtin::source("grace").unwrap();
    for (name, keys) in [("energy", "pump"), ("limits", "depth_rating")] {
        let text = format!("{name} = 3\n{base}");
        let e = glidefish::vehicle::parse_vehicle(&text, "test.toml").unwrap_err().to_string();
        assert!(e.contains(&format!("a table [{name}] holding")) && e.contains(keys), "{e}");
    }
}
