//! The motor of a flight: a thrust curve (constant or from a file) whose
//! propellant drains in proportion to the impulse delivered, or the coupled
//! hybrid model ([`super::hybrid`]).

use super::hybrid::HybridPropulsion;
use super::motor_set::{MotorIdentity, MotorSet};
use crate::dynamics::models::{Propulsion, PropulsionSample};
use crate::env::atmosphere::P0_STANDARD_PA;
use crate::propulsion::curve::ThrustCurve;
use nalgebra::Vector3;

/// A motor flying a thrust curve (a constant thrust is the two-point curve).
/// Its propellant drains in proportion to the impulse delivered,
/// m_p(t) = m_p0 (1 - I(t) / I_total), so the mass flow is m_p0 F(t) / I_total.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveMotor {
    pub curve: ThrustCurve,
    pub ignition_time_s: f64,
    pub propellant_mass_kg: f64,
    /// Nozzle exit relative to the nose tip, body axes, m.
    pub nozzle_exit_body_m: Vector3<f64>,
    /// Unit thrust direction in body axes (misalignment included).
    pub thrust_direction_body: Vector3<f64>,
    /// Multiplier on thrust (and mass flow): 0 for a motor that fails to ignite.
    pub thrust_scale: f64,
    /// Burn cut short at this time after ignition (an early burnout), s.
    pub cutoff_s: f64,
    /// Average thrust over the burn, for the plume coupling's thrust fraction, N.
    pub nominal_thrust_n: f64,
    /// Where the motor is in its burn; the flight loop advances it at ignition and burnout.
    pub phase: BurnPhase,
}

/// The burn state of a motor, set at the ignition and burnout events.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BurnPhase {
    BeforeIgnition,
    Burning,
    BurntOut,
}

impl CurveMotor {
    /// The motor in its phase at the start of a flight: burning when it ignites at t = 0.
    pub fn with_initial_phase(mut self) -> Self {
        self.phase = if self.ignition_time_s <= 0.0 {
            BurnPhase::Burning
        } else {
            BurnPhase::BeforeIgnition
        };
        self
    }

    /// Time of burnout in simulation time, s.
    pub fn burnout_time_s(&self) -> f64 {
        self.ignition_time_s + self.curve.end_time_s().min(self.cutoff_s)
    }
}

impl Propulsion for CurveMotor {
    #[inline]
    fn evaluate(&self, t_s: f64, _states: &[f64], _p_a: f64, _d: &mut [f64]) -> PropulsionSample {
        let tau = t_s - self.ignition_time_s;
        let total = self.curve.total_impulse_ns();
        let end = self.curve.end_time_s().min(self.cutoff_s);
        // Ignition and burnout are discontinuities the flight loop steps to
        // exactly; at the very instant the phase it sets decides the side (a step
        // ending at burnout still sees the thrust, the next one does not).
        // Away from the instants the time alone decides.
        let before = tau < 0.0 || (tau == 0.0 && self.phase == BurnPhase::BeforeIgnition);
        let after = tau > end || (tau == end && self.phase == BurnPhase::BurntOut);
        let (f, impulse) = if before {
            (0.0, 0.0)
        } else if after {
            (0.0, self.curve.impulse_to(end))
        } else {
            self.curve.thrust_and_impulse(tau)
        };
        // A motor that does not ignite (scale 0) keeps its propellant; a scaled
        // thrust burns the propellant on the curve's own schedule.
        let lit = self.thrust_scale > 0.0 && total > 0.0;
        let burned = if lit { impulse / total } else { 0.0 };
        let mdot = if lit { self.propellant_mass_kg * f / total } else { 0.0 };
        let f = f * self.thrust_scale;
        PropulsionSample {
            thrust_body_n: f * self.thrust_direction_body,
            nozzle_exit_body_m: self.nozzle_exit_body_m,
            mass_flow_kg_s: if f > 0.0 { mdot } else { 0.0 },
            propellant_mass_kg: self.propellant_mass_kg * (1.0 - burned),
            thrust_fraction: if self.nominal_thrust_n > 0.0 {
                (f / self.nominal_thrust_n).min(1.0)
            } else {
                0.0
            },
            burning: f > 0.0,
            propellant: None,
            cluster: None,
        }
    }
}

/// The motor of a flight (one per flight setup: the variants' sizes do not matter).
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum Motor {
    /// A thrust curve (or constant thrust).
    Curve(CurveMotor),
    /// The coupled hybrid model.
    Hybrid(Box<HybridPropulsion>),
    /// Several thrust-curve motors: a cluster, or motors lit at different times.
    Set(MotorSet),
}

impl Motor {
    /// Ignition, s of simulation time.
    pub fn ignition_time_s(&self) -> f64 {
        match self {
            Motor::Curve(m) => m.ignition_time_s,
            Motor::Hybrid(h) => h.ignition_time_s,
            Motor::Set(s) => s.first_ignition_s(),
        }
    }

    /// At the separation of the stage below, at `t_s`: a single motor lit
    /// `delay_s` after it (when it waits on it) is lit then; a set lights
    /// the motors whose own rule waits on it.
    pub fn after_separation(&mut self, t_s: f64, delay_s: Option<f64>) {
        match (self, delay_s) {
            (Motor::Curve(m), Some(delay)) => {
                m.ignition_time_s = t_s + delay;
                m.phase = BurnPhase::BeforeIgnition;
            }
            (Motor::Hybrid(h), Some(delay)) => h.ignition_time_s = t_s + delay,
            (Motor::Set(s), delay) => s.after_separation(t_s, delay),
            _ => {}
        }
    }

