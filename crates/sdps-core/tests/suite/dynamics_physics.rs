//! The 6-DOF equations against conservation laws and analytic solutions:
//! torque-free rotation conserves angular momentum and kinetic energy (Euler's
//! equations with a full inertia tensor), a vacuum point mass follows the
//! Kepler orbit, and the integrators converge at their theoretical orders.

use nalgebra::UnitQuaternion;
use nalgebra::{Matrix3, Vector3};
use sdps_core::dynamics::eom::{DynamicsOptions, Environment, SixDof};
use sdps_core::dynamics::models::{ConstantAero, ConstantMass, MassSample, NoThrust};
use sdps_core::dynamics::state::{self, RigidBodyState};
use sdps_core::dynamics::EarthFrame;
use sdps_core::env::earth::{EarthShape, WGS84_GM_M3_S2};
use sdps_core::env::{Atmosphere, Gravity, GravityModel, Wind};
use sdps_core::integrate::{Integrator, IntegratorKind, IntegratorSettings};

fn vacuum_env(gravity: GravityModel) -> Environment {
    Environment {
        atmosphere: Atmosphere::default(),
        wind: Wind::Calm,
        gravity: Gravity {
            model: gravity,
            shape: EarthShape::Wgs84,
            omega_rad_s: 0.0,
        },
        earth: EarthFrame::Round {
            shape: EarthShape::Wgs84,
            omega_rad_s: 0.0,
        },
    }
}

/// An asymmetric body with all three products of inertia non-zero.
fn asymmetric_mass() -> ConstantMass {
    ConstantMass(MassSample {
        mass_kg: 10.0,
        cg_body_m: Vector3::zeros(),
        inertia_kg_m2: Matrix3::new(2.0, -0.3, -0.2, -0.3, 5.0, -0.4, -0.2, -0.4, 6.5),
        inertia_rate_kg_m2_s: Matrix3::zeros(),
    })
}

fn integrate(sys: &mut SixDof, kind: IntegratorKind, settings: IntegratorSettings, y: &mut [f64], t_end: f64) {
    let mut integ = Integrator::new(kind, y.len(), settings).unwrap();
    let mut t = 0.0;
    while t < t_end - 1e-12 {
        integ.step(sys, &mut t, y, t_end).unwrap();
    }
}

fn high_orbit_state(omega: Vector3<f64>) -> Vec<f64> {
    // A body high above the atmosphere (1000 km) so that no air acts on it.
    let r = 6_378_137.0 + 1.0e6;
    RigidBodyState {
        position_inertial_m: Vector3::new(r, 0.0, 0.0),
        velocity_inertial_m_s: Vector3::new(0.0, (WGS84_GM_M3_S2 / r).sqrt(), 0.0),
        q_body_to_inertial: UnitQuaternion::from_euler_angles(0.3, -0.2, 0.1),
        omega_body_rad_s: omega,
        extra: vec![],
    }
    .to_vec()
}

fn momentum_and_energy(mass: &MassSample, y: &[f64]) -> (Vector3<f64>, f64) {
    let q = state::attitude(y);
    let w = state::rates(y);
    let h_body = mass.inertia_kg_m2 * w;
    (q * h_body, 0.5 * w.dot(&h_body))
}

#[test]
fn torque_free_body_conserves_angular_momentum_and_energy() {
    let env = vacuum_env(GravityModel::Spherical);
    let mass = asymmetric_mass();
    let aero = ConstantAero::drag_only(0.01, 0.0);
    let mut sys = SixDof {
        env: &env,
        mass: &mass,
        aero: &aero,
        propulsion: &NoThrust,
        options: DynamicsOptions::default(),
        last_evaluation: None,
    };
    // Spinning mostly about the intermediate axis: the motion tumbles (Dzhanibekov),
    // which exercises every term of Euler's equations.
    let mut y = high_orbit_state(Vector3::new(0.05, 2.0, 0.1));
    let (h0, e0) = momentum_and_energy(&mass.0, &y);
    let settings = IntegratorSettings {
        step_s: 1e-3,
        ..IntegratorSettings::default()
    };
    integrate(&mut sys, IntegratorKind::Rk4, settings, &mut y, 100.0);
    let (h1, e1) = momentum_and_energy(&mass.0, &y);
    let dh = (h1 - h0).norm() / h0.norm();
    let de = (e1 - e0).abs() / e0;
    println!("RK4 dt = 1 ms over 100 s: |dH|/|H| = {dh:.2e}, dE/E = {de:.2e}");
    // RK4's local error at w dt = 2e-3 rad is ~(w dt)^5 ~ 3e-14; over 1e5 steps the
    // drift stays far below the 1e-9 the issue asks for.
    assert!(dh < 1e-9, "angular momentum drift {dh:e}");
    assert!(de < 1e-9, "energy drift {de:e}");
    // The body really tumbled: the rate about the body y axis changed sign at least once
    // or moved far from its start.
    assert!((state::rates(&y) - Vector3::new(0.05, 2.0, 0.1)).norm() > 0.1);
}

/// Solves Kepler's equation E - e sin E = M by Newton's method.
fn eccentric_anomaly(m: f64, e: f64) -> f64 {
    let mut ea = m + e * m.sin();
    for _ in 0..50 {
        let d = (ea - e * ea.sin() - m) / (1.0 - e * ea.cos());
        ea -= d;
        if d.abs() < 1e-15 {
            break;
        }
    }
    ea
}

