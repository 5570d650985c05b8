//! The history recorded in columns against the history recorded row by row.
//!
//! The reference is the golden snapshot of each example (`tests/golden/*.json`,
//! `history_every_1s`): it was blessed by the row-by-row recorder (one
//! `[f64; 52]` per output time, before the history was stored in columns), and
//! serde_json writes and reads an f64 exactly (shortest round-trip digits).
//! The goldens have since been re-blessed by the columnar recorder (the
//! hybrid's chamber-pressure root converged to round-off; the Rosenbrock-W
//! step-size controller), so the test now holds the recorder to its snapshot
//! at round-off, a thousand times tighter than the golden test. The
//! columnar recorder evaluates the same model at the same dense-output states,
//! so the values must agree to round-off: a relative 1e-12 of each value, with an
//! absolute floor of 1e-12 of the column's largest magnitude for values crossing
//! zero. That is a thousand times tighter than the goldens' 1e-9 (which allows a
//! compiler's reassociation of a sum), yet loose enough for the last bits of an
//! evaluation reached through a different cache path.
//!
//! The recorder only observes: a flight flown with its history has the same
//! summary, events and final state, to the bit, as the same flight without it.

use sdps_core::case::Case;
use sdps_core::flight::history::{COLUMNS, WIDTH};
use sdps_core::flight::FlightSetup;
use serde_json::Value;
use std::path::PathBuf;

/// Round-off tolerance of a value against the row-built reference (see the module docs).
const REL_TOL: f64 = 1e-12;

/// The examples compared: ballistic, with its parachute descent, and the hybrid motor.
const CASES: [&str; 3] = ["validation-vehicle", "validation-vehicle-parachute", "phoenix-hybrid"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn setup(name: &str) -> FlightSetup {
    let case = Case::from_path(&root().join("examples").join(format!("{name}.toml"))).unwrap();
    FlightSetup::from_case(&case).unwrap()
}

fn golden_rows(name: &str) -> Vec<Vec<f64>> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("tests/golden/{name}.json"));
    let golden: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let names: Vec<&str> = golden["history_columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        COLUMNS.to_vec(),
        "{name}: the column names and their order are kept"
    );
    golden["history_every_1s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                // serde_json writes a NaN (no CP under the canopy) as null.
                .map(|v| v.as_f64().unwrap_or(f64::NAN))
                .collect()
        })
        .collect()
}

#[test]
fn the_columnar_history_equals_the_row_built_one() {
    for name in CASES {
        let flight = setup(name).run(true);
        let h = &flight.history;
        let n = h.len();
        assert!(n > 100, "{name}: {n} rows");
        for (c, col) in h.columns().enumerate() {
            assert_eq!(
                col.len(),
                n,
                "{name}: column {} has {} rows of {n}",
                COLUMNS[c],
                col.len()
            );
        }
        let time = h.column("time_s");
        assert!(time.windows(2).all(|w| w[1] > w[0]), "{name}: times strictly increase");
        // A row gathered from the columns is the columns' values.
        let last = h.last().unwrap();
        for (c, v) in last.iter().enumerate() {
            assert_eq!(v.to_bits(), h.column_at(c)[n - 1].to_bits());
        }

        // The whole seconds, as the golden thins them.
        let whole: Vec<usize> = (0..n).filter(|&i| (time[i] - time[i].round()).abs() < 1e-9).collect();
        let want = golden_rows(name);
        assert_eq!(whole.len(), want.len(), "{name}: whole-second rows");
        let mut floors = [0.0f64; WIDTH];
        for r in &want {
            for (c, v) in r.iter().enumerate() {
                floors[c] = floors[c].max(REL_TOL * v.abs());
            }
        }
        let mut worst = (0.0f64, "");
        for (&i, r) in whole.iter().zip(&want) {
            for c in 0..WIDTH {
                let (got, reference) = (h.column_at(c)[i], r[c]);
                if got.is_nan() && reference.is_nan() {
                    continue;
                }
                if got.is_nan() && r[c].is_nan() {
                    continue;
                }
                let diff = (got - reference).abs();
                let tol = REL_TOL * reference.abs() + floors[c];
                assert!(
                    diff <= tol,
                    "{name} t = {} s, {}: columnar {got:e}, row-built {reference:e}",
                    time[i],
                    COLUMNS[c]
                );
                let rel = diff / (reference.abs() + floors[c] / REL_TOL).max(f64::MIN_POSITIVE);
                if rel > worst.0 {
                    worst = (rel, COLUMNS[c]);
                }
            }
        }
        println!(
            "{name}: {n} rows, {} compared at the whole seconds; largest relative difference {:.1e} ({})",
            want.len(),
            worst.0,
            worst.1
        );
    }
}

/// Largest relative difference between the numbers of two JSON values of the
/// same shape (strings and nulls must be equal).
fn largest_difference(a: &Value, b: &Value, path: &str) -> (f64, String) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let d = (x - y).abs() / x.abs().max(y.abs()).max(1e-300);
            (if x == y { 0.0 } else { d }, path.to_string())
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .map(|(i, (p, q))| largest_difference(p, q, &format!("{path}[{i}]")))
            .fold((0.0, String::new()), |m, d| if d.0 > m.0 { d } else { m }),
        (Value::Object(x), Value::Object(y)) if x.len() == y.len() => x
            .iter()
            .map(|(k, v)| largest_difference(v, &y[k], &format!("{path}.{k}")))
            .fold((0.0, String::new()), |m, d| if d.0 > m.0 { d } else { m }),
        _ => {
            assert_eq!(a, b, "{path}");
            (0.0, String::new())
        }
    }
}

#[test]
fn recording_the_history_does_not_change_the_flight() {
    for name in CASES {
        let s = setup(name);
        let (with, without) = (s.run(true), s.run(false));
        assert!(without.history.is_empty(), "{name}: no rows without the history");
        let json = |f: &sdps_core::flight::Flight| {
            let mut summary = serde_json::to_value(&f.summary).unwrap();
            // The step count is compared below.
            summary["steps"] = Value::Null;
            serde_json::json!([summary, f.events, f.final_state])
        };
        // Bit for bit: the recorder's evaluations change no state of the models.
        // The hybrid motor warm-starts its chamber-pressure root from the
        // previous evaluation's (propulsion/hybrid.rs); the root is converged
        // to round-off, so the history's extra evaluations, which change that
        // start, do not change the flight either.
        let (diff, at) = largest_difference(&json(&with), &json(&without), name);
        assert_eq!(diff, 0.0, "{name}: {at}");
        assert_eq!(with.summary.steps, without.summary.steps, "{name}");
        println!(
            "{name}: steps {} with the history, {} without",
            with.summary.steps, without.summary.steps
        );
    }
}
