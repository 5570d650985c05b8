//! Integrator tests against analytic solutions.
//!
//! Every tolerance below is justified where it is used: either by the
//! method's known error behaviour or by a measured value with a margin.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::f64::consts::PI;

use serde::de::value::{Error as DeError, MapDeserializer, StrDeserializer};
use serde::de::IntoDeserializer;
use serde::Deserialize;

use sdps_core::integrate::{
    find_crossing, ButcherTableau, Direction, FnSystem, Integrator, IntegratorKind, IntegratorSettings, OdeSystem,
    DORMAND_PRINCE_54, EULER, RK4,
};
use sdps_core::{SdpsError, SdpsResult};

// ---------------------------------------------------------------------------
// Allocation counter: counts heap allocations made by the current thread, so
// that tests running in parallel do not disturb each other.

struct CountingAlloc;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn count_allocation() {
    // `try_with`: the thread-local may already be gone during thread exit.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_allocation();
        System.alloc(layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count_allocation();
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_allocation();
        System.realloc(ptr, layout, new_size)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

fn allocations() -> u64 {
    ALLOCATIONS.with(|c| c.get())
}

// ---------------------------------------------------------------------------
// Test systems.

/// y' = -y, y(t) = y0 exp(-t).
struct Decay;
impl OdeSystem for Decay {
    fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        dydt[0] = -y[0];
        Ok(())
    }
}

/// x'' = -x as [x, v]; from [1, 0]: x = cos t, v = -sin t.
struct Oscillator;
impl OdeSystem for Oscillator {
    fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        dydt[0] = y[1];
        dydt[1] = -y[0];
        Ok(())
    }
}

fn oscillator_exact(t: f64) -> [f64; 2] {
    [t.cos(), -t.sin()]
}

/// Planar two-body problem, [x, y, vx, vy], gravitational parameter mu.
struct Kepler {
    mu: f64,
}
impl OdeSystem for Kepler {
    fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        let r2 = y[0] * y[0] + y[1] * y[1];
        let r3 = r2 * r2.sqrt();
        dydt[0] = y[2];
        dydt[1] = y[3];
        dydt[2] = -self.mu * y[0] / r3;
        dydt[3] = -self.mu * y[1] / r3;
        Ok(())
    }
}

/// Vertical ballistic flight, [z, vz], z'' = -g.
struct Ball {
    g: f64,
}
impl OdeSystem for Ball {
    fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        dydt[0] = y[1];
        dydt[1] = -self.g;
        Ok(())
    }
}

fn fixed(step_s: f64) -> IntegratorSettings {
    IntegratorSettings {
        step_s,
        ..IntegratorSettings::default()
    }
}

fn adaptive(tol: f64) -> IntegratorSettings {
    IntegratorSettings {
        step_s: 0.01,
        rtol: tol,
        atol: tol,
        min_step_s: 1e-12,
        max_step_s: 10.0,
    }
}

/// Integrates from (t0, y0) to t_end; returns the final state and the number
/// of accepted steps. Checks that the run ends exactly on t_end.
fn run(integ: &mut Integrator, sys: &mut impl OdeSystem, t0: f64, y0: &[f64], t_end: f64) -> (Vec<f64>, u64) {
    let mut t = t0;
    let mut y = y0.to_vec();
    let mut steps = 0;
    while t < t_end {
        integ.step(sys, &mut t, &mut y, t_end).unwrap();
        steps += 1;
    }
    assert_eq!(t, t_end, "the last step must land exactly on t_end");
    (y, steps)
}

