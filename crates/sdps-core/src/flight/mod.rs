//! Flies a [`FlightSetup`]: the runner with its phases and events
//! ([`runner`]), the rail and descent constraints ([`constraints`]), the motors
//! as the dynamics sees them ([`motor`], [`hybrid`]), the recorder
//! ([`history`]) and the [`summary`]. This room knows nothing of the case file:
//! [`crate::build`] turns a case into a [`FlightSetup`].

pub mod constraints;
pub mod events;
pub mod history;
pub mod hybrid;
pub mod motor;
pub mod recovery;
mod runner;
pub mod summary;
pub mod warnings;

pub use events::FlightEvent;
pub use recovery::{DeployTrigger, Parachute};
pub use summary::{AeroSources, EndReason, FlightWarning, Summary};

use crate::dynamics::eom::{DynamicsOptions, Environment};
use crate::dynamics::models::{AeroModel, MassModel};
use crate::integrate::{IntegratorKind, IntegratorSettings};
use history::{History, PadFrame};
use motor::Motor;
use summary::Event;

/// How a flight starts.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// On the launch rail at the pad, at rest relative to the Earth.
    Rail(Rail),
    /// In free flight from a given state (verification cases, air starts).
    Free(FreeStart),
}

/// The launch rail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rail {
    /// Travel along the rail until the vehicle is free, m.
    pub length_m: f64,
    /// Elevation above the horizontal, deg.
    pub elevation_deg: f64,
    /// Direction it points, deg clockwise from true north.
    pub azimuth_deg: f64,
}

/// A free-flight initial state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeStart {
    /// Height above the reference surface, m (None: the pad's).
    pub altitude_m: Option<f64>,
    /// Velocity relative to the Earth in local north, east, down, m/s.
    pub velocity_ned_m_s: [f64; 3],
    /// Attitude as 3-2-1 Euler angles [yaw, pitch, roll] relative to local NED, deg.
    pub euler_deg: [f64; 3],
    /// Body rates [p, q, r] relative to the inertial frame, deg/s.
    pub body_rates_deg_s: [f64; 3],
}

impl Start {
    /// Length of the rail, m (0 for a free start).
    pub fn rail_length_m(&self) -> f64 {
        match self {
            Start::Rail(r) => r.length_m,
            Start::Free(_) => 0.0,
        }
    }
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
    pub start: Start,
    pub options: DynamicsOptions,
    pub integrator: IntegratorKind,
    pub settings: IntegratorSettings,
    pub max_time_s: f64,
    pub output_step_s: f64,
    pub stop_at_ground: bool,
    /// Where the aerodynamic coefficients come from (copied to the summary).
    pub aero_sources: AeroSources,
    /// Defaults assumed where the case was silent (copied to the summary).
    pub assumptions: Vec<String>,
    /// Warnings about the case itself (copied to the summary, before the flight's own).
    pub warnings: Vec<FlightWarning>,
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
