//! Monte Carlo runner: determinism over threads, checks before any flight,
//! failure injection and fault isolation, sweeps.

use sdps_core::case::Case;
use sdps_core::montecarlo::{table, Column, Plan, Status};
use std::path::{Path, PathBuf};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// The validation vehicle with a looser tolerance (fast) and a Monte Carlo section.
fn case_with(extra: &str, parachute: bool) -> Case {
    let file = if parachute {
        "validation-vehicle-parachute.toml"
    } else {
        "validation-vehicle.toml"
    };
    let text = std::fs::read_to_string(examples().join(file)).unwrap();
    let text = text
        .replace("rtol = 1e-8", "rtol = 1e-6")
        .replace("atol = 1e-6", "atol = 1e-3");
    Case::from_toml_str(&format!("{text}\n{extra}"), &examples()).unwrap()
}

const AERO: &str = r#"
[montecarlo]
samples = 6
seed = 11
[[montecarlo.vary]]
key = "aerodynamics.scale.cd"
dist = "normal"
relative_sd = 0.1
[[montecarlo.vary]]
key = "launch.rail.elevation_deg"
dist = "truncated_normal"
sd = 2.0
high = 90.0
"#;

fn bits(cols: &[(String, Column)]) -> Vec<(String, Vec<u64>)> {
    cols.iter()
        .map(|(n, c)| {
            let v = match c {
                Column::F64(x) => x.iter().map(|v| v.to_bits()).collect(),
                Column::I64(x) => x.iter().map(|v| *v as u64).collect(),
                Column::Bool(x) => x.iter().map(|v| *v as u64).collect(),
                Column::Str(x) => x.iter().map(|s| s.len() as u64).collect(),
            };
            (n.clone(), v)
        })
        .collect()
}

#[test]
fn one_and_two_threads_give_bit_identical_tables() {
    let case = case_with(AERO, false);
    let plan = Plan::monte_carlo(&case, None, None).unwrap();
    let idx: Vec<u64> = (0..6).collect();
    let one = plan.run(&idx, 1).unwrap();
    let two = plan.run(&idx, 2).unwrap();
    assert!(one.iter().all(|r| r.status == Status::Ok), "{:?}", one[0].reason);
    assert_eq!(bits(&table(&plan, &one)), bits(&table(&plan, &two)));
    // A chunk run on its own (as a resumed run or a cluster task does) gives the same rows.
    let tail = plan.run(&[4, 5], 2).unwrap();
    assert_eq!(
        tail[1].summary.as_ref().unwrap().apogee_agl_m.unwrap().to_bits(),
        one[5].summary.as_ref().unwrap().apogee_agl_m.unwrap().to_bits()
    );
    // The drawn inputs differ between samples, and the outcomes follow them.
    let cd: Vec<f64> = one.iter().map(|r| r.draw.inputs[0].as_f64().unwrap()).collect();
    assert!(cd.windows(2).all(|w| w[0] != w[1]));
    assert!(one.iter().all(|r| r.draw.inputs[1].as_f64().unwrap() <= 90.0));
    let apogee: Vec<f64> = one
        .iter()
        .map(|r| r.summary.as_ref().unwrap().apogee_agl_m.unwrap())
        .collect();
    assert!(apogee.windows(2).all(|w| w[0] != w[1]));
}

fn plan_error(extra: &str) -> String {
    let case = case_with(extra, true);
    Plan::monte_carlo(&case, None, None).unwrap_err().to_string()
}

#[test]
fn bad_paths_and_distributions_are_reported_before_any_flight() {
    let e =
        plan_error("[montecarlo]\n[[montecarlo.vary]]\nkey = \"launch.rail.elevation\"\ndist = \"normal\"\nsd = 1.0\n");
    assert!(e.contains("montecarlo.vary[0]") && e.contains("elevation_deg"), "{e}");
    let e = plan_error(
        "[montecarlo]\n[[montecarlo.vary]]\nkey = \"aerodynamics.scale.cd\"\ndist = \"normal\"\nsd = -1.0\n",
    );
    assert!(e.contains("montecarlo.vary[0].sd = -1"), "{e}");
    let e = plan_error("[montecarlo]\n[[montecarlo.vary]]\nkey = \"aerodynamics.scale.cd\"\ndist = \"uniform\"\nlow = 1.0\nhigh = 0.5\n");
    assert!(e.contains("montecarlo.vary[0].high = 0.5"), "{e}");
    let e = plan_error(
        "[montecarlo]\n[[montecarlo.vary]]\nkey = \"environment.wind.from_deg\"\ndist = \"normal\"\nsd = 10.0\n",
    );
    assert!(e.contains("mean: missing"), "{e}");
    // A mean outside the key's valid range is caught by the case's own checks.
    let e = plan_error("[montecarlo]\n[[montecarlo.vary]]\nkey = \"launch.rail.elevation_deg\"\ndist = \"normal\"\nmean = 95.0\nsd = 1.0\n");
    assert!(e.contains("launch.rail.elevation_deg = 95"), "{e}");
    let e = plan_error("[montecarlo]\n[[montecarlo.vary]]\nkey = \"name\"\ndist = \"uniform_direction\"\n");
    assert!(e.contains("not a number"), "{e}");
    let e = plan_error("[montecarlo]\n[[montecarlo.fail]]\nwhat = \"recovery.parachutes.drogue\"\nprobability = 0.1\n");
    assert!(e.contains("no parachute named \"drogue\"") && e.contains("main"), "{e}");
    let e = plan_error("[montecarlo]\n[[montecarlo.fail]]\nwhat = \"motor.no_ignition\"\nprobability = 1.5\n");
    assert!(e.contains("montecarlo.fail[0].probability = 1.5"), "{e}");
}

