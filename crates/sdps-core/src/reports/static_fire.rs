//! Static fire: the motor alone on a test stand at one ambient pressure,
//! integrated with the core's integrator (Dormand-Prince 5(4), rtol 1e-8) from
//! ignition to burnout, with the burnout and the liquid runout located as
//! events on the dense output (as in flight). Reports the numbers a motor
//! designer reads first, the time series, and the thrust curve for `.eng` /
//! `.rse` export. A thrust-curve motor "fires" its curve.
//!
//! Integrated: the motor's three states plus the impulse and the oxidiser and
//! fuel expelled (integrals of the reported thrust and flows), so that the
//! totals are the integrals themselves, not quadratures of the output.

use crate::case::{Case, MotorKind};
use crate::error::{SdpsError, SdpsResult};
use crate::integrate::{Direction, FnSystem, Integrator, IntegratorKind, IntegratorSettings};
use crate::propulsion::curve::ThrustCurve;
use crate::propulsion::nozzle::SUMMERFIELD_RATIO;
use crate::propulsion::{HybridMotor, HybridOutput, TankPhase, HYBRID_STATE_COUNT};
use serde::Serialize;

/// Standard gravity for specific impulse, m/s^2.
pub const G0_M_S2: f64 = 9.806_65;
/// Sea-level standard pressure, Pa.
pub const SEA_LEVEL_PA: f64 = 101_325.0;

/// Columns of the static-fire time series.
pub const COLUMNS: [&str; 18] = [
    "time_s",
    "thrust_n",
    "chamber_pressure_pa",
    "tank_pressure_pa",
    "tank_temperature_k",
    "o_f",
    "oxidizer_mass_flow_kg_s",
    "fuel_mass_flow_kg_s",
    "oxidizer_liquid_mass_kg",
    "oxidizer_vapour_mass_kg",
    "oxidizer_mass_kg",
    "fuel_mass_kg",
    "port_radius_m",
    "exit_pressure_pa",
    "thrust_coefficient",
    "impulse_ns",
    "burning",
    "propellant_mass_kg",
];

/// The numbers of a static fire (None where the motor has no such quantity).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct StaticFireSummary {
    pub motor: String,
    pub ambient_pressure_pa: f64,
    pub total_impulse_ns: f64,
    pub specific_impulse_s: Option<f64>,
    pub burn_time_s: f64,
    pub average_thrust_n: f64,
    pub peak_thrust_n: f64,
    pub peak_chamber_pressure_pa: Option<f64>,
    pub o_f_min: Option<f64>,
    pub o_f_max: Option<f64>,
    pub liquid_runout_time_s: Option<f64>,
    /// Why the burn ended: "burn-through", "oxidizer exhausted" or "end of curve".
    pub burnout_reason: String,
    pub oxidizer_loaded_kg: Option<f64>,
    pub fuel_loaded_kg: Option<f64>,
    /// Loaded minus left at burnout, kg.
    pub oxidizer_consumed_kg: Option<f64>,
    pub fuel_consumed_kg: Option<f64>,
    /// Integrals of the reported mass flows over the burn, kg.
    pub oxidizer_flow_integral_kg: Option<f64>,
    pub fuel_flow_integral_kg: Option<f64>,
    pub propellant_mass_kg: f64,
    pub evaluations: u64,
}

/// A static fire: summary, time series, events, the thrust curve and warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticFire {
    pub summary: StaticFireSummary,
    pub rows: Vec<[f64; COLUMNS.len()]>,
    /// (name, time_s).
    pub events: Vec<(String, f64)>,
    pub curve: ThrustCurve,
    pub warnings: Vec<String>,
}

/// Settings of a static fire.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticFireOptions {
    pub ambient_pressure_pa: f64,
    /// Spacing of the recorded rows, s.
    pub output_step_s: f64,
    pub max_time_s: f64,
    pub rtol: f64,
    pub atol: f64,
}

impl Default for StaticFireOptions {
    fn default() -> Self {
        StaticFireOptions {
            ambient_pressure_pa: SEA_LEVEL_PA,
            output_step_s: 0.02,
            max_time_s: 600.0,
            rtol: 1e-8,
            atol: 1e-6,
        }
    }
}

const N_STATES: usize = HYBRID_STATE_COUNT + 3;
/// Points of the exported thrust curve (plus the burnout point).
const CURVE_POINTS: usize = 60;

