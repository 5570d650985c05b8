//! Every input is bounded before the flight (case/bounds.rs): the mistakes
//! that once hung the machine, filled the memory or gave NaN with exit 0 are
//! now one error naming the key, the value and the limit.

use sdps_core::case::Case;
use std::path::PathBuf;

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// The error of the example `file` with one text replacement.
fn error_of(file: &str, from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(examples().join(file)).unwrap();
    assert!(text.contains(from), "{file} has no {from:?}");
    Case::from_toml_str(&text.replacen(from, to, 1), &examples())
        .err()
        .unwrap_or_else(|| panic!("{to:?} was accepted"))
        .to_string()
}

#[test]
fn absurd_values_are_refused_with_the_key_and_the_limit() {
    let vv = "validation-vehicle.toml";
    let nasa = "nasa/atmos_01_dragless_sphere.toml";
    for (file, from, to, starts) in [
        (
            vv,
            "output_step_s = 0.1",
            "output_step_s = 1e-300",
            "simulation.output_step_s = 1e-300: expected at least",
        ),
        (
            vv,
            "length_m = 10.0",
            "length_m = 1.0e6",
            "launch.rail.length_m = 1000000: expected at most 100 m",
        ),
        (
            vv,
            "thrust_n = 2500.0",
            "thrust_n = 1e300",
            "motor.thrust_n = 1e300: expected at most 10000000 N",
        ),
        (
            vv,
            "length_m = 3.20",
            "length_m = 1e300",
            "vehicle.components.body.length_m = 1e300: expected at most 100 m",
        ),
        (
            nasa,
            "velocity_ned_m_s = [0.0,",
            "velocity_ned_m_s = [1e300,",
            "initial.velocity_ned_m_s[0] = 1e300: expected a number from -10000 to 10000 m/s",
        ),
    ] {
        let e = error_of(file, from, to);
        assert!(e.starts_with(starts), "{to}: {e}");
        assert!(!e.contains("000000000000"), "{to}: the value is written compactly: {e}");
    }
    let e = error_of(
        "validation-vehicle-parachute.toml",
        "name = \"main\"",
        "name = \"main\"\ncy = 50.0",
    );
    assert!(
        e.starts_with("recovery.parachutes[0].cy = 50: expected a number from -1 to 1"),
        "{e}"
    );
}

#[test]
fn a_flight_that_cannot_end_in_a_million_steps_is_stopped_and_says_why() {
    // Found by the fuzzer: a maximum step of 1e-10 s asks for 3e11 steps of a 30 s flight.
    let text = std::fs::read_to_string(examples().join("nasa/atmos_05_sphere_round_earth.toml")).unwrap();
    let text = text.replace("max_step_s = 0.1", "max_step_s = 1e-10");
    let case = Case::from_toml_str(&text, &examples()).unwrap();
    let flight = sdps_core::flight::FlightSetup::from_case(&case).unwrap().run(false);
    let why = &flight.summary.end_reason;
    assert!(
        why.starts_with("failed: the flight took 1000000 integrator steps"),
        "{why}"
    );
    assert_eq!(flight.summary.steps, 1_000_000);
}

#[test]
fn extra_array_elements_and_a_duplicated_table_are_one_line_errors() {
    let e = error_of(
        "nasa/atmos_02_tumbling_brick.toml",
        "inertia_kg_m2 = [",
        "inertia_kg_m2 = [9.0, ",
    );
    assert_eq!(e, "vehicle.mass.inertia_kg_m2: 4 elements given, the key takes 3");
    let e = error_of(
        "validation-vehicle.toml",
        "[simulation]",
        "[launch]\nlatitude_deg = 1.0\n[simulation]",
    );
    assert!(!e.contains('\n'), "{e}");
    assert!(e.contains("duplicate key `launch`"), "{e}");
    let e = error_of(
        "validation-vehicle.toml",
        "[motor]",
        "[motor]\nmisalignment_deg = [0.1, 0.2, 0.3]",
    );
    assert_eq!(e, "motor.misalignment_deg: 3 elements given, the key takes 2");
}

#[test]
fn a_designation_missing_from_the_curve_file_is_named_by_its_case_key() {
    let dir = std::env::temp_dir().join(format!("sdps-bounds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let eng = dir.join("two.eng");
    std::fs::write(
        &eng,
        "A1 18 70 3-5 0.01 0.02 Test\n0.1 5\n0.5 0\nB2 24 95 P 0.02 0.04 Test\n0 0\n0.2 10\n1.0 0\n",
    )
    .unwrap();
    let text = std::fs::read_to_string(examples().join("validation-vehicle-geometry.toml")).unwrap();
    let start = text.find("[motor]").unwrap();
    let end = text[start..].find("\n[simulation]").unwrap() + start;
    let motor = format!(
        "[motor]\nkind = \"curve\"\nfile = \"{}\"\ndesignation = \"C3\"\npropellant_cg_station_m = 2.5\n",
        eng.display()
    );
    let case = Case::from_toml_str(&format!("{}{}{}", &text[..start], motor, &text[end..]), &examples()).unwrap();
    let e = sdps_core::flight::FlightSetup::from_case(&case)
        .err()
        .expect("an error")
        .to_string();
    assert!(
        e.starts_with("motor.designation = C3: expected one of the motors in the file"),
        "{e}"
    );
}
