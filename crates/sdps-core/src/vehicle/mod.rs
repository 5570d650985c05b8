//! Vehicle model: geometric primitives, mass properties and assembly.
//!
//! The paper builds the rocket from "a rigid arrangement of constant-density
//! geometric constructs ... flat plates, annuli, cylinders, cones, tangent
//! ogives, quadrilateral prisms and point masses", so that mass, centre of
//! mass, moments and products of inertia follow analytically. This module
//! provides those constructs ([`primitives`], [`revolution`]), their
//! composition ([`MassProperties`], [`Vehicle`]) and the propellant that
//! moves during the burn ([`propellant`], [`MassState`]).
//!
//! # Conventions
//!
//! - SI units; units in names.
//! - Vehicle frame = body axes with the origin at the nose tip: x forward
//!   along the axis, y starboard, z down. A component whose fore end is
//!   `position_m` aft of the tip and of length L occupies
//!   x ∈ [−(position_m + L), −position_m]. Users think in *stations* (distance
//!   aft of the tip): [`MassProperties::cg_station_m`] = −x.
//! - Primitives are defined in a component frame (body axes, origin on the
//!   axis at the component's fore end) and placed by [`Component`].
//! - Inertia tensors are full symmetric matrices in body axes,
//!   I = [[Ixx, −Ixy, −Ixz], [−Ixy, Iyy, −Iyz], [−Ixz, −Iyz, Izz]], with
//!   Ixy = ∫xy dm: the paper's products D = ∫yz dm, E = ∫xz dm, F = ∫xy dm
//!   appear as −D, −E, −F. [`MassProperties::components`] reads them back.
//! - Roll angles are positive about +x: +y (starboard) turns toward +z (down).
//! - Errors name the key path of the field, e.g.
//!   `vehicle.components.nose.length_m = -1: expected a finite number > 0`.
//!
//! # Example
//!
//! ```
//! use sdps_core::vehicle::*;
//! let materials = Materials::new();
//! let glass = materials.fill("vehicle.components.body.material", "fiberglass").unwrap();
//! let vehicle = Vehicle::new()
//!     .with(Component::new("nose", 0.0, NoseCone::shell(NoseProfile::TangentOgive, 0.8, 0.1, 0.003, glass)))
//!     .with(Component::new("body", 0.8, Cylinder::tube(3.2, 0.1, 0.097, glass)))
//!     .with(Component::new("payload", 0.6, PointMass::new(1.0)));
//! let budget = vehicle.budget().unwrap();
//! assert!(budget.total.cg_station_m() > 0.8);
//! ```

pub mod assembly;
pub mod fins;
pub mod guides;
pub mod mass;
pub mod mass_model;
pub mod materials;
pub mod planform;
pub mod primitives;
pub mod propellant;
pub mod revolution;

pub use assembly::{BudgetLine, Component, MassBudget, Shape, Vehicle, COMPONENTS_KEY};
pub use fins::{FilletSection, PlanarFinSet, TubeFinSet};
pub use guides::{LaunchLug, RailButton, RailGuide};
pub use mass::{
    parallel_axis_kg_m2, parallel_axis_rate_kg_m2_s, roll_matrix, Fill, InertiaComponents, MassModel, MassProperties,
    MassState, VolumeProperties,
};
pub use mass_model::{PropellantPart, VehicleMass};
pub use materials::{Materials, DEFAULT_MATERIALS};
pub use planform::{FinPlanform, PlanformIntegrals};
pub use primitives::{
    packed_parachute, Axis, Cylinder, FinSet, FlatPlate, Frustum, HemisphericalShell, PointMass, TrapezoidalFin,
};
pub use propellant::{FuelGrain, OxidizerTank, TankContents};
pub use revolution::{revolve, AxialIntegrals, NoseCone, NoseProfile};