fn row(t: f64, y: &[f64], o: &HybridOutput) -> [f64; COLUMNS.len()] {
    let nan = f64::NAN;
    [
        t,
        o.thrust_n,
        o.chamber_pressure_pa,
        o.tank.pressure_pa,
        o.tank.temperature_k,
        if o.burning { o.o_f } else { nan },
        o.oxidizer_mass_flow_kg_s,
        o.fuel_mass_flow_kg_s,
        o.tank.liquid_mass_kg,
        o.tank.vapour_mass_kg,
        o.oxidizer_mass_kg,
        o.fuel_mass_kg,
        y[2],
        o.nozzle.map_or(nan, |n| n.exit_pressure_pa),
        o.nozzle.map_or(nan, |n| n.thrust_coefficient),
        y[3],
        if o.burning { 1.0 } else { 0.0 },
        o.propellant_mass_kg,
    ]
}

/// Fires a hybrid motor at `opts.ambient_pressure_pa` until burnout.
pub fn fire_hybrid(motor: &HybridMotor, name: &str, opts: &StaticFireOptions) -> SdpsResult<StaticFire> {
    let pa = crate::error::require_non_negative("ambient_pressure_pa", opts.ambient_pressure_pa)?;
    let mut y = [0.0; N_STATES];
    y[..HYBRID_STATE_COUNT].copy_from_slice(&motor.initial_state());
    let first = motor.evaluate(0.0, &y, pa)?;
    let mut warnings = Vec::new();
    let sea = motor.evaluate(0.0, &y, SEA_LEVEL_PA)?;
    if let Some(n) = sea.nozzle.filter(|n| n.separation_likely) {
        warnings.push(format!(
            "the nozzle flow would separate at sea level at ignition: exit pressure {:.0} Pa < {SUMMERFIELD_RATIO} x \
             {SEA_LEVEL_PA} Pa (Summerfield criterion); a smaller exit diameter would avoid it",
            n.exit_pressure_pa
        ));
    }
    if !first.burning {
        return Err(SdpsError::Simulation(format!(
            "the motor does not light at {pa} Pa: the injector flow cannot hold a choked chamber"
        )));
    }
    let failure = std::cell::RefCell::new(None::<SdpsError>);
    let mut sys = FnSystem::new(|t: f64, yy: &[f64], dy: &mut [f64]| {
        let o = motor.evaluate(t, yy, pa).inspect_err(|e| {
            failure.borrow_mut().get_or_insert(e.clone());
        })?;
        dy[..HYBRID_STATE_COUNT].copy_from_slice(&o.state_derivatives);
        dy[HYBRID_STATE_COUNT] = o.thrust_n;
        dy[HYBRID_STATE_COUNT + 1] = o.oxidizer_mass_flow_kg_s;
        dy[HYBRID_STATE_COUNT + 2] = o.fuel_mass_flow_kg_s;
        Ok(())
    });
    let settings = IntegratorSettings {
        step_s: 1e-3,
        rtol: opts.rtol,
        atol: opts.atol,
        min_step_s: 1e-12,
        max_step_s: 0.25,
    };
    let mut integ = Integrator::new(IntegratorKind::Dopri45, N_STATES, settings)?;
    let mut rows = vec![row(0.0, &y, &first)];
    let mut events = Vec::new();
    let (mut t, mut next_out) = (0.0, opts.output_step_s);
    let mut scratch = [0.0; N_STATES];
    let mut runout_done = false;
    let runout_mass = motor.tank.runout.n2o_mass_kg;
    let (mut of_min, mut of_max, mut peak_pc, mut peak_f) =
        (first.o_f, first.o_f, first.chamber_pressure_pa, first.thrust_n);
    let mut sample = |o: &HybridOutput| {
        if o.burning {
            of_min = of_min.min(o.o_f);
            of_max = of_max.max(o.o_f);
            peak_pc = peak_pc.max(o.chamber_pressure_pa);
            peak_f = peak_f.max(o.thrust_n);
        }
    };
    let burnout_t = loop {
        if t >= opts.max_time_s {
            return Err(SdpsError::Simulation(format!(
                "the motor still burns after {} s",
                opts.max_time_s
            )));
        }
        let t_prev = t;
        integ.step(&mut sys, &mut t, &mut y, opts.max_time_s).map_err(|e| {
            failure
                .borrow_mut()
                .take()
                .map_or(e, |f| SdpsError::Simulation(format!("the motor model failed: {f}")))
        })?;
        let burn = integ.locate_event(
            |_, yy| motor.burn_margin(yy, pa).unwrap_or(-1.0),
            Direction::Falling,
            1e-6,
            &mut scratch,
        );
        let runout = if runout_done {
            None
        } else {
            integ.locate_event(|_, yy| yy[0] - runout_mass, Direction::Falling, 1e-6, &mut scratch)
        };
        let t_end = match (burn, runout) {
            (Some(b), Some(r)) => b.t.min(r.t),
            (Some(b), None) => b.t,
            (None, Some(r)) => r.t,
            (None, None) => t,
        };
        while next_out < t_end - 1e-12 && next_out > t_prev {
            integ.dense(next_out, &mut scratch);
            let o = motor.evaluate(next_out, &scratch, pa)?;
            sample(&o);
            rows.push(row(next_out, &scratch, &o));
            next_out = ((next_out + opts.output_step_s) / opts.output_step_s).round() * opts.output_step_s;
        }
        if let Some(r) = runout.filter(|r| burn.is_none_or(|b| r.t < b.t)) {
            integ.dense(r.t, &mut scratch);
            t = r.t;
            y = scratch;
            runout_done = true;
            events.push(("liquid_runout".to_string(), t));
            let o = motor.evaluate(t, &y, pa)?;
            sample(&o);
            rows.push(row(t, &y, &o));
            integ.reset();
            continue;
        }
        if let Some(b) = burn {
            integ.dense(b.t, &mut scratch);
            t = b.t;
            y = scratch;
            break t;
        }
    };
    let last = motor.evaluate(burnout_t, &y, pa)?;
    // The row at burnout holds the thrust just before it (the burn's last value).
    integ.dense(burnout_t - 2e-6, &mut scratch);
    let before = motor.evaluate(burnout_t - 2e-6, &scratch, pa)?;
    sample(&before);
    rows.push(row(burnout_t - 2e-6, &scratch, &before));
    rows.push(row(burnout_t, &y, &last));
    events.push(("burnout".to_string(), burnout_t));

    let g = &motor.config.grain;
    let reason = if y[2] >= g.outer_radius_m * (1.0 - 1e-9) {
        "burn-through"
    } else if last.tank.phase == TankPhase::VapourOnly {
        "oxidizer exhausted (vapour too weak to choke the nozzle)"
    } else {
        "chamber no longer choked"
    };
    let ox0 = motor.tank.initial_state.n2o_mass_kg;
    let fuel0 = g.fuel_mass_kg(g.initial_port_radius_m);
    let impulse = y[HYBRID_STATE_COUNT];
    let (ox_int, fuel_int) = (y[HYBRID_STATE_COUNT + 1], y[HYBRID_STATE_COUNT + 2]);
    let ox_used = ox0 - last.oxidizer_mass_kg;
    let fuel_used = fuel0 - last.fuel_mass_kg;
    let separated: Vec<f64> = rows
        .iter()
        .filter(|r| r[16] > 0.5 && r[13] < SUMMERFIELD_RATIO * pa)
        .map(|r| r[0])
        .collect();
    if let Some(t0) = separated.first() {
        if pa > 0.0 && (pa - SEA_LEVEL_PA).abs() > 1.0 {
            warnings.push(format!(
                "the nozzle flow would separate at {pa:.0} Pa from t = {t0:.2} s (exit pressure below \
                 {SUMMERFIELD_RATIO} x ambient); the thrust there is that of attached flow"
            ));
        }
    }
    let curve = export_curve(name, &rows, burnout_t, ox_used + fuel_used, motor)?;
    let summary = StaticFireSummary {
        motor: name.to_string(),
        ambient_pressure_pa: pa,
        total_impulse_ns: impulse,
        specific_impulse_s: Some(impulse / (G0_M_S2 * (ox_int + fuel_int))),
        burn_time_s: burnout_t,
        average_thrust_n: impulse / burnout_t,
        peak_thrust_n: peak_f,
        peak_chamber_pressure_pa: Some(peak_pc),
        o_f_min: Some(of_min),
        o_f_max: Some(of_max),
        liquid_runout_time_s: events.iter().find(|e| e.0 == "liquid_runout").map(|e| e.1),
        burnout_reason: reason.to_string(),
        oxidizer_loaded_kg: Some(ox0),
        fuel_loaded_kg: Some(fuel0),
        oxidizer_consumed_kg: Some(ox_used),
        fuel_consumed_kg: Some(fuel_used),
        oxidizer_flow_integral_kg: Some(ox_int),
        fuel_flow_integral_kg: Some(fuel_int),
        propellant_mass_kg: ox_used + fuel_used,
        evaluations: integ.evaluations(),
    };
    Ok(StaticFire {
        summary,
        rows,
        events,
        curve,
        warnings,
    })
}

