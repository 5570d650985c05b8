//! sdps-core: the physics and numerics of the Six Degree-of-freedom
//! Performance Simulator for hybrid sounding rockets.
//!
//! Everything here is pure Rust with SI units inside. The Python package
//! `sdps` wraps it through the `sdps-py` crate.

pub mod aero;
pub mod build;
pub mod case;
pub mod csv_file;
pub mod dynamics;
pub mod env;
pub mod error;
pub mod flight;
pub mod integrate;
pub mod montecarlo;
pub mod propulsion;
pub mod reports;
pub mod sim;
pub mod vehicle;

pub use error::{SdpsError, SdpsResult};
