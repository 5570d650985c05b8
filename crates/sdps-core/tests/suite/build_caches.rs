//! What a build keeps between cases (the parsed aerodynamic tables and
//! soundings, the last converted components, the last motors) changes no
//! number: a Monte Carlo table flown with them equals the one flown with every
//! sample built from the files and its case alone, bit for bit; and a table
//! file rewritten on disk is read again.

use sdps_core::build::clear_caches;
use sdps_core::case::Case;
use sdps_core::flight::FlightSetup;
use sdps_core::montecarlo::{table, Column, Plan};
use std::path::{Path, PathBuf};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// The columns as bit patterns: equal tables are equal to the last bit.
fn bits(cols: &[(String, Column)]) -> Vec<(String, Vec<u64>)> {
    cols.iter()
        .map(|(n, c)| {
            let v = match c {
                Column::F64(x) => x.iter().map(|v| v.to_bits()).collect(),
                Column::I64(x) => x.iter().map(|v| *v as u64).collect(),
                Column::Bool(x) => x.iter().map(|v| *v as u64).collect(),
                Column::Str(x) => x.iter().flat_map(|s| s.bytes().map(u64::from)).collect(),
            };
            (n.clone(), v)
        })
        .collect()
}

/// An example case at a looser tolerance (the comparison is of two runs of the
/// same code, so the tolerance only sets the cost).
fn example(file: &str, extra: &str) -> Case {
    let text = std::fs::read_to_string(examples().join(file)).unwrap();
    let text = text
        .replace("rtol = 1e-8", "rtol = 1e-6")
        .replace("atol = 1e-6", "atol = 1e-3");
    Case::from_toml_str(&format!("{text}\n{extra}"), &examples()).unwrap()
}

#[test]
fn a_monte_carlo_table_with_the_caches_equals_one_without() {
    // Varies the aerodynamics (a table file), the motor, a component's mass,
    // the rail and the wind, with an early burnout: every part of the build.
    let case = example("validation-vehicle-montecarlo.toml", "");
    let plan = Plan::monte_carlo(&case, Some(6), Some(5)).unwrap();
    assert_the_caches_change_no_sample(&plan);
}

/// Every sample of `plan` flown in one run (the caches filled by the samples
/// before it) equals, to the bit, the same sample built after the caches are emptied.
fn assert_the_caches_change_no_sample(plan: &Plan) {
    let indices: Vec<u64> = (0..plan.samples()).collect();
    let kept = plan.run(&indices, 1).unwrap();
    let fresh: Vec<_> = indices
        .iter()
        .map(|&i| {
            clear_caches();
            plan.run(&[i], 1).unwrap().remove(0)
        })
        .collect();
    assert!(kept.iter().all(|r| r.summary.is_some()), "every sample flew");
    assert_eq!(bits(&table(plan, &kept)), bits(&table(plan, &fresh)));
}

#[test]
fn a_hybrid_monte_carlo_table_with_the_caches_equals_one_without() {
    // The hybrid motor (its kept last motor) and the components' tank and grain.
    let extra = r#"
[montecarlo]
samples = 3
seed = 2
[[montecarlo.vary]]
key = "aerodynamics.scale.cd"
dist = "normal"
relative_sd = 0.1
"#;
    let case = example("phoenix-hybrid.toml", extra);
    let plan = Plan::monte_carlo(&case, None, None).unwrap();
    assert_eq!(plan.samples(), 3);
    assert_the_caches_change_no_sample(&plan);
}

fn apogee_m(case: &Case) -> f64 {
    FlightSetup::from_case(case)
        .unwrap()
        .run(false)
        .summary
        .apogee_agl_m
        .unwrap()
}

