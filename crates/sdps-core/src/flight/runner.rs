//! The flight loop: phases (rail, tip-off, powered, coast, under canopy),
//! events (the forward guide leaving the rail, rail exit, burnout, apogee,
//! deployments, ground impact, maximum time),
//! the recorder and the summary's extremes.
//!
//! Discontinuities at known times (ignition, burnout, thrust-curve points,
//! timed deployments) are stepped to exactly; events that depend on the state
//! (rail exit, apogee, altitude deployments, impact) are located on the last
//! step with the integrator's dense output to 1e-6 s. The integrator restarts
//! after every event, so no step straddles a discontinuity.
//!
//! What each event changes is in [`events`]; a staged flight's separations
//! and the dropped stages' flights in [`stages`].

use super::constraints::{DescentSystem, RailSystem};
use super::events::FlightEvent;
use super::history::{self, History, Phase, WIDTH};
use super::hybrid::{HybridPropulsion, HYBRID_FLIGHT_STATES};
use super::motor::Motor;
use super::recovery::DeployTrigger;
use super::staging::{SeparationRule, StagedSetup};
use super::summary::{EndReason, Event, Summary};
use super::tipoff::{TipOffStart, TipOffSystem};
use super::warnings;
use super::{Flight, FlightSetup, FlightWarning};
use super::{RailGuides, Start};
use crate::dynamics::eom::{dcm_from_euler_321, Evaluation, SixDof};
use crate::dynamics::models::{NoAero, NoThrust, Propulsion};
use crate::dynamics::state::RIGID_BODY_STATES;
use crate::env::earth::{self, Geodetic};
use crate::integrate::{Direction, Integrator};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use std::cell::Cell;

/// Event location tolerance, s.
const EVENT_TOL_S: f64 = 1e-6;

/// Travel up the rail beyond which a slide back to its foot counts as falling
/// back (a vehicle at rest moves by round-off only), m.
const RAIL_MOVED_M: f64 = 1e-3;

/// How far the aft guide may slide back past where it was when the forward
/// guide left before the tip-off counts as falling back on the rail, m (a
/// nanometre: round-off only, but above the zero the tip-off starts at).
const TIP_OFF_FALL_BACK_MARGIN_M: f64 = 1e-9;

/// Most integrator steps of one flight: an adaptive flight takes a few
/// thousand, the finest fixed-step study of docs/validation (Euler at 0.2 ms)
/// 665,000; a million keep a stiff or pathological case to seconds, not hours.
const MAX_STEPS: u64 = 1_000_000;

/// Spacing of the extra samples of the summary's extremes inside a step of
/// the ascent, s: the extremes (margins, angle of attack, dynamic pressure,
/// rates) are taken at step ends and on this grid, so they do not depend on
/// how long the integrator's steps are (0.1-0.7 s for the Rosenbrock method).
const EXTREMES_SAMPLE_S: f64 = 0.1;

/// Most rows of a recorded history: 2 million rows of 52 columns are 0.8 GB.
const MAX_HISTORY_ROWS: usize = 2_000_000;

/// A speed no sounding rocket reaches, m/s (four times the Earth's escape
/// speed): beyond it the integration has diverged.
const MAX_SPEED_M_S: f64 = 45_000.0;

/// Rows a history makes room for at the start: the output grid up to the
/// maximum time, at most 4,096 rows (1.7 MB; a longer history grows as it goes).
/// Most rows reserved at the start of a recorded flight: 65,536 rows of 52
/// columns are 27 MB of address space, of which only the rows written take
/// memory (reserved, not written: the allocator hands out address space, and
/// the pages are mapped on first write). Reserving the flight's rows up to its
/// maximum time spares the columns their growth: with 4,096 rows reserved, the
/// parachute flight's 10,816 rows grew every column twice, copying it and
/// touching 2.7 times the memory the rows need (page faults and copies were
/// 40 % of that flight's cost).
const MAX_RESERVED_ROWS: usize = 1 << 16;

fn expected_rows(setup: &FlightSetup) -> usize {
    if setup.output_step_s > 0.0 {
        ((setup.max_time_s / setup.output_step_s).ceil() as usize)
            .saturating_add(2)
            .min(MAX_RESERVED_ROWS)
    } else {
        MAX_RESERVED_ROWS
    }
}

mod events;
mod stages;
pub(crate) use stages::{run_from_state, run_phases, Separated};

impl FlightSetup {
    fn propulsion(&self) -> &dyn Propulsion {
        match &self.motor {
            Some(m) => m.as_propulsion(),
            None => &NoThrust,
        }
    }

