//! The events of a flight that the runner locates on the state (the forward
//! rail guide leaving the rail, rail exit,
//! apogee, an altitude deployment, ground impact, a hybrid's burnout and liquid
//! runout). Time events (ignition, a curve's burnout, timed deployments) are
//! stepped to exactly instead; see [`super::runner`].

/// A state event located on the last step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlightEvent {
    /// The forward rail guide leaves the rail (a rail with guides): the tip-off
    /// about the aft guide begins.
    ForeGuideExit,
    /// The vehicle leaves the rail: its aft guide, or its aft end on a rail
    /// without guides.
    RailExit,
    /// The vehicle, having moved up the rail, slides back to its foot, or in
    /// the tip-off back until the forward guide would meet the rail again.
    FellBackOnRail,
    /// The vertical speed relative to the Earth falls through zero.
    Apogee,
    /// The vehicle descends through a parachute's deployment altitude.
    DeployAltitude,
    /// The vehicle reaches the ground (the launch elevation).
    Impact,
    /// A hybrid motor's burn margin falls through zero.
    Burnout,
    /// A hybrid motor's tank runs out of liquid.
    LiquidRunout,
    /// The stack climbs through a stage's separation altitude.
    SeparationAltitude,
    /// The vehicle climbs through the ignition altitude of a motor of its set.
    IgnitionAltitude,
}

impl FlightEvent {
    /// The name recorded in the flight's events and history.
    pub fn name(self) -> &'static str {
        match self {
            FlightEvent::ForeGuideExit => "fore_guide_exit",
            FlightEvent::RailExit => "rail_exit",
            FlightEvent::FellBackOnRail => "fell_back_on_rail",
            FlightEvent::Apogee => "apogee",
            FlightEvent::DeployAltitude => "deploy_altitude",
            FlightEvent::Impact => "impact",
            FlightEvent::Burnout => "burnout",
            FlightEvent::LiquidRunout => "liquid_runout",
            FlightEvent::SeparationAltitude => "separation_altitude",
            FlightEvent::IgnitionAltitude => "ignition_altitude",
        }
    }
}
