//! Whole-flight regression goldens: every case in `examples/` (the NASA check
//! cases included) is flown and compared with its snapshot in `tests/golden/`:
//! the full summary, the events, the final state vector, the history thinned to
//! every whole second, and the `sdps vehicle` totals at ignition and burnout.
//!
//! The flights are deterministic (no randomness, one thread, the same
//! operations in the same order), so a refactor that does not mean to change
//! the physics reproduces them to the last bit. The comparison allows a relative
//! 1e-9 (with an absolute floor of 1e-9 times the column's largest magnitude, so
//! that values crossing zero are held to the column's scale): tight enough that
//! moving a CG by a micrometre or a reordered sum that changes more than the last
//! few bits fails, loose enough to survive a compiler's reassociation of a sum.
//!
//! A golden changes only on purpose: `SDPS_BLESS=1 cargo test -p sdps-core --test suite golden::`
//! rewrites the snapshots, and the commit that carries them says why.

use sdps_core::case::Case;
use sdps_core::flight::history;
use sdps_core::reports::vehicle_report::vehicle_report;
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};

/// Relative tolerance of every number (see the module docs).
const REL_TOL: f64 = 1e-9;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// Every case file under examples/, sorted.
fn example_cases() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in [root().join("examples"), root().join("examples/nasa")] {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().is_some_and(|e| e == "toml") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn golden_name(case_path: &Path) -> String {
    let rel = case_path.strip_prefix(root().join("examples")).unwrap();
    rel.with_extension("")
        .to_string_lossy()
        .replace(std::path::MAIN_SEPARATOR, "__")
}

/// The snapshot of one case, as JSON.
fn snapshot(case_path: &Path) -> Value {
    let case = Case::from_path(case_path).unwrap_or_else(|e| panic!("{}: {e}", case_path.display()));
    let flight = sdps_core::build::simulate(&case).unwrap_or_else(|e| panic!("{}: {e}", case_path.display()));
    let time = history::column("time_s");
    let thinned: Vec<Value> = flight
        .history
        .rows()
        .iter()
        .filter(|r| (r[time] - r[time].round()).abs() < 1e-9)
        .map(|r| Value::from(r.to_vec()))
        .collect();
    let vehicle = match vehicle_report(&case) {
        Ok(report) => json!({ "ignition": report.ignition, "burnout": report.burnout,
                              "propellant_mass_kg": report.propellant_mass_kg,
                              "cp_station_m": report.cp_station_m }),
        Err(e) => json!({ "error": e.to_string() }),
    };
    let mut snapshot = json!({
        "case": golden_name(case_path),
        "summary": flight.summary,
        "events": flight.events,
        "end_reason": flight.end_reason,
        "final_state": flight.final_state,
        "history_columns": history::COLUMNS.to_vec(),
        "history_every_1s": thinned,
        "vehicle": vehicle,
    });
    // A staged flight's dropped stages: their summaries and events.
    if !flight.bodies.is_empty() {
        let bodies: Vec<Value> = flight
            .bodies
            .iter()
            .map(|b| json!({ "summary": b.summary, "events": b.events, "final_state": b.final_state }))
            .collect();
        snapshot["bodies"] = Value::from(bodies);
    }
    snapshot
}

/// The snapshot as text: pretty JSON, but one line per history row so that the
/// file stays small and a diff shows which rows moved.
fn golden_text(v: &Value) -> String {
    let entries: Vec<String> = v
        .as_object()
        .unwrap()
        .iter()
        .map(|(key, value)| {
            let body = match (key.as_str(), value) {
                ("history_every_1s", Value::Array(rows)) => {
                    let rows: Vec<String> = rows
                        .iter()
                        .map(|r| format!("    {}", serde_json::to_string(r).unwrap()))
                        .collect();
                    format!("[\n{}\n  ]", rows.join(",\n"))
                }
                _ => serde_json::to_string_pretty(value).unwrap().replace('\n', "\n  "),
            };
            format!("  {}: {body}", serde_json::to_string(key).unwrap())
        })
        .collect();
    format!("{{\n{}\n}}\n", entries.join(",\n"))
}

/// Largest magnitude of the numbers in a JSON value.
fn scale(v: &Value) -> f64 {
    match v {
        Value::Number(n) => n.as_f64().unwrap_or(0.0).abs(),
        Value::Array(a) => a.iter().map(scale).fold(0.0, f64::max),
        Value::Object(o) => o.values().map(scale).fold(0.0, f64::max),
        _ => 0.0,
    }
}

/// Compares `got` with `want`, pushing one line per difference. `floor` is the
/// absolute tolerance inherited from the enclosing column or key.
fn compare(path: &str, got: &Value, want: &Value, floor: f64, diffs: &mut Vec<String>) {
    match (got, want) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            let tol = REL_TOL * a.abs().max(b.abs()) + floor;
            if (a - b).abs() > tol {
                diffs.push(format!(
                    "{path}: got {a:e}, golden {b:e} (diff {:e}, tol {tol:e})",
                    a - b
                ));
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                diffs.push(format!("{path}: {} items, golden has {}", a.len(), b.len()));
                return;
            }
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                compare(&format!("{path}[{i}]"), x, y, floor, diffs);
            }
        }
        (Value::Object(a), Value::Object(b)) => compare_objects(path, a, b, diffs),
        _ if got == want => {}
        _ => diffs.push(format!("{path}: got {got}, golden {want}")),
    }
}