    /// The initial state vector (13 rigid-body states plus the motor's).
    pub fn initial_state(&self) -> Vec<f64> {
        let propulsion = self.propulsion();
        let n = RIGID_BODY_STATES + propulsion.state_count();
        let mut y = vec![0.0; n];
        let (geo, v_ned, euler, rates) = match &self.start {
            Start::Free(init) => (
                Geodetic {
                    altitude_m: init.altitude_m.unwrap_or(self.pad.geo.altitude_m),
                    ..self.pad.geo
                },
                Vector3::from(init.velocity_ned_m_s),
                Vector3::from(init.euler_deg).map(f64::to_radians),
                Some(Vector3::from(init.body_rates_deg_s).map(f64::to_radians)),
            ),
            Start::Rail(rail) => (
                self.pad.geo,
                Vector3::zeros(),
                Vector3::new(rail.azimuth_deg.to_radians(), rail.elevation_deg.to_radians(), 0.0),
                None,
            ),
        };
        let (r_i, v_i) = self.env.earth.inertial_from_local(0.0, &geo, &v_ned);
        let ned_from_body = dcm_from_euler_321(euler.x, euler.y, euler.z);
        let inertial_from_body = self.env.earth.ned_from_inertial(0.0, &geo).transpose() * ned_from_body;
        let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(inertial_from_body));
        // On the rail the vehicle turns with the Earth.
        let omega = rates.unwrap_or_else(|| {
            inertial_from_body.transpose() * earth::earth_rotation_vector(self.env.earth.omega_rad_s())
        });
        y[0..3].copy_from_slice(r_i.as_slice());
        y[3..6].copy_from_slice(v_i.as_slice());
        let qq = q.quaternion();
        y[6..10].copy_from_slice(&[qq.w, qq.i, qq.j, qq.k]);
        y[10..13].copy_from_slice(omega.as_slice());
        propulsion.initial_states(&mut y[RIGID_BODY_STATES..]);
        y
    }

    /// Flies the case. A numerical failure ends the flight with the reason and
    /// keeps the partial history; it is not an error.
    pub fn run(&self, record: bool) -> Flight {
        Runner::new(self, record).run_inner().0
    }
}

/// Which equations are being integrated.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Mode {
    /// Sliding along the rail, every guide on it.
    Rail,
    /// The forward guide off the rail, pivoting about the aft one.
    TipOff,
    Free,
    Descent,
}

struct Runner<'a> {
    setup: &'a FlightSetup,
    /// The motor as it burns (a curve motor's phase advances at ignition and burnout).
    motor: Option<Motor>,
    record: bool,
    history: History,
    events: Vec<Event>,
    summary: Summary,
    mode: Mode,
    deployed: Vec<bool>,
    scheduled_deploy: Vec<Option<f64>>,
    cds_m2: f64,
    cys_m2: f64,
    apogee_done: bool,
    burnout_done: bool,
    runout_done: bool,
    ignition_checked: bool,
    /// The flight's own copy of a hybrid motor, for its event functions.
    hybrid: Option<HybridPropulsion>,
    rail_start_ecef: Vector3<f64>,
    rail_dir_ecef: Vector3<f64>,
    /// The rail guides, when the rail has them.
    guides: Option<RailGuides>,
    /// The tip-off's start, once the forward guide has left the rail.
    tip_off: Option<TipOffStart>,
    /// The CG's station at the start, m: with guides the structure's travel
    /// up the rail is the CG's less the CG's forward motion through it.
    start_cg_station_m: f64,
    next_output_s: f64,
    /// The model's evaluation at the end of the last step (see `SixDof::last_evaluation`).
    last_eval: Cell<Option<Evaluation>>,
    /// Time of the previous step end seen by `track_maxima`, s.
    last_tracked_s: f64,
    /// Furthest travel up the rail so far, m.
    max_rail_travel_m: f64,
    /// Extremes for the warnings.
    tracked: warnings::Tracked,
    /// A staged flight's setups, and the phase flown now (`setup` is its setup).
    staged: Option<&'a StagedSetup>,
    phase_index: usize,
    /// When the current phase's separation happens, once known, s.
    separation_due_s: Option<f64>,
    /// A separation is due now: the loop splits the state and goes on with the next phase.
    pending_split: bool,
    /// The dropped stages: (stage index, time, state, motor, burnt out).
    separated: Vec<Separated>,
    /// Warnings of the staging itself.
    stage_warnings: Vec<FlightWarning>,
    /// A start from a given time and state (a dropped stage), instead of the setup's start.
    start_state: Option<(f64, Vec<f64>)>,
}