#[test]
fn vacuum_point_mass_follows_kepler() {
    let env = vacuum_env(GravityModel::Spherical);
    let mass = asymmetric_mass();
    let aero = ConstantAero::drag_only(0.01, 0.0);
    let mut sys = SixDof {
        env: &env,
        mass: &mass,
        aero: &aero,
        propulsion: &NoThrust,
        options: DynamicsOptions::default(),
        last_evaluation: None,
    };
    // Perigee 1000 km above the equatorial radius, eccentricity 0.1: never enters the atmosphere.
    let mu = WGS84_GM_M3_S2;
    let rp = 6_378_137.0 + 1.0e6;
    let e = 0.1;
    let a = rp / (1.0 - e);
    let vp = (mu * (1.0 + e) / rp).sqrt();
    let mut y = RigidBodyState {
        position_inertial_m: Vector3::new(rp, 0.0, 0.0),
        velocity_inertial_m_s: Vector3::new(0.0, vp * 0.8f64.cos(), vp * 0.8f64.sin()),
        q_body_to_inertial: UnitQuaternion::identity(),
        omega_body_rad_s: Vector3::zeros(),
        extra: vec![],
    }
    .to_vec();
    let period = 2.0 * std::f64::consts::PI * (a * a * a / mu).sqrt();
    let t_end = 0.37 * period;
    let settings = IntegratorSettings {
        rtol: 1e-12,
        atol: 1e-6,
        max_step_s: 30.0,
        ..IntegratorSettings::default()
    };
    integrate(&mut sys, IntegratorKind::Dopri45, settings, &mut y, t_end);
    // Analytic position at t_end in the orbital plane, rotated by the inclination.
    let n = (mu / (a * a * a)).sqrt();
    let ea = eccentric_anomaly(n * t_end, e);
    let (x_p, y_p) = (a * (ea.cos() - e), a * (1.0 - e * e).sqrt() * ea.sin());
    let expected = Vector3::new(x_p, y_p * 0.8f64.cos(), y_p * 0.8f64.sin());
    let err = (state::position(&y) - expected).norm();
    println!("Kepler: position error after {t_end:.0} s = {err:.3e} m");
    // Tolerance: 1 cm over ~2500 km of arc at rtol 1e-12 (the integrator's error bound is ~1e-12 a).
    assert!(err < 1e-2, "position error {err} m");
}

/// Final state of the tumbling NASA brick on the J2 Earth after 10 s at step dt.
fn brick_after(kind: IntegratorKind, dt: f64) -> Vec<f64> {
    let env = Environment {
        atmosphere: Atmosphere::default(),
        wind: Wind::Calm,
        gravity: Gravity::wgs84(GravityModel::J2),
        earth: EarthFrame::wgs84_rotating(),
    };
    let mass = ConstantMass(MassSample {
        mass_kg: 2.26796185,
        cg_body_m: Vector3::zeros(),
        inertia_kg_m2: Matrix3::from_diagonal(&Vector3::new(0.002568217, 0.008421011, 0.009754656)),
        inertia_rate_kg_m2_s: Matrix3::zeros(),
    });
    let aero = ConstantAero::drag_only(0.02, 0.0);
    let mut sys = SixDof {
        env: &env,
        mass: &mass,
        aero: &aero,
        propulsion: &NoThrust,
        options: DynamicsOptions::default(),
        last_evaluation: None,
    };
    let mut y = RigidBodyState {
        position_inertial_m: Vector3::new(6_387_281.0, 0.0, 0.0),
        velocity_inertial_m_s: Vector3::new(0.0, 465.76788, 0.0),
        q_body_to_inertial: UnitQuaternion::identity(),
        omega_body_rad_s: Vector3::new(10.0, 20.0, 30.0).map(f64::to_radians),
        extra: vec![],
    }
    .to_vec();
    let settings = IntegratorSettings {
        step_s: dt,
        ..IntegratorSettings::default()
    };
    integrate(&mut sys, kind, settings, &mut y, 10.0);
    y
}

fn state_error(a: &[f64], b: &[f64]) -> f64 {
    // Attitude (quaternion) and rate errors dominate; position errors are tiny here.
    let dq = (state::raw_quaternion(a) - state::raw_quaternion(b)).norm();
    let dw = (state::rates(a) - state::rates(b)).norm();
    dq + dw
}

#[test]
fn rk4_converges_at_fourth_order_and_euler_at_first() {
    let reference = brick_after(IntegratorKind::Rk4, 1e-4);
    let order = |kind: IntegratorKind, steps: &[f64]| -> Vec<f64> {
        let errors: Vec<f64> = steps
            .iter()
            .map(|&dt| state_error(&brick_after(kind, dt), &reference))
            .collect();
        println!("{kind:?}: errors {errors:?} at steps {steps:?}");
        errors
            .windows(2)
            .zip(steps.windows(2))
            .map(|(e, h)| (e[0] / e[1]).ln() / (h[0] / h[1]).ln())
            .collect()
    };
    let rk4 = order(IntegratorKind::Rk4, &[0.04, 0.02, 0.01]);
    let euler = order(IntegratorKind::Euler, &[0.004, 0.002, 0.001]);
    println!("observed orders: RK4 {rk4:?}, Euler {euler:?}");
    // Observed orders from successive halvings; 0.3 of slack covers the pre-asymptotic
    // range of the coarsest steps.
    for p in rk4 {
        assert!((p - 4.0).abs() < 0.3, "RK4 order {p}");
    }
    for p in euler {
        assert!((p - 1.0).abs() < 0.3, "Euler order {p}");
    }
}
