//! Pod sets (`[[vehicle.pods]]`): their checks, and each pod's copy of a
//! pod component, placed at the pod's angle and ring radius
//! (docs/models/vehicle.md, "Pods").

use std::collections::HashSet;
use std::f64::consts::PI;

use super::component_key;
use crate::case::vehicle::{ComponentConfig, PodSetConfig};
use crate::case::{bounds, Case};
use crate::error::{SdpsError, SdpsResult};
use crate::vehicle::Component;

/// Which pod of which set a part is a copy in.
#[derive(Debug, Clone, PartialEq)]
pub struct PodCopy {
    /// The pod set's name (`[[vehicle.pods]]`).
    pub set: String,
    /// The pod, from 0 (at the set's `angle_deg`).
    pub index: u32,
    /// The case component's name.
    pub component: String,
}

/// `vehicle.pods.<name>.<field>`.
pub fn pod_key(name: &str, field: &str) -> String {
    format!("vehicle.pods.{name}.{field}")
}

/// Checks `[[vehicle.pods]]`: unique names, at least one pod, a finite ring.
pub(super) fn check_pod_sets(case: &Case) -> SdpsResult<()> {
    let mut names = HashSet::new();
    for (i, p) in case.vehicle.pods.iter().enumerate() {
        if p.name.trim().is_empty() || p.name.contains('.') || !names.insert(p.name.as_str()) {
            return Err(SdpsError::invalid(
                format!("vehicle.pods[{i}].name"),
                format!("{:?}", p.name),
                "a non-empty name without dots, used by no other pod set",
            ));
        }
        if p.count == 0 {
            return Err(SdpsError::invalid(pod_key(&p.name, "count"), p.count, "at least 1 pod"));
        }
        bounds::within(
            &pod_key(&p.name, "radial_offset_m"),
            p.radial_offset_m,
            bounds::MAX_DIMENSION_M,
            "m",
        )?;
        crate::error::require_non_negative(&pod_key(&p.name, "radial_offset_m"), p.radial_offset_m)?;
        crate::error::require_finite(&pod_key(&p.name, "angle_deg"), p.angle_deg)?;
        // A set without components is allowed: a staged flight's bodies keep
        // the case's pod sets while each flies only its own stage's components.
    }
    Ok(())
}

/// The pod set a component names in `pod`.
pub(super) fn pod_set<'a>(case: &'a Case, c: &ComponentConfig, pod: &str) -> SdpsResult<&'a PodSetConfig> {
    case.vehicle.pods.iter().find(|p| p.name == pod).ok_or_else(|| {
        let known: Vec<&str> = case.vehicle.pods.iter().map(|p| p.name.as_str()).collect();
        SdpsError::invalid(
            component_key(&c.name, "pod"),
            format!("{pod:?}"),
            if known.is_empty() {
                "the name of a [[vehicle.pods]] set (the case has none)".to_string()
            } else {
                format!("the name of a [[vehicle.pods]] set ({})", known.join(", "))
            },
        )
    })
}

/// The roll angles of a pod set's pods, rad: `angle_deg + 360 i / count`.
pub fn pod_angles_rad(set: &PodSetConfig) -> Vec<f64> {
    (0..set.count)
        .map(|i| set.angle_deg.to_radians() + 2.0 * PI * i as f64 / set.count as f64)
        .collect()
}

/// A pod component's copy in each pod: the component as placed in the pod
/// (its offsets and roll about the pod's axis), turned by the pod's angle phi
/// about the vehicle axis with the pod's axis at r (cos phi, sin phi). The
/// mass code composes the copies as any off-axis part (parallel axes).
pub(super) fn pod_copies(comp: &Component, set: &PodSetConfig) -> Vec<(Component, u32)> {
    let r = set.radial_offset_m;
    pod_angles_rad(set)
        .into_iter()
        .enumerate()
        .map(|(i, phi)| {
            let (s, c) = phi.sin_cos();
            let mut copy = comp.clone();
            if set.count > 1 {
                copy.name = format!("{} (pod {})", comp.name, i + 1);
            }
            copy.offset_y_m = r * c + comp.offset_y_m * c - comp.offset_z_m * s;
            copy.offset_z_m = r * s + comp.offset_y_m * s + comp.offset_z_m * c;
            copy.roll_rad = comp.roll_rad + phi;
            (copy, i as u32)
        })
        .collect()
}