#[test]
fn a_rewritten_table_file_is_read_again() {
    let dir = std::env::temp_dir().join(format!("sdps-build-caches-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("aero")).unwrap();
    let table_path = dir.join("aero/validation-vehicle.csv");
    let original = std::fs::read_to_string(examples().join("aero/validation-vehicle.csv")).unwrap();
    std::fs::write(&table_path, &original).unwrap();
    let text = std::fs::read_to_string(examples().join("validation-vehicle.toml")).unwrap();
    let case = Case::from_toml_str(&text, &dir).unwrap();
    let before_m = apogee_m(&case);
    assert_eq!(before_m, apogee_m(&case), "the kept table flies as the file");
    // The subsonic power-off drag 0.1 higher at every row that has 0.4xxx,
    // a rewrite of the same size, at once (very likely the same modification
    // time): the file's text, not its time stamp, says it changed.
    let draggier = original.replace(",0.4", ",0.5");
    assert_eq!(draggier.len(), original.len());
    assert_ne!(draggier, original);
    std::fs::write(&table_path, &draggier).unwrap();
    let after_m = apogee_m(&case);
    // More drag, a lower apogee (by far more than any round-off: 20 % more
    // subsonic drag on a 12 km flight is hundreds of metres).
    assert!(after_m < before_m - 10.0, "apogee {before_m} m -> {after_m} m");
    clear_caches();
    assert_eq!(
        after_m,
        apogee_m(&case),
        "a fresh read of the new file gives the same flight"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_empty_vehicle_from_the_checked_masses_equals_the_vehicle_summed_anew() {
    // The conversion keeps each rigid component's mass properties; their sum
    // must be the composite the vehicle computes from scratch, to the last bit,
    // for every example with components (pods, fins, nose shapes, tanks).
    let mut compared = 0;
    for entry in std::fs::read_dir(examples()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let case = Case::from_path(&path).unwrap();
        let Some(parts) = sdps_core::build::parts::vehicle_parts(&case).unwrap() else {
            continue;
        };
        let kept = parts.fixed_mass_properties().unwrap();
        let anew = parts.fixed_vehicle().mass_properties().unwrap();
        assert_eq!(kept.mass_kg.to_bits(), anew.mass_kg.to_bits(), "{}", path.display());
        for i in 0..3 {
            assert_eq!(kept.cg_m[i].to_bits(), anew.cg_m[i].to_bits(), "{}", path.display());
            for j in 0..3 {
                assert_eq!(
                    kept.inertia_cg_kg_m2[(i, j)].to_bits(),
                    anew.inertia_cg_kg_m2[(i, j)].to_bits(),
                    "{}",
                    path.display()
                );
            }
        }
        compared += 1;
    }
    assert!(compared >= 5, "only {compared} examples with components");
}

#[test]
fn a_changed_component_or_material_is_converted_anew() {
    use sdps_core::build::parts::vehicle_parts;
    let base = Case::from_path(&examples().join("validation-vehicle.toml")).unwrap();
    let first = vehicle_parts(&base).unwrap().unwrap();
    // One component changed: the payload point mass (the others may be copied).
    let mut payload = base.clone();
    let at = payload
        .vehicle
        .components
        .iter()
        .position(|c| c.name == "payload")
        .unwrap();
    payload.vehicle.components[at].mass_kg = Some(3.5);
    // A material's density changed: every fibreglass part (the nose, the body tube).
    let mut material = base.clone();
    material.vehicle.materials.insert("fiberglass".into(), 2000.0);
    for changed in [&payload, &material] {
        let kept = vehicle_parts(changed).unwrap().unwrap();
        clear_caches();
        let fresh = vehicle_parts(changed).unwrap().unwrap();
        assert_eq!(kept, fresh, "a copy where the conversion differs");
        assert_ne!(kept, first);
        // The empty vehicle's mass moves by the change (3.5 - 3.0 kg for the payload).
        let dm_kg = kept.fixed_mass_properties().unwrap().mass_kg - first.fixed_mass_properties().unwrap().mass_kg;
        assert!(dm_kg > 0.0, "{dm_kg} kg");
        vehicle_parts(&base).unwrap();
    }
    let dm_kg = vehicle_parts(&payload)
        .unwrap()
        .unwrap()
        .fixed_mass_properties()
        .unwrap()
        .mass_kg
        - first.fixed_mass_properties().unwrap().mass_kg;
    // Sums of the same terms but one: equal to round-off of a 40 kg total.
    assert!((dm_kg - 0.5).abs() < 1e-12, "{dm_kg} kg");
}
