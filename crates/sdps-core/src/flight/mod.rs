//! Flies a [`FlightSetup`]: the runner with its phases and events
//! ([`runner`]), the rail and descent constraints ([`constraints`]), the
//! tip-off about the aft rail guide ([`tipoff`]), the motors
//! as the dynamics sees them ([`motor`], [`hybrid`]), the recorder
//! ([`history`]) and the [`summary`]. This room knows nothing of the case file:
//! [`crate::build`] turns a case into a [`FlightSetup`].

pub mod constraints;
pub mod events;
pub mod history;
pub mod hybrid;
pub mod motor;
pub mod motor_set;
pub mod recovery;
mod runner;
pub mod staging;
pub mod summary;
pub mod tipoff;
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
    /// Without guides: the travel along the rail until the vehicle is free, m.
    /// With guides: the rail's length from its foot, where the vehicle's aft
    /// end rests (as OpenRocket and RocketPy read "rail length"), m.
    pub length_m: f64,
    /// Elevation above the horizontal, deg.
    pub elevation_deg: f64,
    /// Direction it points, deg clockwise from true north.
    pub azimuth_deg: f64,
    /// The rail guides (buttons or lugs): with them the vehicle slides until
    /// the forward guide leaves, pivots about the aft guide until that one
    /// leaves too (the tip-off, [`tipoff`]), then flies free. Without them it
    /// slides `length_m` and flies free.
    pub guides: Option<RailGuides>,
}

/// Where the rail guides hold the vehicle, stations in m aft of the nose tip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailGuides {
    /// The forward guide (its forward end for a lug), m.
    pub fore_station_m: f64,
    /// The aft guide (its aft end for a lug), m.
    pub aft_station_m: f64,
    /// The vehicle's aft end, which rests on the rail's foot at the start, m.
    pub aft_end_station_m: f64,
}

impl Rail {
    /// Travel along the rail at which the vehicle stops sliding: the forward
    /// guide leaves with guides, L - (aft end - fore) (RocketPy's
    /// `Flight.effective_1rl`, rocketpy/simulation/flight.py: the rail length
    /// less the distance from the nozzle, at the rail's foot, to the upper
    /// button); the whole length without, m.
    pub fn slide_travel_m(&self) -> f64 {
        match self.guides {
            Some(g) => self.length_m - (g.aft_end_station_m - g.fore_station_m),
            None => self.length_m,
        }
    }

    /// Travel along the rail at which the aft guide leaves it, L - (aft end -
    /// aft) (RocketPy's `Flight.effective_2rl`, the same for the lower button),
    /// m; the whole length without guides.
    pub fn exit_travel_m(&self) -> f64 {
        match self.guides {
            Some(g) => self.length_m - (g.aft_end_station_m - g.aft_station_m),
            None => self.length_m,
        }
    }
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

    /// The rail guides, when the flight starts on a rail that has them.
    pub fn rail_guides(&self) -> Option<RailGuides> {
        match self {
            Start::Rail(r) => r.guides,
            Start::Free(_) => None,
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
    /// The stages a staged flight dropped, each flown from its separation to
    /// its own end (empty for one body).
    pub bodies: Vec<Flight>,
}
