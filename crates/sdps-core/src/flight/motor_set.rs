//! A set of thrust-curve motors in one stage: a cluster (identical motors on a
//! ring about the axis), motors of different kinds side by side, and motors lit
//! later than the launch (at a time, at the burnout of another plus a delay, at
//! an altitude, or after the separation of the stage below).
//!
//! Each motor is a [`CurveMotor`] at its own nozzle position (off the axis for
//! a motor of a ring) with its own thrust direction. The set reports the sum
//! of the thrusts and mass flows, and in [`ClusterTerms`] what one thrust at
//! one point cannot carry: the moment of thrusts off the flow-weighted centre
//! (an off-axis or failed motor pitches the vehicle) and the spread of the
//! jet damping (a ring of nozzles damps roll, ṁ R² ω_x), and each motor's
//! propellant for the mass model, which places it at the motor.
//!
//! A motor whose ignition waits on an event has no ignition time until the
//! event: its [`CurveMotor::ignition_time_s`] is +∞ (no thrust, all its
//! propellant on board) until the flight sets it ([`MotorSet::ignite_at`]).

use nalgebra::{Matrix3, Vector3};

use super::motor::{BurnPhase, CurveMotor};
use crate::dynamics::models::{ClusterTerms, Propulsion, PropulsionSample, MAX_SET_MOTORS};

/// When a motor of a set lights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IgnitionRule {
    /// At its `ignition_time_s` (the launch plus a delay).
    AtTime,
    /// `delay_s` after the separation of the stage below.
    AfterSeparation { delay_s: f64 },
    /// `delay_s` after the burnout of motor `of` of the set.
    AfterBurnout { of: usize, delay_s: f64 },
    /// `delay_s` after climbing through `altitude_agl_m` above the pad.
    AtAltitude { altitude_agl_m: f64, delay_s: f64 },
}

/// One motor of a set.
#[derive(Debug, Clone, PartialEq)]
pub struct SetMotor {
    /// Its name in events and results ("motor", "motor_2" for the second copy of a ring, ...).
    pub label: String,
    /// The case entry it comes from ("motor", or the `name` of one of `motors`):
    /// the copies of a ring share it.
    pub group: String,
    pub motor: CurveMotor,
    pub rule: IgnitionRule,
    /// Its ignition time is known (set from the rule, or given).
    pub ignition_known: bool,
    /// It will not light in this flight (its altitude was never reached).
    pub never_lit: bool,
    /// A motor of a stage above, carried by a staged vehicle's stack and lit
    /// while that stage is still attached (None: the stage's own motor).
    pub origin: Option<MotorOrigin>,
}

/// Where a carried motor belongs: the body (a stage's name, or
/// [`UPPER_BODY`]) and its entry's name there.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorOrigin {
    pub body: String,
    pub group: String,
}

/// The name of a staged vehicle's upper stage in carried motors' labels.
pub const UPPER_BODY: &str = "upper";

/// Which motor of which body a set's member is: (body, entry, copy of the entry).
pub type MotorIdentity = (String, String, usize);

/// The motors of a stage.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorSet {
    pub motors: Vec<SetMotor>,
}

/// What changed for one motor at a time event.
#[derive(Debug, Clone, PartialEq)]
pub enum MotorChange {
    Ignited(String),
    BurntOut(String),
}

impl MotorSet {
    /// A set of motors: at most [`MAX_SET_MOTORS`]; the ignition times the
    /// rules allow are set now (`AtTime` and chains of burnouts from them).
    pub fn new(motors: Vec<SetMotor>) -> Self {
        debug_assert!(motors.len() <= MAX_SET_MOTORS);
        let mut set = MotorSet { motors };
        for m in &mut set.motors {
            m.ignition_known = m.rule == IgnitionRule::AtTime;
            if !m.ignition_known {
                m.motor.ignition_time_s = f64::INFINITY;
            }
            m.motor = m.motor.clone().with_initial_phase();
        }
        set.resolve_burnout_chains();
        set
    }

