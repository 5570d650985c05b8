//! Flies a [`FlightSetup`]: the runner with its phases and events
//! ([`runner`]), the rail and descent constraints ([`constraints`]), the motors
//! as the dynamics sees them ([`motor`], [`hybrid`]), the recorder
//! ([`history`]) and the [`summary`]. This room knows nothing of the case file:
//! [`crate::build`] turns a case into a [`FlightSetup`].

pub mod constraints;
pub mod history;
pub mod hybrid;
pub mod motor;
mod runner;
pub mod summary;

pub use summary::{EndReason, Summary};

use crate::case::{InitialConfig, Trigger};
use crate::dynamics::eom::{DynamicsOptions, Environment};
use crate::dynamics::models::{AeroModel, MassModel};
use crate::integrate::{IntegratorKind, IntegratorSettings};
use history::{History, PadFrame};
use motor::Motor;
use summary::Event;

/// A parachute ready to fly.
#[derive(Debug, Clone, PartialEq)]
pub struct Parachute {
    pub name: String,
    pub cds_m2: f64,
    pub cys_m2: f64,
    pub trigger: Trigger,
    pub delay_s: f64,
    pub altitude_agl_m: f64,
    pub time_s: f64,
    /// False for a parachute that fails to deploy.
    pub works: bool,
}

/// Everything a flight needs, built once from a case.
pub struct FlightSetup {
    pub name: String,
    pub env: Environment,
    pub mass: Box<dyn MassModel>,
    pub aero: Box<dyn AeroModel>,
    pub motor: Option<Motor>,
    pub parachutes: Vec<Parachute>,
    pub pad: PadFrame,
    pub rail: Option<(f64, f64, f64)>,
    pub initial: Option<InitialConfig>,
    pub options: DynamicsOptions,
    pub integrator: IntegratorKind,
    pub settings: IntegratorSettings,
    pub max_time_s: f64,
    pub output_step_s: f64,
    pub stop_at_ground: bool,
}

/// A simulated flight: its history, events and summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Flight {
    pub history: History,
    pub events: Vec<Event>,
    pub summary: Summary,
    pub end_reason: EndReason,
    /// The state vector at the end (see [`crate::dynamics::state`] for its layout).
    pub final_state: Vec<f64>,
}

