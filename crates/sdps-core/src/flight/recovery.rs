//! Recovery devices as the flight flies them. Under a canopy the flight
//! continues as a 3-DOF point mass (the paper's recovery phase; see
//! [`super::constraints::DescentSystem`]); [`super::runner`] schedules the
//! deployments.

/// What deploys a parachute (after its delay).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeployTrigger {
    /// At apogee.
    Apogee,
    /// On descent through `altitude_agl_m` above the ground.
    Altitude,
    /// At `time_s` after the start.
    Time,
}

/// A parachute ready to fly.
#[derive(Debug, Clone, PartialEq)]
pub struct Parachute {
    pub name: String,
    /// Drag area Cd S, m^2.
    pub cds_m2: f64,
    /// Side-force area Cy S, m^2 (acting across the relative wind).
    pub cys_m2: f64,
    pub trigger: DeployTrigger,
    pub delay_s: f64,
    pub altitude_agl_m: f64,
    pub time_s: f64,
    /// False for a parachute that fails to deploy.
    pub works: bool,
}
