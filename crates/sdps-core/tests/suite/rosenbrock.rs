//! The Rosenbrock-W method ROS34PW2 against closed forms: its order (with the
//! finite-difference Jacobian, and as the explicit method it is with W = 0,
//! which is what makes it a W-method), its stability far beyond the explicit
//! methods' limit, the order of its dense output, event location on it, and
//! the validation vehicle's flight (the step no longer held by the weathercock
//! oscillation).

use sdps_core::case::Case;
use sdps_core::flight::FlightSetup;
use sdps_core::integrate::{
    ButcherTableau, Direction, Integrator, IntegratorKind, IntegratorSettings, OdeSystem, ROS34PW2,
};
use sdps_core::SdpsResult;
use std::path::PathBuf;

/// y' = y cos t (non-autonomous, nonlinear in t), y(0) = 1: y = exp(sin t).
struct ExpSin;
impl OdeSystem for ExpSin {
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        dydt[0] = y[0] * t.cos();
        // A second, nonlinear component: z' = -z^2, z(0) = 1: z = 1 / (1 + t).
        dydt[1] = -y[1] * y[1];
        Ok(())
    }
}

fn exp_sin_exact(t: f64) -> [f64; 2] {
    [t.sin().exp(), 1.0 / (1.0 + t)]
}

/// Every step exactly h: the tolerance is so loose that no step is rejected,
/// and the step may neither grow nor shrink.
fn forced(h: f64) -> IntegratorSettings {
    IntegratorSettings {
        step_s: h,
        rtol: 1e3,
        atol: 1e3,
        min_step_s: h,
        max_step_s: h,
    }
}

/// Global error at t = 2 of ExpSin with fixed steps h.
fn global_error(mut integ: Integrator, h: f64) -> f64 {
    let (mut t, mut y) = (0.0, vec![1.0, 1.0]);
    let t_end = 2.0;
    while t < t_end {
        let info = integ.step(&mut ExpSin, &mut t, &mut y, t_end).unwrap();
        assert!((info.h - h).abs() < 1e-12 || t == t_end);
    }
    let exact = exp_sin_exact(t_end);
    (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs())
}

/// Observed order log2(e(h) / e(h/2)).
fn observed_order(make: impl Fn(f64) -> Integrator, h: f64) -> f64 {
    let (e1, e2) = (global_error(make(h), h), global_error(make(h / 2.0), h / 2.0));
    (e1 / e2).log2()
}

#[test]
fn ros34pw2_converges_with_order_three() {
    // Rang & Angermann (2005): order 3. The observed order from h = 0.05 and
    // 0.025 on a smooth problem lies within 0.25 of it (the next error term is
    // O(h^4), a few per cent of the leading one at these steps).
    let p = observed_order(
        |h| Integrator::new(IntegratorKind::Ros34pw2, 2, forced(h)).unwrap(),
        0.05,
    );
    assert!((p - 3.0).abs() < 0.25, "observed order {p}");
}

/// ROS34PW2 with W = 0: the explicit Runge-Kutta method (alpha, b).
static ROS34PW2_EXPLICIT: ButcherTableau = ButcherTableau {
    b_err: None,
    ..ROS34PW2.explicit
};

#[test]
fn ros34pw2_with_w_zero_is_still_order_three() {
    // A W-method keeps its order for any W (HNW II §IV.7); W = 0 makes it
    // the explicit method (alpha, b), which must therefore be of order 3 too.
    // A classical Rosenbrock method (e.g. Rodas) drops to order 1 or 2 here.
    let p = observed_order(
        |h| Integrator::with_tableau(&ROS34PW2_EXPLICIT, 2, IntegratorSettings { step_s: h, ..forced(h) }).unwrap(),
        0.05,
    );
    assert!((p - 3.0).abs() < 0.25, "observed order {p}");
    // The embedded weights (b_hat) with W = 0: order 2.
    static EMBEDDED: ButcherTableau = ButcherTableau {
        b: match ROS34PW2.explicit.b_err {
            Some(b) => b,
            None => &[],
        },
        b_err: None,
        ..ROS34PW2.explicit
    };
    let p2 = observed_order(
        |h| Integrator::with_tableau(&EMBEDDED, 2, IntegratorSettings { step_s: h, ..forced(h) }).unwrap(),
        0.05,
    );
    assert!((p2 - 2.0).abs() < 0.25, "embedded observed order {p2}");
}