/// Least-squares slope of ln(err) against ln(h): the observed order.
fn fitted_order(hs: &[f64], errs: &[f64]) -> f64 {
    let n = hs.len() as f64;
    let xs: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

fn diff_norm(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// Observed orders of a fixed-step integrator (built by `make(h, dim)`) on
/// the decay problem over [0, 1] and on the oscillator over one period, with
/// `ns` steps. Also checks the step count and the landing on t_end.
fn observed_orders(make: &dyn Fn(f64, usize) -> Integrator, ns: &[u32]) -> (f64, f64) {
    let (mut hs_d, mut errs_d, mut hs_o, mut errs_o) = (vec![], vec![], vec![], vec![]);
    for &n in ns {
        let h = 1.0 / f64::from(n);
        let mut integ = make(h, 1);
        let (y, steps) = run(&mut integ, &mut Decay, 0.0, &[1.0], 1.0);
        assert_eq!(steps, u64::from(n));
        hs_d.push(h);
        errs_d.push((y[0] - (-1.0f64).exp()).abs());

        let t_end = 2.0 * PI;
        let h = t_end / f64::from(n);
        let mut integ = make(h, 2);
        let (y, steps) = run(&mut integ, &mut Oscillator, 0.0, &[1.0, 0.0], t_end);
        assert_eq!(steps, u64::from(n));
        hs_o.push(h);
        errs_o.push(diff_norm(&y, &oscillator_exact(t_end)));
    }
    println!("decay errors {errs_d:?}, oscillator errors {errs_o:?}");
    (fitted_order(&hs_d, &errs_d), fitted_order(&hs_o, &errs_o))
}

// ---------------------------------------------------------------------------
// Tableaus: catch transcription errors directly on the coefficients.

/// Checks the quadrature conditions sum b_i c_i^(k-1) = 1/k and the linear
/// (stability-function) conditions b^T A^(k-1) 1 = 1/k! for k = 1..=order.
/// Together they are necessary for the order and catch most typos; the
/// convergence tests below catch the rest.
fn check_order_conditions(tab: &ButcherTableau, b: &[f64], order: u32) {
    let s = tab.stages();
    let mut v = vec![1.0; s]; // A^(k-1) 1
    let mut factorial = 1.0;
    for k in 1..=order {
        factorial *= f64::from(k);
        let quad: f64 = b.iter().zip(tab.c).map(|(b, c)| b * c.powi(k as i32 - 1)).sum();
        assert!(
            (quad - 1.0 / f64::from(k)).abs() < 1e-14,
            "{}: quadrature condition k={k}: {quad}",
            tab.name
        );
        let lin: f64 = b.iter().zip(&v).map(|(b, v)| b * v).sum();
        assert!(
            (lin - 1.0 / factorial).abs() < 1e-14,
            "{}: linear condition k={k}: {lin}",
            tab.name
        );
        let next: Vec<f64> = (0..s)
            .map(|i| tab.a[i].iter().zip(&v).map(|(a, v)| a * v).sum())
            .collect();
        v = next;
    }
}

#[test]
fn tableaus_are_consistent_and_satisfy_order_conditions() {
    for tab in [&EULER, &RK4, &DORMAND_PRINCE_54] {
        tab.validate().unwrap();
        check_order_conditions(tab, tab.b, u32::from(tab.order));
    }
    let dp = &DORMAND_PRINCE_54;
    check_order_conditions(dp, dp.b_err.unwrap(), u32::from(dp.embedded_order));
    // The quartic correction of the dense output must vanish on solutions
    // the cubic Hermite interpolant already reproduces (y' = 1, t, t^2):
    // sum d_i c_i^k = 0 for k = 0, 1, 2.
    let d = dp.dense.unwrap();
    for k in 0..3 {
        let s: f64 = d.iter().zip(dp.c).map(|(d, c)| d * c.powi(k)).sum();
        assert!(s.abs() < 1e-13, "sum d c^{k} = {s}");
    }
}

#[test]
fn dopri_dense_output_is_exact_for_quartic_solutions() {
    // y' = t^3, y = t^4 / 4. DOPRI5's 5th-order weights integrate a cubic
    // exactly and its order-4 continuous extension reproduces a quartic, so
    // only roundoff (~1e-16) remains; 1e-14 leaves margin.
    let mut sys = FnSystem::new(|t, _y, dy| {
        dy[0] = t * t * t;
        Ok(())
    });
    let settings = IntegratorSettings {
        step_s: 1.0,
        max_step_s: 1.0,
        ..adaptive(1e-6)
    };
    let mut integ = Integrator::new(IntegratorKind::Dopri45, 1, settings).unwrap();
    let (mut t, mut y) = (0.0, [0.0]);
    let info = integ.step(&mut sys, &mut t, &mut y, 1.0).unwrap();
    assert_eq!((info.t_prev, info.t_new, info.rejected_count), (0.0, 1.0, 0));
    assert!((y[0] - 0.25).abs() < 1e-14);
    let mut out = [0.0];
    for i in 1..10 {
        let ti = f64::from(i) / 10.0;
        integ.dense(ti, &mut out);
        assert!((out[0] - ti.powi(4) / 4.0).abs() < 1e-14, "t={ti}: {}", out[0]);
    }
}

// ---------------------------------------------------------------------------
// Convergence orders.

#[test]
fn euler_converges_with_order_one() {
    // Step counts large enough for the leading error term to dominate: the
    // next term is relatively O(h) (< 2 % here; on the oscillator the
    // amplitude grows like exp(T h / 2), slope 1 + T h / 4 < 1.004), which
    // moves the fitted slope far less than the ±0.15 allowed.
    let make = |h: f64, dim: usize| Integrator::new(IntegratorKind::Euler, dim, fixed(h)).unwrap();
    let (od, oo) = observed_orders(&make, &[400, 800, 1600, 3200]);
    println!("euler observed orders: decay {od:.4}, oscillator {oo:.4}");
    assert!((od - 1.0).abs() <= 0.15, "decay order {od}");
    assert!((oo - 1.0).abs() <= 0.15, "oscillator order {oo}");
}

#[test]
fn rk4_converges_with_order_four() {
    // h from 0.1 (decay) / 0.31 (oscillator) down by 8: the O(h^5) term is
    // relatively O(h) and the smallest errors (~1e-11) stay far above
    // roundoff (~1e-15 after 80 steps), so the slope is within ±0.15 of 4.
    let make = |h: f64, dim: usize| Integrator::new(IntegratorKind::Rk4, dim, fixed(h)).unwrap();
    let (od, oo) = observed_orders(&make, &[10, 20, 40, 80]);
    println!("rk4 observed orders: decay {od:.4}, oscillator {oo:.4}");
    assert!((od - 4.0).abs() <= 0.15, "decay order {od}");
    assert!((oo - 4.0).abs() <= 0.15, "oscillator order {oo}");
}

/// DOPRI5 with a step forced constant (max_step_s = step_s, tolerances so
/// loose that every step is accepted): observed order 5 of the propagated
/// solution; and its embedded weights run as a fixed-step method: order 4.
#[test]
fn dopri_pair_has_orders_five_and_four() {
    let forced = |h: f64| IntegratorSettings {
        step_s: h,
        max_step_s: h,
        min_step_s: 0.0,
        rtol: 1e6,
        atol: 1e6,
    };
    let make = |h: f64, dim: usize| Integrator::new(IntegratorKind::Dopri45, dim, forced(h)).unwrap();
    // Smallest errors ~1e-12 (h = 0.0125 on the decay): still far above
    // roundoff.
    let (od, oo) = observed_orders(&make, &[10, 20, 40, 80]);
    println!("dopri5 observed orders: decay {od:.4}, oscillator {oo:.4}");
    assert!((od - 5.0).abs() <= 0.15, "decay order {od}");
    assert!((oo - 5.0).abs() <= 0.15, "oscillator order {oo}");

    static EMBEDDED: ButcherTableau = ButcherTableau {
        name: "dopri5-embedded",
        a: DORMAND_PRINCE_54.a,
        b: match DORMAND_PRINCE_54.b_err {
            Some(b) => b,
            None => &[],
        },
        b_err: None,
        c: DORMAND_PRINCE_54.c,
        order: 4,
        embedded_order: 0,
        fsal: false,
        dense: None,
    };
    let make = |h: f64, dim: usize| Integrator::with_tableau(&EMBEDDED, dim, fixed(h)).unwrap();
    let (od, oo) = observed_orders(&make, &[10, 20, 40, 80]);
    println!("dopri5 embedded observed orders: decay {od:.4}, oscillator {oo:.4}");
    assert!((od - 4.0).abs() <= 0.15, "decay order {od}");
    assert!((oo - 4.0).abs() <= 0.15, "oscillator order {oo}");
}

#[test]
fn fixed_step_shortens_the_last_step_to_land_on_t_max() {
    // 0.25 s steps towards 1.1 s: 4 full steps, then 0.1 s.
    let mut integ = Integrator::new(IntegratorKind::Rk4, 1, fixed(0.25)).unwrap();
    let (mut t, mut y) = (0.0, [1.0]);
    let mut hs = vec![];
    while t < 1.1 {
        hs.push(integ.step(&mut Decay, &mut t, &mut y, 1.1).unwrap().h);
    }
    assert_eq!(t, 1.1);
    assert_eq!(hs.len(), 5);
    assert!((hs[4] - 0.1).abs() < 1e-15);
    // RK4 at h = 0.25: relative error ~ h^4/120 per unit time ~ 3e-5.
    assert!((y[0] - (-1.1f64).exp()).abs() < 1e-4);
    // Counters: 4 evaluations per step plus one for the first step's f(t0).
    assert_eq!(integ.accepted_steps(), 5);
    assert_eq!(integ.rejected_steps(), 0);
    assert_eq!(integ.evaluations(), 4 * 5 + 1);
}

// ---------------------------------------------------------------------------
// DOPRI5 with error control.

#[test]
fn dopri_oscillator_ten_periods_tight_tolerance() {
    let t_end = 20.0 * PI;
    let mut integ = Integrator::new(IntegratorKind::Dopri45, 2, adaptive(1e-10)).unwrap();
    let (y, steps) = run(&mut integ, &mut Oscillator, 0.0, &[1.0, 0.0], t_end);
    let err = diff_norm(&y, &oscillator_exact(t_end));
    println!(
        "dopri tol 1e-10: error {err:.3e}, {steps} steps, {} rejected, {} evaluations",
        integ.rejected_steps(),
        integ.evaluations()
    );
    // The required accuracy: 10 periods at rtol = atol = 1e-10 within 1e-8
    // (the global error grows about linearly with the number of steps).
    assert!(err < 1e-8, "error {err}");
    // FSAL: 6 evaluations per attempt after the first one (7).
    assert_eq!(
        integ.evaluations(),
        1 + 6 * (integ.accepted_steps() + integ.rejected_steps())
    );
}

#[test]
fn dopri_step_count_grows_as_tolerance_tightens() {
    let t_end = 20.0 * PI;
    let mut prev_steps = 0;
    for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let mut integ = Integrator::new(IntegratorKind::Dopri45, 2, adaptive(tol)).unwrap();
        let (y, steps) = run(&mut integ, &mut Oscillator, 0.0, &[1.0, 0.0], t_end);
        let err = diff_norm(&y, &oscillator_exact(t_end));
        println!("tol {tol:e}: {steps} steps, error {err:.3e}");
        // A 5th-order pair controlled on its 4th-order estimate takes
        // ~ tol^(-1/5) steps: tightening by 100 costs ~ 100^(1/5) = 2.5x;
        // ask for a conservative 1.5x.
        if prev_steps > 0 {
            assert!(
                steps as f64 > 1.5 * prev_steps as f64,
                "tol {tol}: {steps} steps vs {prev_steps}"
            );
        }
        prev_steps = steps;
    }
}

#[test]
fn dopri_dense_output_matches_exact_solution() {
    // One period at rtol = atol = 1e-8, 50 interior points. The local error
    // per step is controlled to ~1e-8 and the dense interpolant (order 4) has
    // an error of the same size; the global error over one period adds a few
    // times the tolerance. Allow 10x the tolerance.
    let tol = 1e-8;
    let t_end = 2.0 * PI;
    let mut integ = Integrator::new(IntegratorKind::Dopri45, 2, adaptive(tol)).unwrap();
    let probes: Vec<f64> = (0..50).map(|i| t_end * (f64::from(i) + 0.5) / 50.0).collect();
    let (mut t, mut y) = (0.0, [1.0, 0.0]);
    let mut out = [0.0; 2];
    let mut next = 0;
    let mut worst: f64 = 0.0;
    let mut interior = 0;
    while t < t_end {
        let info = integ.step(&mut Oscillator, &mut t, &mut y, t_end).unwrap();
        while next < probes.len() && probes[next] <= info.t_new {
            let tp = probes[next];
            assert!(tp >= info.t_prev);
            if tp > info.t_prev && tp < info.t_new {
                interior += 1;
            }
            integ.dense(tp, &mut out);
            worst = worst.max(diff_norm(&out, &oscillator_exact(tp)));
            next += 1;
        }
    }
    assert_eq!(next, 50);
    println!(
        "dense: worst error {worst:.3e} over 50 points ({interior} strictly interior), {} steps",
        integ.accepted_steps()
    );
    // The probes must really test interpolation, not the step ends.
    assert!(interior >= 40);
    assert!(worst < 10.0 * tol, "worst dense error {worst}");
}

#[test]
fn rk4_hermite_dense_output_is_fourth_order_accurate() {
    // Cubic Hermite on RK4 steps of 0.05 on the oscillator: interpolation
    // error <= h^4/384 * max|d4y/dt4| ~ 1.6e-8, plus the global RK4 error
    // over one period ~ T h^4/120 ~ 3e-7. Allow 1e-6.
    let h = 0.05;
    let mut integ = Integrator::new(IntegratorKind::Rk4, 2, fixed(h)).unwrap();
    let (mut t, mut y) = (0.0, [1.0, 0.0]);
    let mut out = [0.0; 2];
    let mut worst: f64 = 0.0;
    while t < 2.0 * PI {
        let info = integ.step(&mut Oscillator, &mut t, &mut y, 2.0 * PI).unwrap();
        for f in [0.25, 0.5, 0.75] {
            let tp = info.t_prev + f * info.h;
            integ.dense(tp, &mut out);
            worst = worst.max(diff_norm(&out, &oscillator_exact(tp)));
        }
    }
    println!("rk4 hermite worst error {worst:.3e}");
    assert!(worst < 1e-6, "{worst}");
}

// ---------------------------------------------------------------------------
// Kepler problem.

fn kepler_invariants(y: &[f64], mu: f64) -> (f64, f64) {
    let r = (y[0] * y[0] + y[1] * y[1]).sqrt();
    let energy = 0.5 * (y[2] * y[2] + y[3] * y[3]) - mu / r;
    let ang_mom = y[0] * y[3] - y[1] * y[2];
    (energy, ang_mom)
}

#[test]
fn dopri_kepler_orbit_conserves_invariants_and_closes() {
    // a = 1, mu = 1: period 2 pi. Start at periapsis r = a(1-e) with
    // v = sqrt(mu (1+e) / (a (1-e))); E = -mu/(2a), L = sqrt(mu a (1-e^2)).
    let mu: f64 = 1.0;
    for e in [0.0, 0.5] {
        let rp = 1.0 - e;
        let vp = (mu * (1.0 + e) / rp).sqrt();
        let y0 = [rp, 0.0, 0.0, vp];
        let (e0, l0) = kepler_invariants(&y0, mu);
        assert!((e0 + 0.5).abs() < 1e-15);
        assert!((l0 - (1.0 - e * e).sqrt()).abs() < 1e-15);

        let t_end = 2.0 * PI;
        let mut integ = Integrator::new(IntegratorKind::Dopri45, 4, adaptive(1e-12)).unwrap();
        let mut sys = Kepler { mu };
        let (mut t, mut y) = (0.0, y0.to_vec());
        let (mut worst_e, mut worst_l): (f64, f64) = (0.0, 0.0);
        while t < t_end {
            integ.step(&mut sys, &mut t, &mut y, t_end).unwrap();
            let (en, l) = kepler_invariants(&y, mu);
            worst_e = worst_e.max(((en - e0) / e0).abs());
            worst_l = worst_l.max(((l - l0) / l0).abs());
        }
        let closure = diff_norm(&y[..2], &y0[..2]);
        let vel_closure = diff_norm(&y[2..], &y0[2..]);
        println!(
            "kepler e={e}: {} steps ({} rejected), rel. energy drift {worst_e:.2e}, \
             rel. angular momentum drift {worst_l:.2e}, position closure {closure:.2e}, \
             velocity closure {vel_closure:.2e}",
            integ.accepted_steps(),
            integ.rejected_steps()
        );
        // DOPRI5 is not symplectic; the invariants drift by about the
        // accumulated local error, ~ steps * tol ~ 1e-10 at tol 1e-12.
        assert!(worst_e < 1e-9, "energy drift {worst_e}");
        assert!(worst_l < 1e-9, "angular momentum drift {worst_l}");
        // After one period the orbit closes; the position error is the
        // global error (same size as the drift, times the orbit scale ~1).
        assert!(closure < 1e-8, "closure {closure}");
        assert!(vel_closure < 1e-8 * vp, "velocity closure {vel_closure}");
    }
}

// ---------------------------------------------------------------------------
// Events.

/// Throws a ball up at v0 and returns (apogee time, impact time, state at
/// impact) found with the given integrator and event tolerance.
fn ball_events(integ: &mut Integrator, v0: f64, g: f64, tol_s: f64) -> (f64, f64, [f64; 2]) {
    let mut sys = Ball { g };
    let (mut t, mut y) = (0.0, [0.0, v0]);
    let mut scratch = [0.0; 2];
    let mut apogee = None;
    loop {
        integ.step(&mut sys, &mut t, &mut y, 100.0).unwrap();
        if let Some(hit) = integ.locate_event(|_t, y| y[1], Direction::Falling, tol_s, &mut scratch) {
            assert!(apogee.is_none(), "apogee found twice");
            assert!(!hit.rising);
            apogee = Some(hit.t);
        }
        // Height rising through zero never happens after launch from z = 0:
        // the first step starts at g = 0, which is not a crossing.
        assert!(integ
            .locate_event(|_t, y| y[0], Direction::Rising, tol_s, &mut scratch)
            .is_none());
        if let Some(hit) = integ.locate_event(|_t, y| y[0], Direction::Either, tol_s, &mut scratch) {
            assert!(!hit.rising);
            return (apogee.expect("apogee before impact"), hit.t, scratch);
        }
    }
}

#[test]
fn event_location_ball_rk4_coarse_step() {
    // RK4 integrates z'' = -g exactly (polynomial solution of degree 2) and
    // the cubic Hermite interpolant reproduces it, so the only error is the
    // root finder's, bounded by the requested 1e-6 s.
    let (v0, g) = (20.0, 9.81);
    let mut integ = Integrator::new(IntegratorKind::Rk4, 2, fixed(0.1)).unwrap();
    let (t_apo, t_imp, state) = ball_events(&mut integ, v0, g, 1e-6);
    let t_exact = 2.0 * v0 / g;
    println!(
        "rk4: impact {t_imp} (err {:.2e}), apogee {t_apo} (err {:.2e})",
        t_imp - t_exact,
        t_apo - v0 / g
    );
    assert!((t_imp - t_exact).abs() <= 1e-6, "impact at {t_imp}");
    assert!((t_apo - v0 / g).abs() <= 1e-6, "apogee at {t_apo}");
    // The returned time is at or just after the crossing: the state there
    // has z <= 0 and |z| <= |vz| * 1e-6.
    assert!(state[0] <= 0.0 && state[0] >= -v0 * 1e-6, "z = {}", state[0]);
    assert!((state[1] + v0).abs() < 1e-4);
}

#[test]
fn event_location_ball_dopri() {
    let (v0, g) = (20.0, 9.81);
    let mut integ = Integrator::new(IntegratorKind::Dopri45, 2, adaptive(1e-8)).unwrap();
    let (t_apo, t_imp, state) = ball_events(&mut integ, v0, g, 1e-6);
    let t_exact = 2.0 * v0 / g;
    println!(
        "dopri: impact {t_imp} (err {:.2e}), apogee {t_apo} (err {:.2e}), {} steps",
        t_imp - t_exact,
        t_apo - v0 / g,
        integ.accepted_steps()
    );
    // DOPRI5 and its order-4 dense output are exact for this quadratic
    // solution (up to roundoff), so again only the 1e-6 s of the root finder.
    assert!((t_imp - t_exact).abs() <= 1e-6, "impact at {t_imp}");
    assert!((t_apo - v0 / g).abs() <= 1e-6, "apogee at {t_apo}");
    assert!(state[0] <= 0.0 && state[0] >= -v0 * 1e-6, "z = {}", state[0]);
}

#[test]
fn event_is_not_found_again_after_restarting_on_it() {
    // Stop at the impact, restart from the event state: the next step starts
    // with g <= 0 and must not report the same crossing.
    let (v0, g) = (5.0, 9.81);
    let mut sys = Ball { g };
    let mut integ = Integrator::new(IntegratorKind::Rk4, 2, fixed(0.1)).unwrap();
    let (mut t, mut y) = (0.0, [0.0, v0]);
    let mut at = [0.0; 2];
    let hit = loop {
        integ.step(&mut sys, &mut t, &mut y, 10.0).unwrap();
        if let Some(hit) = integ.locate_event(|_t, y| y[0], Direction::Falling, 1e-9, &mut at) {
            break hit;
        }
    };
    let (mut t, mut y) = (hit.t, at);
    integ.step(&mut sys, &mut t, &mut y, 10.0).unwrap();
    assert!(integ
        .locate_event(|_t, y| y[0], Direction::Falling, 1e-9, &mut at)
        .is_none());
}

#[test]
fn find_crossing_handles_hard_functions() {
    // A root at 1e-3 of a function that is flat near its root and steep far
    // away: plain regula falsi crawls from one side here; the Illinois step,
    // the tol/2 push and the bisection safeguard must still close the
    // bracket to 1e-9.
    let f = |x: f64| (x - 1e-3).powi(3) + 1e-12 * (x - 1e-3);
    let (a, b) = (0.0, 10.0);
    let mut calls = 0;
    let r = find_crossing(
        |x| {
            calls += 1;
            f(x)
        },
        a,
        f(a),
        b,
        f(b),
        1e-9,
    );
    println!("hard root: {r} after {calls} evaluations");
    assert!(r >= 1e-3 && r - 1e-3 <= 1e-9, "root {r}");
    // Bisection alone would need log2(10 / 1e-9) = 34 evaluations; the
    // safeguard bounds the worst case at about three times that.
    assert!(calls <= 110, "{calls} evaluations");
    // A step function: only bisection works.
    let r = find_crossing(|x| if x < 0.3 { -1.0 } else { 1.0 }, 0.0, -1.0, 1.0, 1.0, 1e-12);
    assert!((0.3..=0.3 + 1e-12).contains(&r), "{r}");
}

// ---------------------------------------------------------------------------
// Bad input.

fn expect_invalid(result: SdpsResult<Integrator>, field: &str) {
    match result {
        Err(SdpsError::InvalidValue { field: f, .. }) => assert_eq!(f, field),
        Err(other) => panic!("expected InvalidValue for {field}, got {other}"),
        Ok(_) => panic!("expected an error for {field}"),
    }
}

#[test]
fn bad_settings_are_refused_with_the_field_named() {
    let base = IntegratorSettings::default();
    for kind in [
        IntegratorKind::Euler,
        IntegratorKind::Rk4,
        IntegratorKind::Dopri45,
        IntegratorKind::Ros34pw2,
    ] {
        for bad in [0.0, -0.01, f64::NAN, f64::INFINITY] {
            let s = IntegratorSettings { step_s: bad, ..base };
            expect_invalid(Integrator::new(kind, 2, s), "simulation.step_s");
        }
        for bad in [-1e-6, f64::NAN] {
            let s = IntegratorSettings { rtol: bad, ..base };
            expect_invalid(Integrator::new(kind, 2, s), "simulation.rtol");
        }
        for bad in [0.0, -1e-6, f64::NAN] {
            let s = IntegratorSettings { atol: bad, ..base };
            expect_invalid(Integrator::new(kind, 2, s), "simulation.atol");
        }
        let s = IntegratorSettings {
            min_step_s: -1.0,
            ..base
        };
        expect_invalid(Integrator::new(kind, 2, s), "simulation.min_step_s");
        let s = IntegratorSettings {
            max_step_s: 0.0,
            ..base
        };
        expect_invalid(Integrator::new(kind, 2, s), "simulation.max_step_s");
        let s = IntegratorSettings {
            min_step_s: 2.0,
            max_step_s: 1.0,
            ..base
        };
        expect_invalid(Integrator::new(kind, 2, s), "simulation.min_step_s");
        expect_invalid(Integrator::new(kind, 0, base), "integrator.dimension");
    }
    // The message is readable.
    let s = IntegratorSettings { step_s: 0.0, ..base };
    let err = Integrator::new(IntegratorKind::Rk4, 2, s).unwrap_err();
    assert_eq!(err.to_string(), "simulation.step_s = 0: expected a finite number > 0");
}

#[test]
fn nan_derivative_stops_with_the_index_named() {
    for kind in [
        IntegratorKind::Euler,
        IntegratorKind::Rk4,
        IntegratorKind::Dopri45,
        IntegratorKind::Ros34pw2,
    ] {
        // Component 1 turns NaN after t = 0.5.
        let mut sys = FnSystem::new(|t, y, dy| {
            dy[0] = y[1];
            dy[1] = if t > 0.5 { f64::NAN } else { -y[0] };
            dy[2] = 0.0;
            Ok(())
        });
        let mut integ = Integrator::new(kind, 3, adaptive(1e-8)).unwrap();
        let (mut t, mut y) = (0.0, [1.0, 0.0, 0.0]);
        let err = loop {
            let before = (t, y);
            match integ.step(&mut sys, &mut t, &mut y, 10.0) {
                Ok(_) => assert!(t <= 0.5 + 0.01 + 1e-12, "{kind}: stepped past the NaN"),
                Err(e) => {
                    assert_eq!((t, y), before, "{kind}: state changed by a failed step");
                    break e;
                }
            }
        };
        let msg = err.to_string();
        println!("{kind}: {msg}");
        assert!(matches!(err, SdpsError::Simulation(_)), "{kind}: {msg}");
        assert!(msg.contains("state index 1") && msg.contains("NaN"), "{kind}: {msg}");
        // The dense output of the last good step is still usable.
        let (t0, t1) = integ.last_step().unwrap();
        let mut out = [0.0; 3];
        integ.dense(0.5 * (t0 + t1), &mut out);
        assert!(out.iter().all(|v| v.is_finite()));
    }
}

#[test]
fn system_errors_and_bad_calls_are_reported_not_panicked() {
    let mut failing = FnSystem::new(|t, _y, dy| {
        if t > 0.2 {
            return Err(SdpsError::Simulation("altitude below the atmosphere model".into()));
        }
        dy[0] = 1.0;
        Ok(())
    });
    let mut integ = Integrator::new(IntegratorKind::Rk4, 1, fixed(0.1)).unwrap();
    let (mut t, mut y) = (0.0, [0.0]);
    let err = loop {
        if let Err(e) = integ.step(&mut failing, &mut t, &mut y, 1.0) {
            break e;
        }
    };
    assert!(err.to_string().contains("altitude below"));

    // Wrong state length, t_max not after t, non-finite start.
    let mut integ = Integrator::new(IntegratorKind::Dopri45, 2, adaptive(1e-6)).unwrap();
    let mut t = 0.0;
    assert!(integ.step(&mut Oscillator, &mut t, &mut [1.0], 1.0).is_err());
    assert!(integ.step(&mut Oscillator, &mut t, &mut [1.0, 0.0], 0.0).is_err());
    assert!(integ.step(&mut Oscillator, &mut t, &mut [1.0, 0.0], f64::NAN).is_err());
    let err = integ
        .step(&mut Oscillator, &mut t, &mut [1.0, f64::INFINITY], 1.0)
        .unwrap_err();
    assert!(err.to_string().contains("state index 1"), "{err}");
    // Before any step there is no event to find.
    assert!(integ
        .locate_event(|_t, y| y[0], Direction::Either, 1e-6, &mut [0.0; 2])
        .is_none());
}

#[test]
fn step_below_min_step_is_an_error_with_t_and_h() {
    // y' = y^2, y(0) = 1: y = 1/(1-t) blows up at t = 1. The adaptive step
    // shrinks towards the singularity until it would fall below min_step_s.
    let mut sys = FnSystem::new(|_t, y, dy| {
        dy[0] = y[0] * y[0];
        Ok(())
    });
    let settings = IntegratorSettings {
        min_step_s: 1e-6,
        ..adaptive(1e-8)
    };
    let mut integ = Integrator::new(IntegratorKind::Dopri45, 1, settings).unwrap();
    let (mut t, mut y) = (0.0, [1.0]);
    let err = loop {
        if let Err(e) = integ.step(&mut sys, &mut t, &mut y, 2.0) {
            break e;
        }
    };
    let msg = err.to_string();
    println!("{msg}");
    assert!(matches!(err, SdpsError::Simulation(_)));
    assert!(
        msg.contains("min_step_s") && msg.contains("t = ") && msg.contains("h = "),
        "{msg}"
    );
    assert!(t > 0.99 && t < 1.0, "stopped at t = {t}");
}

// ---------------------------------------------------------------------------
// Configuration and reuse.

#[test]
fn integrator_kind_deserialises_from_case_names() {
    let parse = |s: &str| {
        let d: StrDeserializer<DeError> = s.into_deserializer();
        IntegratorKind::deserialize(d)
    };
    assert_eq!(parse("euler").unwrap(), IntegratorKind::Euler);
    assert_eq!(parse("rk4").unwrap(), IntegratorKind::Rk4);
    assert_eq!(parse("dopri45").unwrap(), IntegratorKind::Dopri45);
    assert_eq!(parse("dopri5").unwrap(), IntegratorKind::Dopri45);
    assert_eq!(parse("rk45").unwrap(), IntegratorKind::Dopri45);
    assert!(parse("RK4").is_err());
    assert!(parse("leapfrog").is_err());
    assert_eq!(parse("ros34pw2").unwrap(), IntegratorKind::Ros34pw2);
    assert_eq!(parse("rosenbrock").unwrap(), IntegratorKind::Ros34pw2);
    assert_eq!(IntegratorKind::default(), IntegratorKind::Ros34pw2);
    assert_eq!(IntegratorKind::Rk4.to_string(), "rk4");

    // Settings: missing keys take their defaults.
    let map = MapDeserializer::<_, DeError>::new(vec![("step_s", 0.05), ("rtol", 1e-9)].into_iter());
    let s = IntegratorSettings::deserialize(map).unwrap();
    assert_eq!(s.step_s, 0.05);
    assert_eq!(s.rtol, 1e-9);
    assert_eq!(s.atol, IntegratorSettings::default().atol);
}

#[test]
fn changed_state_between_steps_is_not_served_a_stale_derivative() {
    // RK4 reuses f(t_last, y_last) as the next first stage only when (t, y)
    // come back unchanged. Jump the velocity between steps (an impulse) and
    // compare with a fresh integrator started from the jumped state.
    let h = 0.1;
    let mut a = Integrator::new(IntegratorKind::Rk4, 2, fixed(h)).unwrap();
    let (mut t, mut y) = (0.0, [1.0, 0.0]);
    a.step(&mut Oscillator, &mut t, &mut y, 10.0).unwrap();
    y[1] += 1.0;
    let (t_jump, y_jump) = (t, y);
    let info = a.step(&mut Oscillator, &mut t, &mut y, 10.0).unwrap();
    assert_eq!(info.evaluations, 5, "first stage must be re-evaluated");

    let mut b = Integrator::new(IntegratorKind::Rk4, 2, fixed(h)).unwrap();
    let (mut tb, mut yb) = (t_jump, y_jump);
    b.step(&mut Oscillator, &mut tb, &mut yb, 10.0).unwrap();
    assert_eq!(y, yb);

    // Unchanged state: 4 evaluations (the end derivative is reused).
    let info = a.step(&mut Oscillator, &mut t, &mut y, 10.0).unwrap();
    assert_eq!(info.evaluations, 4);
    // After reset(), the first stage is evaluated again.
    a.reset();
    let info = a.step(&mut Oscillator, &mut t, &mut y, 10.0).unwrap();
    assert_eq!(info.evaluations, 5);
}

#[test]
fn steps_dense_output_and_events_do_not_allocate() {
    let dim = 20;
    let mut sys = FnSystem::new(|_t, y, dy| {
        for (i, (d, v)) in dy.iter_mut().zip(y).enumerate() {
            *d = -(1.0 + 0.05 * i as f64) * v;
        }
        Ok(())
    });
    for kind in [
        IntegratorKind::Euler,
        IntegratorKind::Rk4,
        IntegratorKind::Dopri45,
        IntegratorKind::Ros34pw2,
    ] {
        let mut integ = Integrator::new(kind, dim, adaptive(1e-8)).unwrap();
        let mut y = vec![1.0; dim];
        let mut scratch = vec![0.0; dim];
        let mut t = 0.0;
        let mut events = 0;
        let before = allocations();
        for _ in 0..200 {
            integ.step(&mut sys, &mut t, &mut y, 1e3).unwrap();
            integ.dense(t - 1e-4, &mut scratch);
            if integ
                .locate_event(|_t, y| y[3] - 0.5, Direction::Falling, 1e-9, &mut scratch)
                .is_some()
            {
                events += 1;
            }
        }
        let allocated = allocations() - before;
        assert_eq!(events, 1, "{kind}: the event must be located once");
        assert_eq!(allocated, 0, "{kind}: heap allocations in the step loop");
    }
}

/// Timing of the hot path; run with
/// `cargo test --release --test suite integrators:: -- --ignored --nocapture`.
#[test]
#[ignore]
fn bench_step_cost_20_states() {
    use std::hint::black_box;
    use std::time::Instant;
    let dim = 20;
    let mut sys = FnSystem::new(|_t, y, dy| {
        for (i, (d, v)) in dy.iter_mut().zip(y).enumerate() {
            *d = -(1.0 + 0.001 * i as f64) * v;
        }
        Ok(())
    });
    let n = 1_000_000;
    // The right-hand side alone.
    let y = vec![1.0; dim];
    let mut dy = vec![0.0; dim];
    let start = Instant::now();
    for i in 0..n {
        sys.derivative(black_box(i as f64), black_box(&y), &mut dy).unwrap();
        black_box(&mut dy);
    }
    let rhs_ns = start.elapsed().as_secs_f64() * 1e9 / n as f64;
    println!("rhs: {rhs_ns:.1} ns");
    for kind in [IntegratorKind::Rk4, IntegratorKind::Dopri45] {
        let settings = IntegratorSettings {
            step_s: 1e-6,
            max_step_s: 1e-6,
            rtol: 1e6,
            atol: 1e6,
            min_step_s: 0.0,
        };
        let mut integ = Integrator::new(kind, dim, settings).unwrap();
        let mut y = vec![1.0; dim];
        let mut t = 0.0;
        let start = Instant::now();
        for _ in 0..n {
            integ.step(&mut sys, &mut t, &mut y, 1e9).unwrap();
        }
        let ns = start.elapsed().as_secs_f64() * 1e9 / n as f64;
        let per_step_evals = integ.evaluations() as f64 / n as f64;
        println!(
            "{kind}: {ns:.1} ns/step, {per_step_evals:.2} evals/step, overhead {:.1} ns",
            ns - per_step_evals * rhs_ns
        );
        black_box(&y);
    }
}
