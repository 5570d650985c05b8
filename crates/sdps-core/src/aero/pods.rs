//! Pods: bodies beside the main body (OpenRocket's pod sets and parallel
//! stages), as the aerodynamics estimate sees them.
//!
//! A pod set is `count` identical pods on a ring about the vehicle axis. The
//! estimate treats one pod as a body of its own (its nose, body sections,
//! transitions, fins, tube fins, launch lugs and rail buttons: the same
//! Barrowman / Niskanen 2009 build-up as the main body, its fins on the pod's
//! own body radius) and adds it once per pod, as OpenRocket's
//! `BarrowmanCalculator` sums every instance of every component:
//!
//! - normal force: each pod's components at their stations along the vehicle
//!   axis (OpenRocket moves each instance's CP onto the axis, so pods on a ring
//!   give no side moment; a single off-axis pod's side moment is left out,
//!   as there);
//! - drag: each pod's skin friction on its wetted area (the whole vehicle's
//!   Reynolds number and one body fineness correction over the body and the
//!   pods, N09 eq. 3.85), its nose and transition pressure drag, the
//!   stagnation drag of a blunt fore face, and the base drag of its aft end;
//! - damping: each pod's components' pitch damping about the vehicle's CG
//!   at their stations, and their roll damping as about the pod's own axis.
//!
//! There is no interference between the pods and the body beyond the sum,
//! as in OpenRocket (no shielding, no channel flow between them).

use super::geometry::{AeroGeometry, ComponentSurface};
use crate::error::SdpsResult;
use crate::vehicle::{Component, Shape, Vehicle};

/// One pod set: one pod's geometry and where its copies are.
#[derive(Debug, Clone, PartialEq)]
pub struct PodGeometry {
    /// The pod set's name (`[[vehicle.pods]]`).
    pub name: String,
    /// Number of pods.
    pub count: u32,
    /// Distance of each pod's axis from the vehicle axis, m (the estimate does
    /// not depend on it: see the module docs).
    pub radial_offset_m: f64,
    /// Station of the pod's fore end, m aft of the vehicle's nose tip.
    pub position_m: f64,
    /// One pod, stations in m aft of its fore end. A pod that does not start
    /// with a nose cone has a zero-length, zero-diameter nose here, which the
    /// estimate leaves out.
    pub geometry: AeroGeometry,
}

impl PodGeometry {
    /// One pod from its components on the vehicle axis at their stations
    /// (m aft of the vehicle's nose tip). `surface` gives a component's own
    /// roughness, fin cross-section, cant and drag override by name.
    pub fn from_vehicle(
        name: &str,
        count: u32,
        radial_offset_m: f64,
        pod: &Vehicle,
        roughness_m: f64,
        surface: &dyn Fn(&str) -> ComponentSurface,
    ) -> SdpsResult<Self> {
        let outer = |c: &&Component| {
            matches!(
                c.shape,
                Shape::NoseCone(_)
                    | Shape::Cylinder(_)
                    | Shape::Frustum(_)
                    | Shape::FinSet(_)
                    | Shape::PlanarFins(_)
                    | Shape::TubeFins(_)
                    | Shape::LaunchLug(_)
                    | Shape::RailButton(_)
            )
        };
        // The pod's fore end: its foremost outer component (inner parts lie inside it).
        let fore = pod
            .components
            .iter()
            .filter(outer)
            .map(|c| c.position_m)
            .fold(f64::INFINITY, f64::min);
        let fore = if fore.is_finite() { fore } else { 0.0 };
        let shifted = Vehicle::from_components(
            pod.components
                .iter()
                .map(|c| {
                    let mut c = c.clone();
                    c.position_m -= fore;
                    c
                })
                .collect(),
        );
        let geometry = AeroGeometry::from_components(&shifted, roughness_m, 0.0, surface, false)?;
        Ok(PodGeometry {
            name: name.to_string(),
            count,
            radial_offset_m,
            position_m: fore,
            geometry,
        })
    }
}