/// A stiff, weakly damped oscillator driven slowly, like the weathercock
/// oscillation of a rocket at high dynamic pressure:
/// x'' + 2 zeta w x' + w^2 (x - sin t) = 0, w = 1000 rad/s, zeta = 0.1
/// (eigenvalues -100 +- 995i). Started on the particular solution, the exact
/// solution is that solution: x = Im(H e^{it}), H = w^2 / (w^2 - 1 + 2 i zeta w).
struct DrivenOscillator;
const OMEGA: f64 = 1000.0;
const ZETA: f64 = 0.1;
impl OdeSystem for DrivenOscillator {
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        dydt[0] = y[1];
        dydt[1] = -2.0 * ZETA * OMEGA * y[1] - OMEGA * OMEGA * (y[0] - t.sin());
        Ok(())
    }
}

fn driven_exact(t: f64) -> [f64; 2] {
    let (w2, d) = (OMEGA * OMEGA, 2.0 * ZETA * OMEGA);
    // H = w2 / (a + i b), a = w2 - 1, b = d.
    let (a, b) = (w2 - 1.0, d);
    let den = a * a + b * b;
    let (hr, hi) = (w2 * a / den, -w2 * b / den);
    // x = Im((hr + i hi)(cos t + i sin t)) = hr sin t + hi cos t.
    [hr * t.sin() + hi * t.cos(), hr * t.cos() - hi * t.sin()]
}

#[test]
fn ros34pw2_is_stable_far_beyond_the_explicit_stability_limit() {
    let settings = IntegratorSettings {
        step_s: 1e-3,
        rtol: 1e-4,
        atol: 1e-4,
        min_step_s: 1e-12,
        max_step_s: 10.0,
    };
    let t_end = 10.0;
    let fly = |kind| {
        let mut integ = Integrator::new(kind, 2, settings).unwrap();
        let (mut t, mut y) = (0.0, driven_exact(0.0).to_vec());
        let (mut lambda_h, mut max_err) = (vec![], 0.0f64);
        while t < t_end {
            let info = integ.step(&mut DrivenOscillator, &mut t, &mut y, t_end).unwrap();
            lambda_h.push(OMEGA * info.h);
            max_err = max_err.max((y[0] - driven_exact(t)[0]).abs());
        }
        // The median step: single steps of an explicit method may pass its
        // boundary while the controller oscillates about it.
        lambda_h.sort_by(f64::total_cmp);
        let median = lambda_h[lambda_h.len() / 2];
        eprintln!(
            "{kind:?}: {} steps, median |lambda h| {median:.2}, error {max_err:.2e}",
            lambda_h.len()
        );
        (integ.accepted_steps(), median, max_err)
    };
    let (ros_steps, ros_lambda_h, ros_err) = fly(IntegratorKind::Ros34pw2);
    let (dopri_steps, dopri_lambda_h, _) = fly(IntegratorKind::Dopri45);
    // DOPRI5's stability region ends at |lambda h| of about 3.3 along this
    // eigenvalue's direction (HNW I Fig. IV.2.1): 10 s at w = 1000 rad/s needs
    // at least 3,000 steps, and its median step stays below that bound.
    assert!(dopri_steps > 2_500, "DOPRI5 steps {dopri_steps}");
    assert!(dopri_lambda_h < 3.5, "DOPRI5 |lambda h| {dopri_lambda_h}");
    // ROS34PW2 is L-stable: the step follows the slow solution (period 2 pi s),
    // at |lambda h| beyond 30, ten times DOPRI5's limit.
    assert!(ros_lambda_h > 30.0, "ROS34PW2 |lambda h| {ros_lambda_h}");
    assert!(
        ros_steps < dopri_steps / 5,
        "ROS34PW2 {ros_steps} steps, DOPRI5 {dopri_steps}"
    );
    // The solution is of amplitude 1. At rtol = atol = 1e-4 the error of each
    // step is held below 1e-4, and the stiff mode damps what earlier steps
    // left (no accumulation along it), so the global error stays below the
    // tolerance (measured 1.1e-7 in 107 steps at a median |lambda h| of 88;
    // DOPRI5: 3,913 steps at a median |lambda h| of 2.5).
    assert!(ros_err < 1e-4, "ROS34PW2 error {ros_err}");
}

