//! Sanity warnings (flight::warnings): a result that is physically doubtful
//! says so in the summary, and the Monte Carlo table counts each warning.
//! References: the deployment speed and rail-exit speed the flight itself
//! records (the warning must quote them and their instants), and the
//! thresholds stated in flight/warnings.rs.

use sdps_core::case::Case;
use sdps_core::flight::warnings::{MAX_DEPLOYMENT_SPEED_M_S, MIN_RAIL_EXIT_SPEED_M_S, WARNING_CODES};
use sdps_core::flight::FlightSetup;
use sdps_core::montecarlo::{table, Column, Plan};
use std::path::PathBuf;

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn example_text(name: &str) -> String {
    std::fs::read_to_string(examples().join(name)).unwrap()
}

fn fly(text: &str) -> sdps_core::flight::Flight {
    let case = Case::from_toml_str(text, &examples()).unwrap();
    FlightSetup::from_case(&case).unwrap().run(false)
}

#[test]
fn a_fast_deployment_is_reported_with_its_speed_and_time() {
    let f = fly(&example_text("validation-vehicle-parachute.toml"));
    let d = &f.summary.deployments[0];
    assert!(d.speed_m_s > MAX_DEPLOYMENT_SPEED_M_S, "{}", d.speed_m_s);
    let w = f
        .summary
        .warnings
        .iter()
        .find(|w| w.code == "fast_deployment")
        .expect("a warning");
    assert_eq!(w.time_s, Some(d.time_s));
    assert!(w.message.contains(&format!("{:.1} m/s", d.speed_m_s)), "{}", w.message);
}

#[test]
fn a_short_rail_is_reported_and_a_long_one_is_not() {
    let long = fly(&example_text("validation-vehicle.toml"));
    assert!(long.summary.rail_exit_speed_m_s.unwrap() > MIN_RAIL_EXIT_SPEED_M_S);
    assert!(!long.summary.warnings.iter().any(|w| w.code == "low_rail_exit_speed"));
    let short = fly(&example_text("validation-vehicle.toml").replace("length_m = 10.0", "length_m = 2.0"));
    let v = short.summary.rail_exit_speed_m_s.unwrap();
    assert!(v < MIN_RAIL_EXIT_SPEED_M_S, "{v}");
    let w = short
        .summary
        .warnings
        .iter()
        .find(|w| w.code == "low_rail_exit_speed")
        .expect("a warning");
    assert_eq!(w.time_s, short.summary.rail_exit_time_s);
    assert!(w.message.contains(&format!("{v:.1} m/s")), "{}", w.message);
}

#[test]
fn an_unused_motor_key_is_reported() {
    let text = example_text("validation-vehicle.toml").replace(
        "kind = \"constant_thrust\"",
        "kind = \"constant_thrust\"\nfile = \"no-such-motor.eng\"",
    );
    let f = fly(&text);
    let w = f
        .summary
        .warnings
        .iter()
        .find(|w| w.code == "unused_key")
        .expect("a warning");
    assert!(
        w.message
            .starts_with("motor.file: not used by kind = \"constant_thrust\""),
        "{}",
        w.message
    );
}

#[test]
fn every_warning_code_is_a_monte_carlo_column_counted_per_flight() {
    let text = example_text("validation-vehicle-parachute.toml")
        + "\n[montecarlo]\nsamples = 3\nseed = 5\n[[montecarlo.vary]]\nkey = \"aerodynamics.scale.cd\"\ndist = \"normal\"\nrelative_sd = 0.05\n";
    let case = Case::from_toml_str(&text, &examples()).unwrap();
    let plan = Plan::monte_carlo(&case, None, None).unwrap();
    let results = plan.run(&[0, 1, 2], 1).unwrap();
    let cols = table(&plan, &results);
    for code in WARNING_CODES {
        assert!(cols.iter().any(|(n, _)| n == &format!("warn.{code}")), "warn.{code}");
    }
    let fast = cols.iter().find(|(n, _)| n == "warn.fast_deployment").unwrap();
    assert_eq!(fast.1, Column::I64(vec![1, 1, 1]));
    let rail = cols.iter().find(|(n, _)| n == "warn.low_rail_exit_speed").unwrap();
    assert_eq!(rail.1, Column::I64(vec![0, 0, 0]));
}
