//! Products of a case other than a flight: the static fire of its motor
//! (`sdps motor`) and the vehicle's mass budget, stability and outline
//! (`sdps vehicle`).

pub mod static_fire;
pub mod vehicle_report;