/// Largest error of the dense output over one step of h from the exact state,
/// at interior points of the step.
fn dense_error(h: f64) -> f64 {
    let mut integ = Integrator::new(IntegratorKind::Ros34pw2, 2, forced(h)).unwrap();
    let t0 = 0.3;
    let (mut t, mut y) = (t0, exp_sin_exact(t0).to_vec());
    integ.step(&mut ExpSin, &mut t, &mut y, 10.0).unwrap();
    let mut out = [0.0; 2];
    let mut worst = 0.0f64;
    for theta in [0.2, 0.4, 0.5, 0.6, 0.8] {
        let tm = t0 + theta * h;
        integ.dense(tm, &mut out);
        let exact = exp_sin_exact(tm);
        worst = worst.max((out[0] - exact[0]).abs()).max((out[1] - exact[1]).abs());
    }
    worst
}

#[test]
fn ros34pw2_dense_output_is_of_order_three() {
    // A dense output of order 3 has a local error O(h^4) inside the step: one
    // step from the exact state at h and h/2 gives a ratio of about 2^4. The
    // observed local order lies within 0.3 of 4 (the O(h^5) term at h = 0.1).
    let (e1, e2) = (dense_error(0.1), dense_error(0.05));
    let p = (e1 / e2).log2();
    assert!((p - 4.0).abs() < 0.3, "dense output local order {p} ({e1:e}, {e2:e})");
    // Ends of the step: the stored states exactly.
    let mut integ = Integrator::new(IntegratorKind::Ros34pw2, 2, forced(0.1)).unwrap();
    let (mut t, mut y) = (0.0, vec![1.0, 1.0]);
    integ.step(&mut ExpSin, &mut t, &mut y, 10.0).unwrap();
    let mut out = [0.0; 2];
    integ.dense(0.1, &mut out);
    assert_eq!(out.to_vec(), y);
    integ.dense(0.0, &mut out);
    assert_eq!(out, [1.0, 1.0]);
}

/// Vertical flight with linear drag, [z, v]: v' = -g - k v. From v0 at z = 0
/// the apogee is at t = ln(1 + k v0 / g) / k.
struct DraggedBall;
const G: f64 = 9.81;
const K: f64 = 0.05;
impl OdeSystem for DraggedBall {
    fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        dydt[0] = y[1];
        dydt[1] = -G - K * y[1];
        Ok(())
    }
}

