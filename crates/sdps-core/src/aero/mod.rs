//! Aerodynamics: coefficient tables (sdps CSV, RASAero II exports, drag
//! curves), the model that flies them, and an empirical estimator that builds
//! a table from the vehicle's geometry.

pub mod estimate;
mod estimate_nose;
pub mod fins;
pub mod geometry;
pub mod grid;
pub mod import;
pub mod laws;
pub mod model;
pub mod pods;
pub mod protuberances;
pub mod table;

pub use estimate::{
    estimate_table, estimate_table_with_pods, mach_points, mach_points_with_pods, ComponentShare, DragBreakdown,
    Estimate, EstimateGrid, MachPoint, Reference,
};
pub use geometry::{
    AeroGeometry, BodySection, ComponentSurface, FinProfile, FinSetGeometry, LaunchLugGeometry, NoseGeometry,
    NoseShape, PlanformKind, RailButtonGeometry, TubeFinSetGeometry,
};
pub use model::{CoefficientScale, DragOverride, TableAero};
pub use pods::PodGeometry;
pub use table::{AeroTable, Coef, ForceSet, MachTable};
