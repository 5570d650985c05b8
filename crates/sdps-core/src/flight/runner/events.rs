//! The runner's event handling: what a located state event (rail exit,
//! apogee, an altitude deployment, impact, a hybrid's burnout ...) and a
//! scheduled time (ignition, a curve's burnout, timed deployments, a
//! separation) change in the flight's mode, summary and recovery.

use super::{Mode, Runner};
use crate::flight::events::FlightEvent;
use crate::flight::motor::{BurnPhase, Motor};
use crate::flight::motor_set::MotorChange;
use crate::flight::recovery::DeployTrigger;
use crate::flight::staging::SeparationRule;
use crate::flight::summary::{Deployment, EndReason};
use crate::flight::tipoff::TipOffStart;

impl Runner<'_> {
    /// Handles a located state event; returns the end reason when the flight ends.
    pub(super) fn handle_state_event(&mut self, event: FlightEvent, t: f64, y: &[f64]) -> Option<EndReason> {
        match event {
            FlightEvent::ForeGuideExit => {
                let (_, speed) = self.rail_system().travel(t, y);
                self.summary.fore_guide_exit_time_s = Some(t);
                self.summary.fore_guide_exit_speed_m_s = Some(speed);
                let guides = self.guides.expect("a forward guide exit needs the rail guides");
                let start = TipOffStart::at(&self.six(), self.rail_dir_ecef, guides.aft_station_m, t, y);
                self.tip_off = Some(start);
                self.mode = Mode::TipOff;
                self.event(FlightEvent::ForeGuideExit.name(), t, y);
            }
            FlightEvent::RailExit => {
                self.record_tip_off_end(t, y);
                // The CG's speed along the rail (its speed, but for the tip-off's
                // small motion across the rail).
                let (_, speed) = self.rail_system().travel(t, y);
                self.summary.rail_exit_time_s = Some(t);
                self.summary.rail_exit_speed_m_s = Some(speed);
                self.mode = Mode::Free;
                let e = self.evaluate(t, y, None);
                self.summary.static_margin_at_rail_exit_cal = self.static_margin_cal(&e);
                self.event(FlightEvent::RailExit.name(), t, y);
            }
            FlightEvent::Apogee => {
                self.apogee_done = true;
                let e = self.evaluate(t, y, None);
                self.summary.apogee_time_s = Some(t);
                self.summary.apogee_msl_m = Some(e.local.altitude_m);
                self.summary.apogee_agl_m = Some(e.local.altitude_m - self.setup.pad.geo.altitude_m);
                self.summary.apogee_latitude_deg = Some(e.local.geo().latitude_deg);
                self.summary.apogee_longitude_deg = Some(e.local.geo().longitude_deg);
                self.event(FlightEvent::Apogee.name(), t, y);
                self.abandon_unlit_motors(t, y);
                for (i, p) in self.setup.parachutes.iter().enumerate() {
                    if p.trigger == DeployTrigger::Apogee && p.works {
                        self.scheduled_deploy[i] = Some(t + p.delay_s);
                    }
                }
                self.deploy_due(t, y);
            }
            FlightEvent::DeployAltitude => {
                let agl = self.agl(t, y);
                for (i, p) in self.setup.parachutes.iter().enumerate() {
                    if !self.deployed[i]
                        && p.works
                        && p.trigger == DeployTrigger::Altitude
                        && self.scheduled_deploy[i].is_none()
                        && agl <= p.altitude_agl_m + 1e-6
                    {
                        self.scheduled_deploy[i] = Some(t + p.delay_s);
                    }
                }
                self.deploy_due(t, y);
            }
            FlightEvent::FellBackOnRail => {
                self.record_tip_off_end(t, y);
                self.event(FlightEvent::FellBackOnRail.name(), t, y);
                return Some(EndReason::FellBackOnRail);
            }
            FlightEvent::Impact => {
                self.event(FlightEvent::Impact.name(), t, y);
                return Some(EndReason::Impact);
            }
            FlightEvent::Burnout => self.record_burnout(t, y),
            FlightEvent::SeparationAltitude => {
                let delay = self.separation().map_or(0.0, |s| s.delay_s);
                self.separation_due_s = Some(t + delay);
                self.pending_split |= delay <= 0.0;
            }
            FlightEvent::IgnitionAltitude => {
                let agl = self.agl(t, y);
                if let Some(Motor::Set(set)) = &mut self.motor {
                    set.altitude_reached(t, agl);
                }
                // A motor lit with no delay lights now.
                self.advance_motor_set(t, y);
            }
            FlightEvent::LiquidRunout => {
                self.runout_done = true;
                self.summary.liquid_runout_time_s = Some(t);
                self.event(FlightEvent::LiquidRunout.name(), t, y);
            }
        }
        None
    }

    /// At the end of a tip-off (the rail exit, or sliding back), the pitch and
    /// yaw rate relative to the Earth and the angle the body axis turned
    /// through since the forward guide left.
    pub(super) fn record_tip_off_end(&mut self, t: f64, y: &[f64]) {
        let (Mode::TipOff, Some(start)) = (self.mode, self.tip_off) else {
            return;
        };
        let (rate_deg_s, turned_deg) = start.measure(&self.setup.env.earth, t, y);
        self.summary.tip_off_rate_deg_s = Some(rate_deg_s);
        self.summary.tip_off_attitude_change_deg = Some(turned_deg);
        self.tracked.tip_off_end_time_s = Some(t);
    }

    /// Handles events at a scheduled time; returns true when something changed.
    pub(super) fn handle_time_events(&mut self, t: f64, y: &[f64]) -> bool {
        let mut changed = false;
        if let Some(Motor::Curve(m)) = &mut self.motor {
            if m.phase == BurnPhase::BeforeIgnition && t >= m.ignition_time_s - 1e-12 {
                m.phase = BurnPhase::Burning;
            }
        }
        self.advance_motor_set(t, y);
        self.arm_separation_at_own_burnout(t);
        if let Some(m) = &self.motor {
            let due = m.scheduled_burnout_time_s().is_some_and(|tb| t >= tb - 1e-12);
            if !self.burnout_done && due {
                if let Some(Motor::Curve(live)) = &mut self.motor {
                    live.phase = BurnPhase::BurntOut;
                }
                self.record_burnout(t, y);
            }
            changed = true; // thrust kinks and ignition restart the integrator
        }
        changed |= self.deploy_due(t, y);
        if self.separation_due_s.is_some_and(|at| t >= at - 1e-12) {
            self.pending_split = true;
            changed = true;
        }
        changed
    }

    /// A set of motors at a time it was stepped to: each motor's ignition
    /// and burnout as events (`ignition_<motor>`, `burnout_<motor>`); the
    /// stage's burnout is the last motor's (`record_burnout`).
    pub(super) fn advance_motor_set(&mut self, t: f64, y: &[f64]) {
        let Some(Motor::Set(set)) = &mut self.motor else {
            return;
        };
        for change in set.advance(t) {
            let name = match change {
                MotorChange::Ignited(label) => format!("ignition_{label}"),
                MotorChange::BurntOut(label) => format!("burnout_{label}"),
            };
            self.event(&name, t, y);
        }
    }

    /// At the apogee, the motors still waiting for a height they were to
    /// climb through will not light: a warning names them, and the stage has
    /// burnt out if the others have.
    pub(super) fn abandon_unlit_motors(&mut self, t: f64, y: &[f64]) {
        let Some(Motor::Set(set)) = &mut self.motor else {
            return;
        };
        if set.pending_altitudes().next().is_none() {
            return;
        }
        let labels = set.abandon_unlit();
        self.stage_warnings.push(crate::flight::FlightWarning {
            code: "motor_not_lit".into(),
            message: format!(
                "{} never reached the ignition altitude before the apogee and did not light",
                labels.join(", ")
            ),
            time_s: Some(t),
        });
        let done = self.motor.as_ref().and_then(Motor::scheduled_burnout_time_s);
        if !self.burnout_done && done.is_some_and(|tb| tb <= t) {
            self.record_burnout(t, y);
        }
    }

    pub(super) fn record_burnout(&mut self, t: f64, y: &[f64]) {
        self.burnout_done = true;
        let e = self.evaluate(t, y, None);
        self.summary.burnout_time_s = Some(t);
        self.summary.burnout_speed_m_s = Some(e.local.v_rel_ned_m_s.norm());
        self.summary.burnout_altitude_agl_m = Some(e.local.altitude_m - self.setup.pad.geo.altitude_m);
        self.summary.burnout_mach = Some(e.mach);
        self.event(FlightEvent::Burnout.name(), t, y);
        let sep = self.separation().filter(|s| s.rule == SeparationRule::AfterBurnout);
        if let Some(sep) = sep.filter(|_| !self.carries_motors()) {
            self.separation_due_s = Some(t + sep.delay_s);
            self.pending_split |= sep.delay_s <= 0.0;
        }
    }

    /// Deploys every parachute whose time has come; returns true if any did.
    pub(super) fn deploy_due(&mut self, t: f64, y: &[f64]) -> bool {
        let mut any = false;
        for i in 0..self.setup.parachutes.len() {
            let p = &self.setup.parachutes[i];
            if self.deployed[i] || !p.works {
                continue;
            }
            let due = match (p.trigger, self.scheduled_deploy[i]) {
                (_, Some(at)) => t >= at - 1e-9,
                (DeployTrigger::Time, None) => t >= p.time_s + p.delay_s - 1e-9,
                _ => false,
            };
            if due {
                self.deployed[i] = true;
                self.cds_m2 += p.cds_m2;
                self.cys_m2 += p.cys_m2;
                let e = self.evaluate(t, y, None);
                self.summary.deployments.push(Deployment {
                    name: p.name.clone(),
                    time_s: t,
                    altitude_agl_m: e.local.altitude_m - self.setup.pad.geo.altitude_m,
                    speed_m_s: e.local.v_rel_ned_m_s.norm(),
                });
                self.mode = Mode::Descent;
                let name = format!("deploy_{}", p.name);
                self.event(&name, t, y);
                any = true;
            }
        }
        any
    }
}