    /// Burnout time when it is known in advance (a curve; a set once every
    /// motor's ignition is known), s.
    pub fn scheduled_burnout_time_s(&self) -> Option<f64> {
        match self {
            Motor::Curve(m) => Some(m.burnout_time_s()),
            Motor::Hybrid(_) => None,
            Motor::Set(s) => s.last_burnout_s(),
        }
    }

    /// Every known time at which the thrust changes (ignition, a curve's
    /// points, burnout), s of simulation time.
    pub fn for_each_scheduled_time(&self, mut consider: impl FnMut(f64)) {
        match self {
            Motor::Curve(m) => {
                consider(m.ignition_time_s);
                for bp in m.curve.times_s() {
                    consider(m.ignition_time_s + bp);
                }
                consider(m.burnout_time_s());
            }
            Motor::Hybrid(h) => consider(h.ignition_time_s),
            Motor::Set(s) => s.for_each_scheduled_time(consider),
        }
    }

    /// Whether the motor is burning at `t_s` (for a hybrid, whose burnout is
    /// found on the way, `burnout_s` is the one found so far).
    pub fn powered_at(&self, t_s: f64, burnout_s: Option<f64>) -> bool {
        match self {
            Motor::Set(s) => s.burning_at(t_s),
            _ => {
                let end = self.scheduled_burnout_time_s().or(burnout_s);
                t_s >= self.ignition_time_s() && end.is_none_or(|tb| t_s < tb)
            }
        }
    }

    /// What the motor reports just before it ignites: its propellant on board
    /// (a hybrid's filled tank and grain as a [`crate::dynamics::models::PropellantState`]),
    /// no thrust and no flow.
    pub fn ignition_sample(&self) -> PropulsionSample {
        match self {
            Motor::Curve(m) => PropulsionSample {
                propellant_mass_kg: m.propellant_mass_kg,
                ..Default::default()
            },
            Motor::Hybrid(h) => {
                let y = h.initial();
                let mut d = [0.0; super::hybrid::HYBRID_FLIGHT_STATES];
                h.evaluate(h.ignition_time_s - 1.0, &y, P0_STANDARD_PA, &mut d)
            }
            Motor::Set(s) => s.loaded_sample(),
        }
    }

    /// Propellant on board at ignition, kg.
    pub fn initial_propellant_mass_kg(&self) -> f64 {
        self.ignition_sample().propellant_mass_kg
    }

    /// The motor as the dynamics sees it.
    pub fn as_propulsion(&self) -> &dyn Propulsion {
        match self {
            Motor::Curve(m) => m,
            Motor::Hybrid(h) => h.as_ref(),
            Motor::Set(s) => s,
        }
    }

    /// The thrust-curve motors with their identities (`body` the motor's own
    /// body) and whether each one's ignition is known and whether it will never light.
    fn curve_members(&self, body: &str) -> Vec<(MotorIdentity, &CurveMotor, bool, bool)> {
        match self {
            Motor::Curve(m) => vec![((body.to_string(), "motor".to_string(), 0), m, true, false)],
            Motor::Set(s) => s
                .identities(body)
                .into_iter()
                .zip(&s.motors)
                .map(|(id, m)| (id, &m.motor, m.ignition_known, m.never_lit))
                .collect(),
            Motor::Hybrid(_) => Vec::new(),
        }
    }

    /// Takes over the burn of each of its thrust-curve motors that `from`
    /// flew (a staged flight's next phase or dropped stage after a
    /// separation): its ignition, burn phase, failure and cut-off. `body` is
    /// this motor's own body, `from_body` that of `from`; `rename` maps an
    /// identity here to the one it has in `from` (a pod copy's motor is copy p
    /// of the stack's ring). Nozzles and thrust directions stay this motor's own
    /// (its body's stations).
    pub fn take_burn_from(
        &mut self,
        body: &str,
        from: &Motor,
        from_body: &str,
        rename: impl Fn(&MotorIdentity) -> MotorIdentity,
    ) {
        let source = from.curve_members(from_body);
        let find = |id: &MotorIdentity| source.iter().find(|(sid, ..)| *sid == rename(id));
        match self {
            Motor::Curve(m) => {
                if let Some((_, src, _, _)) = find(&(body.to_string(), "motor".to_string(), 0)) {
                    copy_burn(m, src);
                }
            }
            Motor::Set(set) => {
                let ids = set.identities(body);
                for (member, id) in set.motors.iter_mut().zip(&ids) {
                    if let Some((_, src, known, never)) = find(id) {
                        copy_burn(&mut member.motor, src);
                        member.ignition_known = *known;
                        member.never_lit = *never;
                    }
                }
                set.reschedule();
            }
            Motor::Hybrid(_) => {}
        }
    }

    /// The hybrid model, if this is one.
    pub fn hybrid(&self) -> Option<&HybridPropulsion> {
        match self {
            Motor::Hybrid(h) => Some(h.as_ref()),
            Motor::Curve(_) | Motor::Set(_) => None,
        }
    }
}

/// The burn of `src` given to `to` (the same motor in another body's stations).
fn copy_burn(to: &mut CurveMotor, src: &CurveMotor) {
    to.ignition_time_s = src.ignition_time_s;
    to.phase = src.phase;
    to.thrust_scale = src.thrust_scale;
    to.cutoff_s = src.cutoff_s;
}