#[test]
fn injected_failures_change_the_flight_and_do_not_stop_the_batch() {
    let extra = r#"
[montecarlo]
samples = 4
seed = 3
[[montecarlo.fail]]
what = "recovery.parachutes.main"
probability = 0.5
[[montecarlo.fail]]
what = "motor.no_ignition"
probability = 0.3
[[montecarlo.fail]]
what = "motor.early_burnout"
probability = 0.5
min_fraction = 0.2
max_fraction = 0.6
"#;
    let case = case_with(extra, true);
    let plan = Plan::monte_carlo(&case, Some(64), None).unwrap();
    let draws: Vec<_> = (0..64).map(|i| plan.draw(i)).collect();
    // One sample of each kind among the 64 draws (seeded, so fixed; each kind has
    // a probability of at least 0.175 per draw). Failure rates are checked in Python.
    let find = |f: &dyn Fn(&sdps_core::montecarlo::Draw) -> bool| (0..64u64).find(|&i| f(&draws[i as usize]));
    let no_chute = find(&|d| d.failed[0] && !d.failed[1] && !d.failed[2]).expect("a parachute-only failure");
    let no_fire = find(&|d| d.failed[1]).expect("an ignition failure");
    let early = find(&|d| !d.failed[0] && !d.failed[1] && d.failed[2]).expect("an early burnout");
    let nominal = find(&|d| d.failed.iter().all(|f| !f)).expect("a nominal sample");
    let r = plan.run(&[no_chute, no_fire, early, nominal], 2).unwrap();
    let s = |k: usize| r[k].summary.as_ref().unwrap();
    // Without a parachute the vehicle falls ballistic: it lands much sooner.
    assert_eq!(r[0].status, Status::Ok);
    assert!(!s(0).under_canopy_at_end && s(3).under_canopy_at_end);
    assert!(s(0).flight_time_s < 0.5 * s(3).flight_time_s);
    // A motor that does not ignite leaves the vehicle on the rail: recorded, not fatal.
    assert_eq!(r[1].status, Status::StayedOnRail, "{}", r[1].reason);
    // An early burnout at fraction f of the 25 s burn: burnout at 25 f s, lower apogee.
    let f = draws[early as usize].burn_fraction.unwrap();
    assert!((0.2..0.6).contains(&f));
    assert!((s(2).burnout_time_s.unwrap() - 25.0 * f).abs() < 1e-6);
    assert!(s(2).apogee_agl_m.unwrap() < s(3).apogee_agl_m.unwrap());
    assert!(draws[early as usize].burn_fraction.is_some() && draws[nominal as usize].burn_fraction.is_none());
}

#[test]
fn an_invalid_draw_is_recorded_with_its_reason() {
    // A normal on the rail elevation around 89.9 deg draws values above 90 deg,
    // which the case rejects: those samples are recorded as invalid input.
    let extra = "[montecarlo]\nseed = 1\n[[montecarlo.vary]]\nkey = \"launch.rail.elevation_deg\"\ndist = \"normal\"\nmean = 89.9\nsd = 1.0\n";
    let case = case_with(extra, false);
    let plan = Plan::monte_carlo(&case, Some(40), None).unwrap();
    let bad: Vec<u64> = (0..40)
        .filter(|&i| plan.draw(i).inputs[0].as_f64().unwrap() > 90.0)
        .take(2)
        .collect();
    assert_eq!(bad.len(), 2);
    let r = plan.run(&bad, 2).unwrap();
    for x in &r {
        assert_eq!(x.status, Status::InvalidInput);
        assert!(x.reason.contains("launch.rail.elevation_deg"), "{}", x.reason);
        assert!(x.summary.is_none());
    }
}

#[test]
fn a_sweep_flies_every_combination_in_order() {
    let case = case_with("", true);
    let sets = vec![
        ("recovery.parachutes.main.cd".to_string(), vec![0.5.into(), 1.0.into()]),
        (
            "launch.rail.azimuth_deg".to_string(),
            vec![90.0.into(), 180.0.into(), 270.0.into()],
        ),
    ];
    let plan = Plan::sweep(&case, &sets).unwrap();
    assert_eq!(plan.samples(), 6);
    let d = plan.draw(4);
    assert_eq!((d.inputs[0].as_f64(), d.inputs[1].as_f64()), (Some(1.0), Some(180.0)));
    let e = Plan::sweep(&case, &[("aerodynamics.table".into(), vec!["missing.csv".into()])]).unwrap_err();
    assert!(e.to_string().contains("aerodynamics.table = \"missing.csv\""), "{e}");
}
