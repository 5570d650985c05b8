//! The former home of the case, the builders and the flight loop, kept as
//! re-exports for one release. New code uses [`crate::case`], [`crate::build`],
//! [`crate::flight`] and [`crate::reports`].

pub use crate::build;
pub use crate::build::simulate;
pub use crate::case::Case;
pub use crate::flight::summary::{EndReason, Summary};
pub use crate::flight::{history, summary, Flight, FlightSetup};
pub use crate::reports::{static_fire, vehicle_report};

/// The case file's sections (now [`crate::case`]).
pub mod config {
    pub use crate::case::*;
}
/// Thrust-curve and hybrid motors in flight (now [`crate::flight::motor`]).
pub mod motors {
    pub use crate::flight::motor::*;
}
/// Component conversion (now [`crate::build::parts`]).
pub mod vehicle_parts {
    pub use crate::build::parts::*;
}
/// The flight loop (now [`crate::flight`]).
pub mod flight {
    pub use crate::build::simulate;
    pub use crate::flight::*;
}