    /// Sets the ignition of every motor lit by the burnout of a motor whose
    /// burnout time is now known (a curve's burnout is its ignition plus its
    /// burn), until nothing changes.
    fn resolve_burnout_chains(&mut self) {
        loop {
            let mut changed = false;
            for i in 0..self.motors.len() {
                if self.motors[i].ignition_known || self.motors[i].never_lit {
                    continue;
                }
                if let IgnitionRule::AfterBurnout { of, delay_s } = self.motors[i].rule {
                    let source = &self.motors[of];
                    if source.never_lit {
                        self.motors[i].never_lit = true;
                        changed = true;
                    } else if source.ignition_known {
                        let t = source.motor.burnout_time_s() + delay_s;
                        self.set_ignition(i, t);
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
    }

    /// Re-derives the ignitions that follow a burnout, after the burns
    /// changed (a Monte Carlo sample's early burnout or failed motor).
    pub fn reschedule(&mut self) {
        for m in &mut self.motors {
            if matches!(m.rule, IgnitionRule::AfterBurnout { .. }) && m.ignition_known {
                m.ignition_known = false;
                m.motor.ignition_time_s = f64::INFINITY;
            }
        }
        self.resolve_burnout_chains();
    }

    /// Each member's identity, its own body being `body`: the same motor keeps
    /// it in every phase of a staged flight and in its dropped stage.
    pub fn identities(&self, body: &str) -> Vec<MotorIdentity> {
        let mut out: Vec<MotorIdentity> = Vec::with_capacity(self.motors.len());
        for m in &self.motors {
            let (b, g) = match &m.origin {
                Some(o) => (o.body.clone(), o.group.clone()),
                None => (body.to_string(), m.group.clone()),
            };
            let copy = out.iter().filter(|(ob, og, _)| *ob == b && *og == g).count();
            out.push((b, g, copy));
        }
        out
    }

    fn set_ignition(&mut self, i: usize, t_s: f64) {
        let m = &mut self.motors[i];
        m.motor.ignition_time_s = t_s;
        m.motor.phase = BurnPhase::BeforeIgnition;
        m.ignition_known = true;
    }

    /// Lights motor `i` at `t_s` (an altitude reached), and the motors its burnout lights.
    pub fn ignite_at(&mut self, i: usize, t_s: f64) {
        self.set_ignition(i, t_s);
        self.resolve_burnout_chains();
    }

    /// At the separation of the stage below, at `t_s`: lights the motors that
    /// wait on it, and the stage's own `motor` `primary_delay_s` after it when
    /// that one waits on it (the staged setup keeps its rule).
    pub fn after_separation(&mut self, t_s: f64, primary_delay_s: Option<f64>) {
        for i in 0..self.motors.len() {
            if let IgnitionRule::AfterSeparation { delay_s } = self.motors[i].rule {
                if !self.motors[i].ignition_known {
                    self.set_ignition(i, t_s + delay_s);
                }
            }
            if let Some(delay) = primary_delay_s.filter(|_| self.motors[i].group == "motor") {
                self.set_ignition(i, t_s + delay);
            }
        }
        self.resolve_burnout_chains();
    }

    /// The motors still waiting for an altitude: (index, height above the pad, m).
    pub fn pending_altitudes(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.motors.iter().enumerate().filter_map(|(i, m)| match m.rule {
            IgnitionRule::AtAltitude { altitude_agl_m, .. } if !m.ignition_known && !m.never_lit => {
                Some((i, altitude_agl_m))
            }
            _ => None,
        })
    }

    /// The motors that will now never light (their altitude was not reached by
    /// the apogee), with those their burnouts would have lit; returns their labels.
    pub fn abandon_unlit(&mut self) -> Vec<String> {
        let mut labels = Vec::new();
        for m in &mut self.motors {
            if !m.ignition_known && !m.never_lit {
                m.never_lit = true;
            }
        }
        self.resolve_burnout_chains();
        for m in &self.motors {
            if m.never_lit {
                labels.push(m.label.clone());
            }
        }
        labels
    }

    /// Lights every motor waiting for a height at or below `agl_m` (reached
    /// at `t_s`), each its own delay later; returns whether any.
    pub fn altitude_reached(&mut self, t_s: f64, agl_m: f64) -> bool {
        let due: Vec<(usize, f64)> = self
            .motors
            .iter()
            .enumerate()
            .filter_map(|(i, m)| match m.rule {
                IgnitionRule::AtAltitude {
                    altitude_agl_m,
                    delay_s,
                } if !m.ignition_known && !m.never_lit && agl_m >= altitude_agl_m - 1e-6 => Some((i, delay_s)),
                _ => None,
            })
            .collect();
        for &(i, delay) in &due {
            self.ignite_at(i, t_s + delay);
        }
        !due.is_empty()
    }

    /// The earliest known ignition, s (+∞ while none is known).
    pub fn first_ignition_s(&self) -> f64 {
        self.motors
            .iter()
            .filter(|m| m.ignition_known)
            .map(|m| m.motor.ignition_time_s)
            .fold(f64::INFINITY, f64::min)
    }

    /// The last burnout, once every motor that will light has a known ignition, s.
    pub fn last_burnout_s(&self) -> Option<f64> {
        let mut last = f64::NEG_INFINITY;
        for m in &self.motors {
            if m.never_lit {
                continue;
            }
            if !m.ignition_known {
                return None;
            }
            last = last.max(m.motor.burnout_time_s());
        }
        Some(last)
    }

    /// The last burnout of the set's own motors (not those carried for a stage
    /// above), once each of them that will light has a known ignition, s.
    pub fn own_last_burnout_s(&self) -> Option<f64> {
        let mut last = f64::NEG_INFINITY;
        for m in self.motors.iter().filter(|m| m.origin.is_none() && !m.never_lit) {
            if !m.ignition_known {
                return None;
            }
            last = last.max(m.motor.burnout_time_s());
        }
        Some(last)
    }

    /// Every known time at which a thrust changes: ignitions, the curves'
    /// points and burnouts, s.
    pub fn for_each_scheduled_time(&self, mut consider: impl FnMut(f64)) {
        for m in self.motors.iter().filter(|m| m.ignition_known) {
            let ign = m.motor.ignition_time_s;
            consider(ign);
            for bp in m.motor.curve.times_s() {
                consider(ign + bp);
            }
            consider(m.motor.burnout_time_s());
        }
    }

    /// Advances each motor's burn phase to time `t_s` (a scheduled time the
    /// flight stepped to); returns what changed, in the set's order.
    pub fn advance(&mut self, t_s: f64) -> Vec<MotorChange> {
        let mut changes = Vec::new();
        for m in &mut self.motors {
            if !m.ignition_known {
                continue;
            }
            if m.motor.phase == BurnPhase::BeforeIgnition && t_s >= m.motor.ignition_time_s - 1e-12 {
                m.motor.phase = BurnPhase::Burning;
                changes.push(MotorChange::Ignited(m.label.clone()));
            }
            if m.motor.phase == BurnPhase::Burning && t_s >= m.motor.burnout_time_s() - 1e-12 {
                m.motor.phase = BurnPhase::BurntOut;
                changes.push(MotorChange::BurntOut(m.label.clone()));
            }
        }
        changes
    }

    /// Whether any motor burns at `t_s`.
    pub fn burning_at(&self, t_s: f64) -> bool {
        self.motors
            .iter()
            .any(|m| m.ignition_known && t_s >= m.motor.ignition_time_s && t_s < m.motor.burnout_time_s())
    }

    /// Every motor loaded and unlit: the set just before its first ignition.
    pub fn loaded_sample(&self) -> PropulsionSample {
        let mut terms = ClusterTerms::default();
        let mut total = 0.0;
        for (i, m) in self.motors.iter().enumerate() {
            terms.propellant_kg[i] = m.motor.propellant_mass_kg;
            total += m.motor.propellant_mass_kg;
        }
        PropulsionSample {
            nozzle_exit_body_m: self.mean_exit_body_m(),
            propellant_mass_kg: total,
            cluster: Some(terms),
            ..Default::default()
        }
    }

    fn mean_exit_body_m(&self) -> Vector3<f64> {
        let n = self.motors.len().max(1) as f64;
        self.motors
            .iter()
            .fold(Vector3::zeros(), |acc, m| acc + m.motor.nozzle_exit_body_m)
            / n
    }
}

impl Propulsion for MotorSet {
    fn evaluate(&self, t_s: f64, states: &[f64], p_a: f64, d: &mut [f64]) -> PropulsionSample {
        let mut terms = ClusterTerms::default();
        // Each motor's nozzle and thrust, for the moments about the centre found after the sums.
        let mut nozzles = [(Vector3::zeros(), Vector3::zeros()); MAX_SET_MOTORS];
        let (mut thrust, mut mdot, mut propellant, mut nominal) = (Vector3::zeros(), 0.0, 0.0, 0.0);
        let mut weighted_exit = Vector3::zeros();
        let mut burning = false;
        for (i, m) in self.motors.iter().enumerate() {
            let s = m.motor.evaluate(t_s, states, p_a, d);
            thrust += s.thrust_body_n;
            mdot += s.mass_flow_kg_s;
            weighted_exit += s.mass_flow_kg_s * s.nozzle_exit_body_m;
            propellant += s.propellant_mass_kg;
            nominal += m.motor.nominal_thrust_n;
            burning |= s.burning;
            terms.propellant_kg[i] = s.propellant_mass_kg;
            terms.mass_flow_kg_s[i] = s.mass_flow_kg_s;
            nozzles[i] = (s.nozzle_exit_body_m, s.thrust_body_n);
        }
        // The flow-weighted centre of the nozzles (their mean position while none flows).
        let centre = if mdot > 0.0 {
            weighted_exit / mdot
        } else {
            self.mean_exit_body_m()
        };
        for (i, (exit, f)) in nozzles[..self.motors.len()].iter().enumerate() {
            let d_i = exit - centre;
            terms.thrust_moment_about_exit_n_m += d_i.cross(f);
            terms.jet_damping_spread_kg_m2_s +=
                terms.mass_flow_kg_s[i] * (Matrix3::identity() * d_i.norm_squared() - d_i * d_i.transpose());
        }
        PropulsionSample {
            thrust_body_n: thrust,
            nozzle_exit_body_m: centre,
            mass_flow_kg_s: mdot,
            propellant_mass_kg: propellant,
            thrust_fraction: if nominal > 0.0 {
                (thrust.norm() / nominal).min(1.0)
            } else {
                0.0
            },
            burning,
            propellant: None,
            cluster: Some(terms),
        }
    }
}
