//! What limits the adaptive step: the linearised eigenvalues of the 6-DOF
//! equations along the validation vehicle's flight against the stability
//! region of the method. Flies examples/validation-vehicle.toml free of the
//! rail (the rail's first second does not matter here) with Dormand-Prince at
//! rtol 1e-4, and at every few seconds prints the eigenvalue of the
//! finite-difference Jacobian with the largest modulus, the step taken, |lambda h|
//! and DOPRI5's amplification |R(lambda h)| (HNW I, §IV.2: R(z) is the sum of
//! z^k/k! for k <= 5, plus z^6/600), and where the ray through lambda leaves
//! the stability region. A step that sits where |R| is about 1 for a weakly
//! damped eigenvalue is held by stability, not by accuracy.
//!
//! `cargo bench -p sdps-core --bench step_stability [-- CASE.toml RTOL]`

use nalgebra::{Complex, DMatrix};
use sdps_core::case::Case;
use sdps_core::dynamics::eom::SixDof;
use sdps_core::dynamics::models::NoThrust;
use sdps_core::flight::FlightSetup;
use sdps_core::integrate::{Integrator, IntegratorKind, IntegratorSettings, OdeSystem};
use std::path::PathBuf;

/// DOPRI5's stability function.
fn dopri5_r(z: Complex<f64>) -> f64 {
    let mut term = Complex::new(1.0, 0.0);
    let mut sum = term;
    for k in 1..=5 {
        term = term * z / k as f64;
        sum += term;
    }
    sum += z.powi(6) / 600.0;
    sum.norm()
}

/// Where the ray from the origin through `direction` leaves DOPRI5's
/// stability region, as |z| (scanned outward from |z| = 0.5, inside the region
/// for any direction in the left half-plane).
fn boundary(direction: Complex<f64>) -> f64 {
    let unit = direction / direction.norm();
    (500..6000)
        .map(|i| i as f64 * 1e-3)
        .find(|&r| dopri5_r(unit * r) > 1.0 + 1e-9)
        .unwrap_or(f64::INFINITY)
}

/// Forward-difference Jacobian of the right-hand side at (t, y).
fn jacobian(sys: &mut SixDof<'_>, t: f64, y: &[f64]) -> DMatrix<f64> {
    let n = y.len();
    let mut f0 = vec![0.0; n];
    sys.derivative(t, y, &mut f0).unwrap();
    let mut j = DMatrix::zeros(n, n);
    let mut yp = y.to_vec();
    let mut f1 = vec![0.0; n];
    for c in 0..n {
        let d = (f64::EPSILON * y[c].abs().max(1e-5)).sqrt();
        yp[c] = y[c] + d;
        sys.derivative(t, &yp, &mut f1).unwrap();
        yp[c] = y[c];
        for r in 0..n {
            j[(r, c)] = (f1[r] - f0[r]) / d;
        }
    }
    j
}

fn main() {
    let mut args = std::env::args().skip(1).filter(|a| !a.starts_with("--"));
    let case = args.next().unwrap_or_else(|| "validation-vehicle.toml".into());
    let rtol: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1e-4);
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(&case);
    let setup = FlightSetup::from_case(&Case::from_path(&path).unwrap()).unwrap();
    let mut sys = SixDof {
        env: &setup.env,
        mass: setup.mass.as_ref(),
        aero: setup.aero.as_ref(),
        propulsion: setup.motor.as_ref().map_or(&NoThrust, |m| m.as_propulsion()),
        options: setup.options,
        last_evaluation: None,
    };
    let mut y = setup.initial_state();
    let settings = IntegratorSettings {
        rtol,
        atol: rtol * 100.0,
        ..Default::default()
    };
    let mut integ = Integrator::new(IntegratorKind::Dopri45, y.len(), settings).unwrap();
    let mut t = 0.0;
    let mut next_print = 2.0;
    println!("{case}, DOPRI5 at rtol {rtol:e}, atol {:e}", rtol * 100.0);
    println!("   t s   Mach  lambda (1/s)         |lambda| h s    |lambda h| |R(lambda h)| boundary |z|");
    while t < 80.0 {
        let info = integ.step(&mut sys, &mut t, &mut y, 80.0).unwrap();
        if t >= next_print {
            next_print += 4.0;
            let e = sys.evaluate(t, &y, None);
            let eig = jacobian(&mut sys, t, &y).complex_eigenvalues();
            let lam = eig
                .iter()
                .copied()
                .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                .unwrap();
            let z = lam * info.h;
            println!(
                "{t:6.1} {:6.3} {:8.3} {:+8.3}i {:7.2} {:6.3} {:9.3} {:9.3} {:9.3}",
                e.mach,
                lam.re,
                lam.im,
                lam.norm(),
                info.h,
                z.norm(),
                dopri5_r(z),
                boundary(lam)
            );
        }
    }
    println!("{} steps, {} rejected", integ.accepted_steps(), integ.rejected_steps());
}