/// The burn as a thrust curve of [`CURVE_POINTS`] evenly spaced points plus
/// the burnout (thrust falling to zero), for `.eng` / `.rse` export.
fn export_curve(
    name: &str,
    rows: &[[f64; COLUMNS.len()]],
    burnout_t: f64,
    propellant_kg: f64,
    motor: &HybridMotor,
) -> SdpsResult<ThrustCurve> {
    let thrust_at = |t: f64| {
        let i = rows.partition_point(|r| r[0] <= t).clamp(1, rows.len() - 1);
        let (a, b) = (&rows[i - 1], &rows[i]);
        if b[0] <= a[0] {
            return a[1];
        }
        a[1] + (t - a[0]) / (b[0] - a[0]) * (b[1] - a[1])
    };
    let mut points: Vec<(f64, f64)> = (0..CURVE_POINTS)
        .map(|i| {
            let t = burnout_t * i as f64 / CURVE_POINTS as f64;
            (t, thrust_at(t))
        })
        .collect();
    // The thrust just before burnout, then zero at burnout.
    let t_last = burnout_t - 1e-3;
    if points.last().is_some_and(|p| p.0 < t_last) {
        points.push((t_last, thrust_at(t_last)));
    }
    points.push((burnout_t, 0.0));
    let mut curve = ThrustCurve::new(name, &points, propellant_kg, propellant_kg)?;
    curve.manufacturer = "sdps".into();
    let g = &motor.config.grain;
    curve.diameter_m = 2.0 * g.outer_radius_m;
    Ok(curve)
}

