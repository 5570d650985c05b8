//! Convergence study of the adaptive integrators on the example flights
//! (ballistic, parachute and hybrid): for each method and tolerance, the
//! accepted steps, right-hand-side evaluations, and the errors in apogee,
//! impact point and maximum Mach against a converged reference (DOPRI5 at
//! rtol 1e-12). The table behind docs/validation/timestep-study.md, section
//! "Convergence study and default tolerance".
//!
//! `cargo bench -p sdps-core --bench convergence`

use sdps_core::case::Case;
use sdps_core::flight::FlightSetup;
use sdps_core::integrate::IntegratorKind;
use std::path::PathBuf;
use std::time::Instant;

struct Outcome {
    apogee_m: f64,
    north_m: f64,
    east_m: f64,
    max_mach: f64,
    steps: u64,
    evaluations: u64,
    wall_ms: f64,
}

fn fly(file: &str, kind: IntegratorKind, rtol: f64, atol_factor: f64) -> Outcome {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(file);
    let mut case = Case::from_path(&path).unwrap();
    case.simulation.integrator = kind;
    case.simulation.rtol = rtol;
    case.simulation.atol = rtol * atol_factor;
    if let Some(m) = std::env::var("MAX_STEP").ok().and_then(|v| v.parse().ok()) {
        case.simulation.max_step_s = m;
    }
    let setup = FlightSetup::from_case(&case).unwrap();
    let start = Instant::now();
    let mut flight = setup.run(false);
    let runs = 5;
    for _ in 1..runs {
        flight = setup.run(false);
    }
    let wall_ms = start.elapsed().as_secs_f64() * 1e3 / runs as f64;
    let s = &flight.summary;
    Outcome {
        apogee_m: s.apogee_agl_m.unwrap_or(f64::NAN),
        north_m: s.impact_north_m.unwrap_or(f64::NAN),
        east_m: s.impact_east_m.unwrap_or(f64::NAN),
        max_mach: s.max_mach,
        steps: s.steps,
        evaluations: s.evaluations,
        wall_ms,
    }
}

fn main() {
    let atol_factor: f64 = std::env::var("ATOL_FACTOR")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100.0);
    let files = std::env::var("FILES")
        .unwrap_or("validation-vehicle.toml,validation-vehicle-parachute.toml,phoenix-hybrid.toml".into());
    let kinds: Vec<IntegratorKind> = match std::env::var("KINDS").as_deref() {
        Ok("ros") => vec![IntegratorKind::Ros34pw2],
        _ => vec![IntegratorKind::Dopri45, IntegratorKind::Ros34pw2],
    };
    let rtols: Vec<f64> = std::env::var("RTOLS").map_or(vec![1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9], |v| {
        v.split(',').map(|x| x.parse().unwrap()).collect()
    });
    for file in files.split(',') {
        let r = fly(file, IntegratorKind::Dopri45, 1e-12, 100.0);
        let range_m = r.north_m.hypot(r.east_m);
        println!(
            "\n{file}: reference DOPRI5 rtol 1e-12: apogee {:.4} m, impact {:.3} m N {:.3} m E (range {:.1} m), \
             max Mach {:.6}, {} steps; atol = {atol_factor} rtol",
            r.apogee_m, r.north_m, r.east_m, range_m, r.max_mach, r.steps
        );
        println!("method    rtol    steps  evals  apogee err   impact err   max-Mach err  wall ms");
        for &kind in &kinds {
            for &rtol in &rtols {
                let o = fly(file, kind, rtol, atol_factor);
                let impact = (o.north_m - r.north_m).hypot(o.east_m - r.east_m) / range_m;
                println!(
                    "{:9} {rtol:5.0e} {:7} {:6} {:+11.2e} {:11.2e} {:+12.2e} {:8.2}",
                    kind.name(),
                    o.steps,
                    o.evaluations,
                    (o.apogee_m - r.apogee_m) / r.apogee_m,
                    impact,
                    (o.max_mach - r.max_mach) / r.max_mach,
                    o.wall_ms
                );
            }
        }
    }
}