impl<'a> Runner<'a> {
    fn new(setup: &'a FlightSetup, record: bool) -> Self {
        let (rail_start_ecef, rail_dir_ecef) = match &setup.start {
            Start::Rail(rail) => {
                let (el, az) = (rail.elevation_deg.to_radians(), rail.azimuth_deg.to_radians());
                let dir_ned = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), -el.sin());
                let start = setup.pad.ecef_m;
                (start, setup.pad.ned_from_ecef.transpose() * dir_ned)
            }
            Start::Free(_) => (Vector3::zeros(), Vector3::zeros()),
        };
        Runner {
            setup,
            motor: setup.motor.clone(),
            record,
            history: History::with_capacity(if record { expected_rows(setup) } else { 0 }),
            events: Vec::new(),
            summary: Summary {
                name: setup.name.clone(),
                aerodynamics: setup.aero_sources.clone(),
                assumed_defaults: setup.assumptions.clone(),
                ..Summary::default()
            },
            mode: if matches!(setup.start, Start::Rail(_)) {
                Mode::Rail
            } else {
                Mode::Free
            },
            deployed: vec![false; setup.parachutes.len()],
            scheduled_deploy: vec![None; setup.parachutes.len()],
            cds_m2: 0.0,
            cys_m2: 0.0,
            apogee_done: false,
            burnout_done: setup.motor.is_none(),
            runout_done: setup.motor.as_ref().and_then(Motor::hybrid).is_none(),
            ignition_checked: false,
            hybrid: setup.motor.as_ref().and_then(Motor::hybrid).cloned(),
            rail_start_ecef,
            rail_dir_ecef,
            guides: setup.start.rail_guides(),
            tip_off: None,
            start_cg_station_m: 0.0,
            next_output_s: 0.0,
            last_eval: Cell::new(None),
            last_tracked_s: 0.0,
            max_rail_travel_m: 0.0,
            tracked: warnings::Tracked::default(),
            staged: None,
            phase_index: 0,
            separation_due_s: None,
            pending_split: false,
            separated: Vec::new(),
            stage_warnings: Vec::new(),
            start_state: None,
        }
    }

    fn six(&self) -> SixDof<'_> {
        SixDof {
            env: &self.setup.env,
            mass: self.setup.mass.as_ref(),
            aero: self.setup.aero.as_ref(),
            propulsion: match &self.motor {
                Some(m) => m.as_propulsion(),
                None => &NoThrust,
            },
            options: self.setup.options,
            last_evaluation: Some(&self.last_eval),
        }
    }

    /// Evaluates the current mode's model at (t, y).
    fn evaluate(&self, t: f64, y: &[f64], dy: Option<&mut [f64]>) -> Evaluation {
        match self.mode {
            Mode::Free => self.six().evaluate(t, y, dy),
            Mode::Rail => self.rail_system().evaluate(t, y, dy),
            Mode::TipOff => self.tip_off_system().evaluate(t, y, dy),
            Mode::Descent => self.descent_system().evaluate(t, y, dy),
        }
    }

    fn rail_system(&self) -> RailSystem<'_> {
        RailSystem {
            six: self.six(),
            direction_ecef: self.rail_dir_ecef,
            start_ecef_m: self.rail_start_ecef,
        }
    }

    fn tip_off_system(&self) -> TipOffSystem<'_> {
        let start = self.tip_off.expect("the tip-off has started");
        TipOffSystem {
            six: self.six(),
            direction_ecef: self.rail_dir_ecef,
            guide_origin_ecef_m: start.guide_origin_ecef_m,
            guide_body_m: start.guide_body_m,
        }
    }

    /// Travel along the rail at which the present sliding or pivoting phase
    /// ends (the forward guide leaving in the slide with guides, the aft guide
    /// leaving in the tip-off), measured as `event_values` measures it, m.
    fn phase_end_travel_m(&self) -> f64 {
        match (&self.setup.start, self.mode) {
            (Start::Rail(rail), Mode::Rail) => rail.slide_travel_m(),
            (Start::Rail(rail), Mode::TipOff) => rail.exit_travel_m() - rail.slide_travel_m(),
            _ => 0.0,
        }
    }

    /// Travel up the rail in the slide, m: the CG's without guides (as it has
    /// always been), the structure's (so the guides') with them, for which
    /// `cg_station_m` gives the CG's present station.
    fn slide_travel_m(&self, t: f64, y: &[f64], cg_station_m: impl FnOnce() -> f64) -> f64 {
        let travel = self.rail_system().travel(t, y).0;
        if self.guides.is_some() {
            travel + cg_station_m() - self.start_cg_station_m
        } else {
            travel
        }
    }

    fn descent_system(&self) -> DescentSystem<'_> {
        // Under the canopy the vehicle's own aerodynamics are replaced by the
        // canopies': skip evaluating them.
        DescentSystem {
            six: SixDof {
                aero: &NoAero,
                ..self.six()
            },
            cds_m2: self.cds_m2,
            cys_m2: self.cys_m2,
        }
    }

    fn phase(&self, t: f64) -> Phase {
        match self.mode {
            // The aft guide is still on the rail during the tip-off.
            Mode::Rail | Mode::TipOff => Phase::Rail,
            Mode::Descent => Phase::UnderCanopy,
            Mode::Free => {
                let burning = self
                    .motor
                    .as_ref()
                    .is_some_and(|m| m.powered_at(t, self.summary.burnout_time_s));
                if burning {
                    Phase::Powered
                } else {
                    Phase::Coast
                }
            }
        }
    }

    fn row(&self, t: f64, y: &[f64]) -> [f64; WIDTH] {
        self.row_of(t, &self.evaluate(t, y, None))
    }

    fn row_of(&self, t: f64, e: &Evaluation) -> [f64; WIDTH] {
        history::row(e, self.phase(t), &self.setup.pad, self.setup.env.earth.omega_rad_s())
    }

    fn agl(&self, t: f64, y: &[f64]) -> f64 {
        let local = self.setup.env.earth.local(
            t,
            &crate::dynamics::state::position(y),
            &crate::dynamics::state::velocity(y),
        );
        local.altitude_m - self.setup.pad.geo.altitude_m
    }

    /// Ambient pressure at the vehicle, Pa.
    fn ambient_pressure(&self, t: f64, y: &[f64]) -> f64 {
        let local = self.setup.env.earth.local(
            t,
            &crate::dynamics::state::position(y),
            &crate::dynamics::state::velocity(y),
        );
        self.setup.env.atmosphere.at_unchecked(local.altitude_m).pressure_pa
    }

    fn up_speed(&self, t: f64, y: &[f64]) -> f64 {
        let local = self.setup.env.earth.local(
            t,
            &crate::dynamics::state::position(y),
            &crate::dynamics::state::velocity(y),
        );
        -local.v_rel_ned_m_s.z
    }

    fn event(&mut self, name: &str, t: f64, y: &[f64]) {
        let agl = self.agl(t, y);
        self.events.push(Event {
            name: name.to_string(),
            time_s: t,
            altitude_agl_m: agl,
        });
        if self.record {
            // An event row replaces an output row at the same instant, so the
            // history's times stay strictly increasing.
            let r = self.row(t, y);
            match self.history.last_time_s() {
                Some(last_t) if (last_t - t).abs() < 1e-9 => self.history.replace_last(r),
                _ => self.history.push(r),
            }
        }
    }

    /// Next known-time discontinuity after t (or the end time).
    fn next_scheduled(&self, t: f64) -> f64 {
        let mut next = self.setup.max_time_s;
        let mut consider = |x: f64| {
            if x > t + 1e-12 && x < next {
                next = x;
            }
        };
        if let Some(at) = self.separation_due_s {
            consider(at);
        }
        if let Some(m) = &self.motor {
            m.for_each_scheduled_time(&mut consider);
        }
        for (i, p) in self.setup.parachutes.iter().enumerate() {
            if self.deployed[i] || !p.works {
                continue;
            }
            if let Some(at) = self.scheduled_deploy[i] {
                consider(at);
            } else if p.trigger == DeployTrigger::Time {
                consider(p.time_s + p.delay_s);
            }
        }
        next
    }

    /// The history's rows on the `output_step_s` grid up to `t_end` and the
    /// summary's extremes on the `EXTREMES_SAMPLE_S` grid strictly inside
    /// (t_prev, t_end) (until apogee, off the canopy), from the dense output.
    /// An instant on both grids is evaluated once: the row and the extremes
    /// see the same evaluation, so recording adds only the rows off the
    /// extremes' grid (with the default 0.1 s output step, the descent's).
    fn sample_step(&mut self, integ: &Integrator, t_prev: f64, t_end: f64, scratch: &mut [f64]) {
        let dt = self.setup.output_step_s;
        if self.record && dt <= 0.0 {
            integ.dense(t_end, scratch);
            let r = self.row(t_end, scratch);
            self.history.push(r);
        }
        let rows = self.record && dt > 0.0;
        let track = !self.apogee_done && self.mode != Mode::Descent;
        // The extremes' grid as whole multiples of its step, like the output grid
        // (so instants on both are the same number).
        let mut k = (t_prev / EXTREMES_SAMPLE_S).floor() + 1.0;
        loop {
            let row_t = (rows && self.next_output_s <= t_end + 1e-12).then_some(self.next_output_s);
            let mut ext_t = None;
            while track && k * EXTREMES_SAMPLE_S < t_end - 1e-9 {
                let ts = k * EXTREMES_SAMPLE_S;
                if ts > t_prev + 1e-9 {
                    ext_t = Some(ts);
                    break;
                }
                k += 1.0;
            }
            let (t, row, extremes) = match (row_t, ext_t) {
                (None, None) => break,
                (Some(r), Some(x)) if (r - x).abs() < 1e-9 => (r, true, true),
                (Some(r), Some(x)) if r < x => (r, true, false),
                (Some(r), None) => (r, true, false),
                (_, Some(x)) => (x, false, true),
            };
            if row {
                if t >= t_prev - 1e-12 {
                    integ.dense(t.clamp(t_prev, t_end), scratch);
                    let e = self.evaluate(t, scratch, None);
                    self.history.push(self.row_of(t, &e));
                    if extremes {
                        self.track_evaluation(t, &e);
                    }
                }
                self.next_output_s += dt;
                // Avoid accumulated round-off in the output grid.
                self.next_output_s = (self.next_output_s / dt).round() * dt;
            } else {
                integ.dense(t, scratch);
                let e = self.evaluate(t, scratch, None);
                self.track_evaluation(t, &e);
            }
            if extremes {
                k += 1.0;
            }
        }
    }

    /// The evaluation at (t, y): the cached one when the integrator's last call was there.
    fn evaluation_at(&self, t: f64, y: &[f64]) -> Evaluation {
        match self.last_eval.get() {
            Some(e) if e.t_s == t => e,
            _ => self.evaluate(t, y, None),
        }
    }

    /// Event functions at the end of a step: (travel - the phase's end travel,
    /// up speed, height above ground). The travel is `slide_travel_m` in the
    /// slide, and the aft guide's since the forward one left in the tip-off.
    fn event_values(&self, t: f64, y: &[f64]) -> (f64, f64, f64) {
        let e = self.evaluation_at(t, y);
        let travel = match self.mode {
            Mode::Rail => self.slide_travel_m(t, y, || e.mass.cg_station_m()) - self.phase_end_travel_m(),
            Mode::TipOff => self.tip_off_system().guide_travel_m(t, y, &e) - self.phase_end_travel_m(),
            Mode::Free | Mode::Descent => 0.0,
        };
        (
            travel,
            -e.local.v_rel_ned_m_s.z,
            e.local.altitude_m - self.setup.pad.geo.altitude_m,
        )
    }

    fn track_maxima(&mut self, t: f64, y: &[f64]) {
        let e = self.evaluation_at(t, y);
        self.track_evaluation(t, &e);
    }

    fn track_evaluation(&mut self, t: f64, e: &Evaluation) {
        let powered = self.mode == Mode::Free && self.phase(t) == Phase::Powered;
        let s = &mut self.summary;
        if e.mach > s.max_mach {
            s.max_mach = e.mach;
            s.max_mach_time_s = t;
        }
        s.max_speed_m_s = s.max_speed_m_s.max(e.local.v_rel_ned_m_s.norm());
        s.max_dynamic_pressure_pa = s.max_dynamic_pressure_pa.max(e.dynamic_pressure_pa);
        // A step counts as outside the aerodynamic table when its end state is.
        if e.aero.out_of_table {
            s.time_outside_aero_table_s += t - self.last_tracked_s;
        }
        self.last_tracked_s = t;
        // Acceleration relative to the Earth, as recorded in the history.
        let acc = history::relative_acceleration(e, self.setup.env.earth.omega_rad_s()).norm();
        if acc > s.max_acceleration_m_s2 {
            s.max_acceleration_m_s2 = acc;
            self.tracked.max_acceleration_time_s = t;
        }
        if self.mode == Mode::Free {
            // Total angle of attack: cos(total) = cos(alpha) cos(beta), the axial
            // component of the unit air-relative velocity.
            let aoa = e.airflow_body.x.clamp(-1.0, 1.0).acos().to_degrees();
            s.max_angle_of_attack_deg = s.max_angle_of_attack_deg.max(aoa);
            let higher = |m: Option<(f64, f64)>| {
                if m.is_none_or(|(a, _)| aoa > a) {
                    Some((aoa, t))
                } else {
                    m
                }
            };
            if !self.apogee_done {
                self.tracked.max_ascent_aoa = higher(self.tracked.max_ascent_aoa);
            }
            if powered {
                self.tracked.max_powered_aoa = higher(self.tracked.max_powered_aoa);
            }
        }
        let w = e.omega_body_rad_s.map(f64::to_degrees);
        s.max_roll_rate_deg_s = s.max_roll_rate_deg_s.max(w.x.abs());
        s.max_pitch_rate_deg_s = s.max_pitch_rate_deg_s.max(w.y.abs());
        s.max_yaw_rate_deg_s = s.max_yaw_rate_deg_s.max(w.z.abs());
        let ned = self.setup.pad.ned_m(&e.local.r_ecef_m);
        s.max_horizontal_distance_m = s.max_horizontal_distance_m.max(ned.x.hypot(ned.y));
        if powered {
            if let Some(margin) = self.static_margin_cal(e) {
                let s = &mut self.summary;
                s.static_margin_min_powered_cal =
                    Some(s.static_margin_min_powered_cal.map_or(margin, |m| m.min(margin)));
                s.static_margin_max_powered_cal =
                    Some(s.static_margin_max_powered_cal.map_or(margin, |m| m.max(margin)));
            }
        }
    }

    /// (CP - CG) / reference diameter, cal, as the history records it (None
    /// when the aerodynamics gives no CP, e.g. a six-component table).
    fn static_margin_cal(&self, e: &Evaluation) -> Option<f64> {
        let cp = e.aero.cp_station_m?;
        let margin = (cp - e.mass.cg_station_m()) / self.setup.pad.reference_diameter_m;
        margin.is_finite().then_some(margin)
    }

    fn run_inner(mut self) -> (Flight, Vec<Separated>) {
        let mut setup = self.setup;
        let (mut t, mut y) = match self.start_state.take() {
            Some((t0, y0)) => (t0, y0),
            None => (0.0, setup.initial_state()),
        };
        self.last_tracked_s = t;
        let n = y.len();
        let mut scratch = vec![0.0; n];
        let mut integ = match Integrator::new(setup.integrator, n, setup.settings) {
            Ok(i) => i,
            Err(e) => return self.finish_staged(t, &y, EndReason::Failed(e.to_string())),
        };
        if self.record {
            let r = self.row(t, &y);
            self.history.push(r);
            self.next_output_s = t + setup.output_step_s;
        }
        self.start_cg_station_m = self.evaluate(t, &y, None).mass.cg_station_m();
        let mut prev_events = self.event_values(t, &y);
        let reason = loop {
            if t >= setup.max_time_s - 1e-12 {
                break if matches!(self.mode, Mode::Rail | Mode::TipOff) {
                    EndReason::StayedOnRail
                } else {
                    EndReason::MaxTime
                };
            }
            let t_stop = self.next_scheduled(t);
            let t_prev = t;
            // A Rosenbrock-W method is explicit on the rail (W = 0): the rail's
            // rest condition switches the acceleration, and a difference quotient
            // across it would put a spurious, huge entry into the Jacobian.
            //
            // In free flight the position columns are left out of W: the
            // acceleration depends on the position only through gravity's
            // gradient (2g/R ~ 3e-6 1/s^2) and the air's density and sound speed
            // with height (a/H ~ 5e-3 1/s^2 at the highest dynamic pressure):
            // modes of 0.07 rad/s or slower, far from stiff at any step the
            // tolerance allows, while the weathercock pair (to 26 rad/s) lives
            // in the velocity, attitude and rate columns. A W-method keeps its
            // order for any W; this saves 3 of the 13 evaluations of a Jacobian.
            let implicit = match self.mode {
                Mode::Rail | Mode::TipOff => 0..0,
                Mode::Free => crate::dynamics::state::IDX_VELOCITY..y.len(),
                Mode::Descent => 0..y.len(),
            };
            integ.set_jacobian_columns(implicit);
            let step = match self.mode {
                Mode::Free => integ.step(&mut self.six(), &mut t, &mut y, t_stop),
                Mode::Rail => integ.step(&mut self.rail_system(), &mut t, &mut y, t_stop),
                Mode::TipOff => integ.step(&mut self.tip_off_system(), &mut t, &mut y, t_stop),
                Mode::Descent => integ.step(&mut self.descent_system(), &mut t, &mut y, t_stop),
            };
            if let Err(e) = step {
                break EndReason::Failed(e.to_string());
            }
            if let Some(msg) = self
                .motor
                .as_ref()
                .and_then(|m| m.as_propulsion().fault())
                .or_else(|| self.hybrid.as_ref().and_then(|h| h.fault()))
            {
                break EndReason::Failed(msg);
            }
            if let Some(why) = self.diverged(t_prev, t, &y, &integ) {
                break EndReason::Failed(why);
            }
            if self.history.len() >= MAX_HISTORY_ROWS {
                break EndReason::Failed(format!(
                    "the history reached {MAX_HISTORY_ROWS} rows at t = {t:.3} s: raise simulation.output_step_s \
                     (now {} s)",
                    setup.output_step_s
                ));
            }
            if integ.accepted_steps() >= MAX_STEPS {
                break EndReason::Failed(format!(
                    "the flight took {MAX_STEPS} integrator steps by t = {t:.3} s without ending: a stiff input \
                     (a large canopy side force, a tiny tolerance); loosen simulation.rtol or check the case"
                ));
            }

            // State events on this step; the earliest wins. The event functions at
            // both ends of the step come from the cached evaluations, so the root
            // finder only runs on the rare steps where a sign changes.
            let (travel1, up1, agl1) = self.event_values(t, &y);
            let (travel0, up0, agl0) = prev_events;
            prev_events = (travel1, up1, agl1);
            let falls = |a: f64, b: f64| a > 0.0 && b <= 0.0;
            let mut hit: Option<(f64, FlightEvent)> = None;
            let mut consider = |h: Option<f64>, event: FlightEvent| {
                if let Some(th) = h {
                    if hit.is_none_or(|(t0, _)| th < t0) {
                        hit = Some((th, event));
                    }
                }
            };
            match self.mode {
                Mode::Rail => {
                    let length = self.phase_end_travel_m();
                    if travel0 < 0.0 && travel1 >= 0.0 {
                        let h = integ.locate_event(
                            |tt, yy| {
                                let cg = || self.six().evaluate(tt, yy, None).mass.cg_station_m();
                                self.slide_travel_m(tt, yy, cg) - length
                            },
                            Direction::Rising,
                            EVENT_TOL_S,
                            &mut scratch,
                        );
                        let event = if self.guides.is_some() {
                            FlightEvent::ForeGuideExit
                        } else {
                            FlightEvent::RailExit
                        };
                        consider(h.map(|h| h.t), event);
                    }
                    // A vehicle that moved up the rail and slides back to its foot
                    // (a vehicle resting at the foot wobbles by round-off only).
                    self.max_rail_travel_m = self.max_rail_travel_m.max(travel1 + length);
                    if self.max_rail_travel_m > RAIL_MOVED_M && falls(travel0 + length, travel1 + length) {
                        let rail = self.rail_system();
                        let h = integ.locate_event(
                            |tt, yy| rail.travel(tt, yy).0,
                            Direction::Falling,
                            EVENT_TOL_S,
                            &mut scratch,
                        );
                        consider(h.map(|h| h.t), FlightEvent::FellBackOnRail);
                    }
                }
                Mode::TipOff => {
                    // The aft guide leaves the rail, or slides back until the
                    // forward one would meet the rail again: the flight ends
                    // there as a vehicle that fell back on the rail.
                    let length = self.phase_end_travel_m();
                    let tip = self.tip_off_system();
                    let guide_travel = |tt: f64, yy: &[f64]| {
                        let e = tip.six.evaluate(tt, yy, None);
                        tip.guide_travel_m(tt, yy, &e)
                    };
                    if travel0 < 0.0 && travel1 >= 0.0 {
                        let h = integ.locate_event(
                            |tt, yy| guide_travel(tt, yy) - length,
                            Direction::Rising,
                            EVENT_TOL_S,
                            &mut scratch,
                        );
                        consider(h.map(|h| h.t), FlightEvent::RailExit);
                    }
                    // The guide starts the tip-off at zero travel: the margin puts
                    // that start on the positive side, so a slide back from the
                    // very first step is seen too.
                    let back = |g: f64| g + length + TIP_OFF_FALL_BACK_MARGIN_M;
                    if falls(back(travel0), back(travel1)) {
                        let h = integ.locate_event(
                            |tt, yy| guide_travel(tt, yy) + TIP_OFF_FALL_BACK_MARGIN_M,
                            Direction::Falling,
                            EVENT_TOL_S,
                            &mut scratch,
                        );
                        consider(h.map(|h| h.t), FlightEvent::FellBackOnRail);
                    }
                }
                Mode::Free | Mode::Descent => {
                    if !self.apogee_done && falls(up0, up1) {
                        let h = integ.locate_event(
                            |tt, yy| self.up_speed(tt, yy),
                            Direction::Falling,
                            EVENT_TOL_S,
                            &mut scratch,
                        );
                        consider(h.map(|h| h.t), FlightEvent::Apogee);
                    }
                    if self.apogee_done {
                        for (i, p) in setup.parachutes.iter().enumerate() {
                            if !self.deployed[i]
                                && p.works
                                && p.trigger == DeployTrigger::Altitude
                                && self.scheduled_deploy[i].is_none()
                                && falls(agl0 - p.altitude_agl_m, agl1 - p.altitude_agl_m)
                            {
                                let h = integ.locate_event(
                                    |tt, yy| self.agl(tt, yy) - p.altitude_agl_m,
                                    Direction::Falling,
                                    EVENT_TOL_S,
                                    &mut scratch,
                                );
                                consider(h.map(|h| h.t), FlightEvent::DeployAltitude);
                            }
                        }
                    }
                    if let Some(SeparationRule::AtAltitude(h)) = self.separation().map(|s| s.rule) {
                        if self.separation_due_s.is_none() && !self.pending_split && falls(h - agl0, h - agl1) {
                            let e = integ.locate_event(
                                |tt, yy| self.agl(tt, yy) - h,
                                Direction::Rising,
                                EVENT_TOL_S,
                                &mut scratch,
                            );
                            consider(e.map(|e| e.t), FlightEvent::SeparationAltitude);
                        }
                    }
                    if let Some(Motor::Set(set)) = &self.motor {
                        // Motors lit climbing through a height (air starts).
                        for (_, h) in set.pending_altitudes() {
                            if falls(h - agl0, h - agl1) {
                                let e = integ.locate_event(
                                    |tt, yy| self.agl(tt, yy) - h,
                                    Direction::Rising,
                                    EVENT_TOL_S,
                                    &mut scratch,
                                );
                                consider(e.map(|e| e.t), FlightEvent::IgnitionAltitude);
                            }
                        }
                    }
                    if setup.stop_at_ground && falls(agl0, agl1) {
                        let h = integ.locate_event(
                            |tt, yy| self.agl(tt, yy),
                            Direction::Falling,
                            EVENT_TOL_S,
                            &mut scratch,
                        );
                        consider(h.map(|h| h.t), FlightEvent::Impact);
                    }
                }
            }

            // The hybrid motor's burnout and liquid runout (after ignition, any mode).
            if let Some(h) = &self.hybrid {
                if t_prev >= h.ignition_time_s - 1e-12 {
                    let motor_states = RIGID_BODY_STATES..RIGID_BODY_STATES + HYBRID_FLIGHT_STATES;
                    if !self.burnout_done && !self.ignition_checked {
                        // A motor that cannot light burns out at ignition.
                        self.ignition_checked = true;
                        integ.dense(t_prev, &mut scratch);
                        let pa = self.ambient_pressure(t_prev, &scratch);
                        if h.burn_margin(&scratch[motor_states.clone()], pa) <= 0.0 {
                            consider(Some(t_prev), FlightEvent::Burnout);
                        }
                    }
                    if !self.burnout_done {
                        let e = integ.locate_event(
                            |tt, yy| h.burn_margin(&yy[motor_states.clone()], self.ambient_pressure(tt, yy)),
                            Direction::Falling,
                            EVENT_TOL_S,
                            &mut scratch,
                        );
                        consider(e.map(|e| e.t), FlightEvent::Burnout);
                    }
                    if !self.runout_done {
                        let e = integ.locate_event(
                            |_, yy| h.runout_margin_kg(&yy[motor_states.clone()]),
                            Direction::Falling,
                            EVENT_TOL_S,
                            &mut scratch,
                        );
                        consider(e.map(|e| e.t), FlightEvent::LiquidRunout);
                    }
                }
            }

            let t_end = hit.map(|h| h.0).unwrap_or(t);
            self.sample_step(&integ, t_prev, t_end, &mut scratch);
            if let Some((th, event)) = hit {
                integ.dense(th, &mut scratch);
                t = th;
                y.copy_from_slice(&scratch);
                self.track_maxima(t, &y);
                if let Some(reason) = self.handle_state_event(event, t, &y) {
                    break reason;
                }
                integ.reset();
                prev_events = self.event_values(t, &y);
            } else {
                self.track_maxima(t, &y);
                if (t - t_stop).abs() < 1e-12 && self.handle_time_events(t, &y) {
                    integ.reset();
                    prev_events = self.event_values(t, &y);
                }
            }
            if self.pending_split {
                self.pending_split = false;
                y = self.separate(t, &y);
                setup = self.setup;
                self.summary.steps += integ.accepted_steps();
                self.summary.evaluations += integ.evaluations();
                scratch = vec![0.0; y.len()];
                integ = match Integrator::new(setup.integrator, y.len(), setup.settings) {
                    Ok(i) => i,
                    Err(e) => break EndReason::Failed(e.to_string()),
                };
                prev_events = self.event_values(t, &y);
            }
            // Resting at the foot of the rail with nothing left to push it: the
            // flight is over (rather than waiting on the rail until the maximum time).
            if self.mode == Mode::Rail && self.burnout_done {
                let (travel, speed) = self.rail_system().travel(t, &y);
                if travel <= 1e-9 && speed <= 1e-9 {
                    break EndReason::StayedOnRail;
                }
            }
        };
        self.summary.steps += integ.accepted_steps();
        self.summary.evaluations += integ.evaluations();
        self.finish_staged(t, &y, reason)
    }

    fn finish_staged(mut self, t: f64, y: &[f64], reason: EndReason) -> (Flight, Vec<Separated>) {
        let separated = std::mem::take(&mut self.separated);
        (self.finish(t, y, reason), separated)
    }

    /// Why the integration diverged on the step that just ended, if it did: a
    /// non-finite state, or a state no flight of this kind reaches (faster than
    /// the Earth's escape speed several times over, or far below the ground),
    /// with the step size and the remedy.
    fn diverged(&self, t_prev: f64, t: f64, y: &[f64], integ: &Integrator) -> Option<String> {
        let non_finite = y.iter().any(|v| !v.is_finite());
        let speed_m_s = crate::dynamics::state::velocity(y).norm();
        let radius_m = crate::dynamics::state::position(y).norm();
        // A round Earth's centre is 6,357 km below the poles: 1,000 km from it is deep underground.
        let round = matches!(
            self.setup.env.earth,
            crate::dynamics::earth_frame::EarthFrame::Round { .. }
        );
        let runaway = speed_m_s > MAX_SPEED_M_S || (round && radius_m < 1.0e6);
        if !(non_finite || runaway) {
            return None;
        }
        let what = if non_finite {
            "the state became non-finite".to_string()
        } else {
            format!("the state left the physical range (speed {speed_m_s:.3e} m/s)")
        };
        let step_s = t - t_prev;
        let remedy = if integ.is_adaptive() {
            "lower simulation.rtol/atol or simulation.max_step_s"
        } else {
            "use integrator = \"ros34pw2\" (the default) or a smaller simulation.step_s"
        };
        Some(format!(
            "integration diverged at t = {t:.6} s: {what} after a step of {step_s:.3e} s; {remedy}"
        ))
    }

    fn finish(mut self, t: f64, y: &[f64], reason: EndReason) -> Flight {
        let e = self.evaluate(t, y, None);
        if self.hybrid.is_some() {
            self.summary.total_impulse_ns = y.get(RIGID_BODY_STATES + 3).copied();
        }
        let s = &mut self.summary;
        s.flight_time_s = t;
        s.under_canopy_at_end = self.mode == Mode::Descent;
        s.end_reason = reason.describe();
        s.warnings = self.setup.warnings.clone();
        s.warnings.append(&mut self.stage_warnings);
        let flight_warnings = warnings::flight_warnings(s, &self.tracked);
        s.warnings.extend(flight_warnings);
        if reason == EndReason::Impact {
            let pad = &self.setup.pad;
            let ned = pad.ned_m(&e.local.r_ecef_m);
            let (dist, bearing) = if pad.flat {
                (ned.x.hypot(ned.y), ned.y.atan2(ned.x).to_degrees().rem_euclid(360.0))
            } else {
                earth::distance_bearing(
                    pad.shape,
                    pad.geo.latitude_deg,
                    pad.geo.longitude_deg,
                    e.local.geo().latitude_deg,
                    e.local.geo().longitude_deg,
                )
            };
            s.impact_time_s = Some(t);
            s.impact_latitude_deg = Some(e.local.geo().latitude_deg);
            s.impact_longitude_deg = Some(e.local.geo().longitude_deg);
            s.impact_north_m = Some(ned.x);
            s.impact_east_m = Some(ned.y);
            s.impact_distance_m = Some(dist);
            s.impact_bearing_deg = Some(bearing);
            s.impact_speed_m_s = Some(e.local.v_rel_ned_m_s.norm());
        }
        if self.record {
            let last_t = self.history.last_time_s().unwrap_or(-1.0);
            if (last_t - t).abs() > 1e-9 {
                let r = history::row(&e, self.phase(t), &self.setup.pad, self.setup.env.earth.omega_rad_s());
                self.history.push(r);
            }
        }
        Flight {
            history: self.history,
            events: self.events,
            summary: self.summary,
            end_reason: reason,
            final_state: y.to_vec(),
            bodies: Vec::new(),
        }
    }
}
