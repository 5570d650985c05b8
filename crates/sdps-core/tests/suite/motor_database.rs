//! A case's motor by `motor.designation` alone, from the motor database
//! shipped in python/sdps/data/motors (OpenRocket's bundled curves with an
//! index). The reference is the database's own index row, written from the
//! same records (its README): AeroTech J570W, 1033.83 N s, 0.547904 kg of
//! propellant.

use std::path::Path;

use sdps_core::build;
use sdps_core::case::Case;
use sdps_core::flight::motor::Motor;

fn case(motor: &str) -> sdps_core::SdpsResult<Case> {
    let text = format!(
        r#"
name = "database motor"
[launch]
latitude_deg = 0.0
longitude_deg = 0.0
[launch.rail]
length_m = 5.0
elevation_deg = 85.0
[vehicle]
reference_diameter_m = 0.1
[vehicle.mass]
mass_kg = 2.0
cg_station_m = 0.8
inertia_kg_m2 = [0.002, 0.3, 0.3]
[aerodynamics]
cd = 0.5
cn_alpha_per_rad = 10.0
cp_station_m = 1.1
[motor]
kind = "curve"
{motor}
"#
    );
    let c = Case::from_toml_str(&text, Path::new("."))?;
    c.validate()?;
    Ok(c)
}

#[test]
fn a_motor_named_by_its_designation_comes_from_the_database() {
    // A name that is also a file's name picks that file; AeroTech_J570W_2 is the second curve
    // of the motor (another digest, the same impulse and masses to the index's digits).
    for name in ["AeroTech J570W", "aerotech_j570w", "AeroTech_J570W_2"] {
        let c = case(&format!("designation = \"{name}\"")).unwrap();
        let Some(Motor::Curve(m)) = build::motor(&c).unwrap() else {
            panic!("a curve motor")
        };
        // The index prints 7 significant digits of OpenRocket's trapezoidal impulse.
        assert!(
            (m.curve.total_impulse_ns() / 1033.83 - 1.0).abs() < 1e-5,
            "{name}: {}",
            m.curve.total_impulse_ns()
        );
        assert!(
            (m.propellant_mass_kg - 0.547904).abs() < 1e-9,
            "{name}: {}",
            m.propellant_mass_kg
        );
    }
}

#[test]
fn an_unknown_or_ambiguous_designation_is_one_line_naming_the_key() {
    // "J570W" alone: two curves of different digests; the error lists their file names.
    let c = case("designation = \"J570W\"").unwrap();
    let e = build::motor(&c).err().expect("an error").to_string();
    assert!(e.contains("AeroTech_J570W, AeroTech_J570W_2"), "{e}");
    let c = case("designation = \"Nobody Z9\"").unwrap();
    let e = build::motor(&c).err().expect("an error").to_string();
    assert!(
        e.starts_with("motor.designation = Nobody Z9: expected a motor of the database"),
        "{e}"
    );
    assert!(!e.contains('\n'));
    let missing = case("").err().expect("an error").to_string();
    assert!(missing.starts_with("motor.file: missing"), "{missing}");
}