#[test]
fn events_are_located_on_the_ros34pw2_dense_output() {
    let v0 = 300.0;
    let t_apogee = (1.0 + K * v0 / G).ln() / K;
    // Ground impact: z(t) = (v0 + g/k)(1 - e^{-kt})/k - g t / k = 0, solved
    // by Newton's method to round-off.
    let z = |t: f64| (v0 + G / K) * (1.0 - (-K * t).exp()) / K - G * t / K;
    let dz = |t: f64| (v0 + G / K) * (-K * t).exp() - G / K;
    let mut t_impact = 2.0 * v0 / G;
    for _ in 0..50 {
        t_impact -= z(t_impact) / dz(t_impact);
    }
    let settings = IntegratorSettings {
        step_s: 0.01,
        rtol: 1e-8,
        atol: 1e-8,
        min_step_s: 1e-12,
        max_step_s: 10.0,
    };
    let mut integ = Integrator::new(IntegratorKind::Ros34pw2, 2, settings).unwrap();
    let (mut t, mut y) = (0.0, vec![0.0, v0]);
    let (mut apogee, mut impact) = (None, None);
    let mut at = [0.0; 2];
    let event_tol_s = 1e-6;
    while impact.is_none() && t < 100.0 {
        integ.step(&mut DraggedBall, &mut t, &mut y, 100.0).unwrap();
        if let Some(hit) = integ.locate_event(|_, y| y[1], Direction::Falling, event_tol_s, &mut at) {
            apogee = Some(hit.t);
        }
        if let Some(hit) = integ.locate_event(|_, y| y[0], Direction::Falling, event_tol_s, &mut at) {
            impact = Some(hit.t);
        }
    }
    // The located time lies within the event tolerance after the root of the
    // interpolated event function; that root differs from the true one by the
    // solution's error over the event function's slope: at rtol 1e-8 about
    // 1e-8 m/s over g (apogee) and 1e-6 m over 60 m/s (impact), far below
    // the tolerance. So the event is within 1e-6 s after the true time, and
    // not more than 1e-7 s before it.
    for (name, found, exact) in [("apogee", apogee, t_apogee), ("impact", impact, t_impact)] {
        let found = found.unwrap_or_else(|| panic!("{name} not found"));
        let d = found - exact;
        assert!(
            d > -1e-7 && d < event_tol_s + 1e-7,
            "{name}: {found} s vs {exact} s ({d:e})"
        );
    }
}

fn validation_vehicle(kind: IntegratorKind, rtol: f64) -> sdps_core::flight::Summary {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/validation-vehicle.toml");
    let mut case = Case::from_path(&path).unwrap();
    case.simulation.integrator = kind;
    case.simulation.rtol = rtol;
    case.simulation.atol = 100.0 * rtol;
    FlightSetup::from_case(&case).unwrap().run(false).summary
}

#[test]
fn ros34pw2_lifts_the_step_cap_on_the_validation_vehicle() {
    // DOPRI5 at rtol 1e-10 is converged to about 1e-7 in apogee (timestep-study.md).
    let reference = validation_vehicle(IntegratorKind::Dopri45, 1e-10);
    let loose = validation_vehicle(IntegratorKind::Ros34pw2, 1e-4);
    let tight = validation_vehicle(IntegratorKind::Ros34pw2, 1e-6);
    // DOPRI5 takes about 780 steps at any rtol from 1e-4 to 1e-7, held by the
    // weathercock oscillation; ROS34PW2 takes 96 at rtol 1e-4 and 304 at 1e-6
    // (docs/validation/timestep-study.md), about twice as many per decade as
    // its order predicts (h ~ rtol^(1/3): a factor 2.15 per decade).
    assert!(loose.steps < 250, "{} steps at rtol 1e-4", loose.steps);
    assert!(tight.steps > 2 * loose.steps, "{} vs {}", tight.steps, loose.steps);
    let apogee = |s: &sdps_core::flight::Summary| s.apogee_agl_m.unwrap();
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    // The convergence study's bar: within 0.01 % of the converged apogee and
    // maximum Mach at rtol 1e-6 (measured 1.6e-6 and 4e-7), and within 0.1 %
    // at rtol 1e-4 (measured 3.1e-4, where DOPRI5 is off by 8.8e-3 after 774
    // steps).
    assert!(rel(apogee(&tight), apogee(&reference)) < 1e-4);
    assert!(rel(apogee(&loose), apogee(&reference)) < 1e-3);
    assert!(rel(tight.max_mach, reference.max_mach) < 1e-4);
}