/// "Fires" a thrust curve: its numbers and its points as the time series.
pub fn fire_curve(curve: &ThrustCurve, propellant_kg: f64) -> StaticFire {
    let total = curve.total_impulse_ns();
    let nan = f64::NAN;
    let rows = curve
        .points()
        .into_iter()
        .map(|(t, f)| {
            let burned = curve.impulse_to(t) / total;
            let mut r = [nan; COLUMNS.len()];
            r[0] = t;
            r[1] = f;
            r[15] = curve.impulse_to(t);
            r[16] = if f > 0.0 { 1.0 } else { 0.0 };
            // Propellant drains in proportion to the impulse (as flown).
            r[17] = propellant_kg * (1.0 - burned);
            r
        })
        .collect();
    let summary = StaticFireSummary {
        motor: curve.name.clone(),
        ambient_pressure_pa: nan,
        total_impulse_ns: total,
        specific_impulse_s: (propellant_kg > 0.0).then(|| total / (G0_M_S2 * propellant_kg)),
        burn_time_s: curve.burn_time_s(),
        average_thrust_n: curve.average_thrust_n(),
        peak_thrust_n: curve.peak_thrust_n(),
        burnout_reason: "end of curve".into(),
        propellant_mass_kg: propellant_kg,
        ..Default::default()
    };
    StaticFire {
        summary,
        rows,
        events: vec![("burnout".to_string(), curve.end_time_s())],
        curve: curve.clone(),
        warnings: Vec::new(),
    }
}

/// The static fire of a case's motor at `ambient_pressure_pa` (default: the
/// standard atmosphere at the launch elevation).
pub fn fire_case(case: &Case, ambient_pressure_pa: Option<f64>) -> SdpsResult<StaticFire> {
    let pa = match ambient_pressure_pa {
        Some(p) => crate::error::require_non_negative("ambient_pressure_pa", p)?,
        None => {
            let env = crate::build::environment(case)?;
            env.atmosphere.at_unchecked(case.launch.elevation_m).pressure_pa
        }
    };
    match case.motor.kind {
        MotorKind::None => Err(SdpsError::Config(
            "motor.kind: the case has no motor (kind = \"none\") to fire".into(),
        )),
        MotorKind::Hybrid => {
            let motor = crate::build::motor::hybrid_motor(case)?;
            let opts = StaticFireOptions {
                ambient_pressure_pa: pa,
                ..Default::default()
            };
            let mut fire = fire_hybrid(&motor, &case.name, &opts)?;
            // The motor spans the tank's fore end to the nozzle exit (for the curve files).
            if let Some(t) = &case.motor.tank {
                let exit = case
                    .motor
                    .nozzle_exit_station_m
                    .unwrap_or_else(|| crate::build::vehicle_length_m(case));
                fire.curve.length_m = (exit - t.position_m).max(0.0);
            }
            Ok(fire)
        }
        MotorKind::ConstantThrust | MotorKind::Curve => {
            let Some(crate::flight::motor::Motor::Curve(m)) = crate::build::motor(case)? else {
                unreachable!("a curve kind builds a curve motor")
            };
            let mut fire = fire_curve(&m.curve, m.propellant_mass_kg);
            fire.summary.ambient_pressure_pa = pa;
            Ok(fire)
        }
    }
}