fn compare_objects(path: &str, a: &Map<String, Value>, b: &Map<String, Value>, diffs: &mut Vec<String>) {
    for key in b.keys().filter(|k| !a.contains_key(*k)) {
        diffs.push(format!("{path}.{key}: missing (the golden has it)"));
    }
    for key in a.keys().filter(|k| !b.contains_key(*k)) {
        diffs.push(format!("{path}.{key}: new (not in the golden)"));
    }
    for (key, want) in b {
        if let Some(got) = a.get(key) {
            let floor = REL_TOL * scale(want);
            compare(&format!("{path}.{key}"), got, want, floor, diffs);
        }
    }
}

/// History rows are compared column by column, each column with the floor of
/// its own largest magnitude.
fn compare_history(got: &Value, want: &Value, diffs: &mut Vec<String>) {
    let (Some(a), Some(b)) = (got.as_array(), want.as_array()) else {
        diffs.push("history_every_1s: not an array".into());
        return;
    };
    if a.len() != b.len() {
        diffs.push(format!("history_every_1s: {} rows, golden has {}", a.len(), b.len()));
        return;
    }
    let width = history::COLUMNS.len();
    let mut floors = vec![0.0f64; width];
    for row in b {
        for (j, v) in row.as_array().unwrap().iter().enumerate() {
            floors[j] = floors[j].max(REL_TOL * v.as_f64().unwrap_or(0.0).abs());
        }
    }
    for (i, (ra, rb)) in a.iter().zip(b).enumerate() {
        for (j, (x, y)) in ra.as_array().unwrap().iter().zip(rb.as_array().unwrap()).enumerate() {
            compare(
                &format!("history_every_1s[{i}].{}", history::COLUMNS[j]),
                x,
                y,
                floors[j],
                diffs,
            );
        }
    }
}

#[test]
fn every_example_matches_its_golden() {
    let bless = std::env::var_os("SDPS_BLESS").is_some_and(|v| v == "1");
    let cases = example_cases();
    assert!(cases.len() >= 10, "examples/ should hold the validation and NASA cases");
    let mut failures = Vec::new();
    for path in &cases {
        let name = golden_name(path);
        let file = golden_dir().join(format!("{name}.json"));
        let got = snapshot(path);
        if bless {
            std::fs::create_dir_all(golden_dir()).unwrap();
            std::fs::write(&file, golden_text(&got)).unwrap();
            println!("blessed {}", file.display());
            continue;
        }
        let text = std::fs::read_to_string(&file)
            .unwrap_or_else(|e| panic!("{}: {e} (run with SDPS_BLESS=1 to create it)", file.display()));
        let want: Value = serde_json::from_str(&text).unwrap();
        let mut diffs = Vec::new();
        let (g, w) = (got.as_object().unwrap(), want.as_object().unwrap());
        for key in w.keys().filter(|k| !g.contains_key(*k)) {
            diffs.push(format!("{key}: missing"));
        }
        for (key, w_value) in w {
            let Some(g_value) = g.get(key) else { continue };
            if key == "history_every_1s" {
                compare_history(g_value, w_value, &mut diffs);
            } else {
                compare(key, g_value, w_value, REL_TOL * scale(w_value), &mut diffs);
            }
        }
        if !diffs.is_empty() {
            let shown: Vec<_> = diffs.iter().take(12).cloned().collect();
            failures.push(format!(
                "{name}: {} differences from {}, first:\n  {}",
                diffs.len(),
                file.display(),
                shown.join("\n  ")
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The case file's JSON Schema is part of the interface (editors and
/// `sdps schema` use it): it must stay byte-identical unless changed on purpose.
#[test]
fn case_schema_matches_its_golden() {
    let file = golden_dir().join("case-schema.json");
    let got = Case::json_schema() + "\n";
    if std::env::var_os("SDPS_BLESS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(golden_dir()).unwrap();
        std::fs::write(&file, &got).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&file)
        .unwrap_or_else(|e| panic!("{}: {e} (run with SDPS_BLESS=1 to create it)", file.display()));
    assert!(got == want, "the case schema differs from {}", file.display());
}
