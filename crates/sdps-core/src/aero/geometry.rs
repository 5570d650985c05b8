//! The vehicle's outer geometry as the aerodynamics estimator sees it: a nose,
//! body sections aft of it (cylinders, or conical transitions), planar fin
//! sets (trapezoidal, elliptical, free-form), tube fins, launch lugs and rail
//! buttons, the surface roughness and the nozzle exit. This is the
//! `[aerodynamics.geometry]` section of a case, and can be built from a
//! component list ([`AeroGeometry::from_vehicle`]).
//!
//! Every piece may carry a `name` (the component it comes from; shown in the
//! estimate's per-component breakdown) and a `cd_override`.

use crate::error::{SdpsError, SdpsResult};
use crate::vehicle::{Fill, FinPlanform, NoseCone, NoseProfile, Shape, Vehicle};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Nose shapes (the families of OpenRocket and of [`NoseProfile`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum NoseShape {
    Conical,
    #[default]
    TangentOgive,
    Elliptical,
    /// Parabolic series, `shape_parameter` k in [0, 1] (default 1).
    Parabolic,
    /// Power series r = R (x/L)^n, `shape_parameter` n in (0, 1] (default 0.5).
    PowerSeries,
    /// Haack series, `shape_parameter` C in [0, 1/3] (default 0: von Karman).
    Haack,
}

/// The nose cone.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NoseGeometry {
    #[serde(default)]
    pub shape: NoseShape,
    #[serde(default)]
    pub shape_parameter: Option<f64>,
    pub length_m: f64,
    /// Base diameter, m.
    pub diameter_m: f64,
    /// Surface roughness height of the nose, m (default: the geometry's `roughness_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness_m: Option<f64>,
    /// The nose's drag coefficient on the reference area instead of its
    /// estimated friction and pressure drag (OpenRocket's override).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Name in the per-component breakdown (default "nose").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
}

/// A body section aft of the previous one: a cylinder of `diameter_m`, or a
/// conical transition from `diameter_m` (fore) to `aft_diameter_m`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodySection {
    pub length_m: f64,
    pub diameter_m: f64,
    #[serde(default)]
    pub aft_diameter_m: Option<f64>,
    /// Surface roughness height of this section, m (default: the geometry's `roughness_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness_m: Option<f64>,
    /// The section's drag coefficient on the reference area instead of its
    /// estimated friction, pressure and base drag.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Name in the per-component breakdown (default "body[i]").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
}

/// Fin cross-section (Niskanen 2009, §3.4.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FinProfile {
    /// Flat leading and trailing edges.
    #[default]
    Square,
    /// Rounded leading and trailing edges.
    Rounded,
    /// Rounded leading edge, tapered trailing edge.
    Airfoil,
}

/// The outline of a planar fin set in a geometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PlanformKind {
    /// root_chord_m, tip_chord_m, span_m, sweep_m (default 0).
    #[default]
    Trapezoidal,
    /// A half ellipse on the root chord: root_chord_m, span_m.
    Elliptical,
    /// The outline `points_m`: [x, y] pairs from the root leading edge [0, 0]
    /// to the root trailing edge [c_r, 0], y > 0 between.
    FreeForm,
}

/// A set of identical planar fins evenly spaced in roll.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FinSetGeometry {
    pub count: u32,
    /// The outline's kind (default: trapezoidal); it decides which of
    /// root_chord_m, tip_chord_m, span_m, sweep_m and points_m apply.
    #[serde(default, skip_serializing_if = "is_trapezoidal")]
    pub planform: PlanformKind,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub root_chord_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_chord_m: Option<f64>,
    /// Semi-span from the body surface to the tip, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_m: Option<f64>,
    /// Distance the tip leading edge lies aft of the root leading edge, m (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep_m: Option<f64>,
    /// Free-form outline: [x, y] points, m (x aft of the root leading edge, y
    /// outward from the body).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points_m: Option<Vec<[f64; 2]>>,
    pub thickness_m: f64,
    /// Root leading edge, m aft of the nose tip.
    pub position_m: f64,
    #[serde(default)]
    pub profile: FinProfile,
    /// Surface roughness height of the fins, m (default: the geometry's `roughness_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness_m: Option<f64>,
    /// Cant angle of each fin, deg (-15 to 15; positive: a positive roll
    /// moment about +x, nose forward).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cant_deg: Option<f64>,
    /// The set's drag coefficient on the reference area instead of its
    /// estimated friction and pressure drag.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Name in the per-component breakdown (default "fins[i]").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
}

fn is_trapezoidal(k: &PlanformKind) -> bool {
    *k == PlanformKind::Trapezoidal
}

impl FinSetGeometry {
    /// A trapezoidal set (the shape every geometry had before the planforms).
    #[allow(clippy::too_many_arguments)]
    pub fn trapezoidal(
        count: u32,
        root_chord_m: f64,
        tip_chord_m: f64,
        span_m: f64,
        sweep_m: f64,
        thickness_m: f64,
        position_m: f64,
        profile: FinProfile,
    ) -> Self {
        FinSetGeometry {
            count,
            planform: PlanformKind::Trapezoidal,
            root_chord_m: Some(root_chord_m),
            tip_chord_m: Some(tip_chord_m),
            span_m: Some(span_m),
            sweep_m: Some(sweep_m),
            points_m: None,
            thickness_m,
            position_m,
            profile,
            roughness_m: None,
            cant_deg: None,
            cd_override: None,
            name: None,
        }
    }

    /// A set of the given outline.
    pub fn with_planform(count: u32, planform: &FinPlanform, thickness_m: f64, position_m: f64) -> Self {
        let mut g = FinSetGeometry::trapezoidal(count, 0.0, 0.0, 0.0, 0.0, thickness_m, position_m, FinProfile::Square);
        (g.root_chord_m, g.tip_chord_m, g.span_m, g.sweep_m) = (None, None, None, None);
        match planform {
            FinPlanform::Trapezoidal {
                root_chord_m,
                tip_chord_m,
                span_m,
                sweep_m,
            } => {
                g.root_chord_m = Some(*root_chord_m);
                g.tip_chord_m = Some(*tip_chord_m);
                g.span_m = Some(*span_m);
                g.sweep_m = Some(*sweep_m);
            }
            FinPlanform::Elliptical { root_chord_m, span_m } => {
                g.planform = PlanformKind::Elliptical;
                g.root_chord_m = Some(*root_chord_m);
                g.span_m = Some(*span_m);
            }
            FinPlanform::FreeForm { points_m } => {
                g.planform = PlanformKind::FreeForm;
                g.points_m = Some(points_m.clone());
            }
        }
        g
    }

    /// The outline, with each key the planform needs present and no other;
    /// `key` is the set's key path.
    pub fn outline(&self, key: &str) -> SdpsResult<FinPlanform> {
        let need = |name: &str, v: Option<f64>| {
            v.ok_or_else(|| {
                SdpsError::Config(format!(
                    "{key}.{name}: missing: planform = \"{}\" needs it",
                    self.planform_name()
                ))
            })
        };
        let unused = |name: &str, given: bool| {
            if given {
                Err(SdpsError::Config(format!(
                    "{key}.{name}: not used by planform = \"{}\"",
                    self.planform_name()
                )))
            } else {
                Ok(())
            }
        };
        let p = match self.planform {
            PlanformKind::Trapezoidal => {
                unused("points_m", self.points_m.is_some())?;
                FinPlanform::Trapezoidal {
                    root_chord_m: need("root_chord_m", self.root_chord_m)?,
                    tip_chord_m: need("tip_chord_m", self.tip_chord_m)?,
                    span_m: need("span_m", self.span_m)?,
                    sweep_m: self.sweep_m.unwrap_or(0.0),
                }
            }
            PlanformKind::Elliptical => {
                unused("tip_chord_m", self.tip_chord_m.is_some())?;
                unused("sweep_m", self.sweep_m.is_some())?;
                unused("points_m", self.points_m.is_some())?;
                FinPlanform::Elliptical {
                    root_chord_m: need("root_chord_m", self.root_chord_m)?,
                    span_m: need("span_m", self.span_m)?,
                }
            }
            PlanformKind::FreeForm => {
                for (name, v) in [
                    ("root_chord_m", self.root_chord_m),
                    ("tip_chord_m", self.tip_chord_m),
                    ("span_m", self.span_m),
                    ("sweep_m", self.sweep_m),
                ] {
                    unused(name, v.is_some())?;
                }
                FinPlanform::FreeForm {
                    points_m: self.points_m.clone().ok_or_else(|| {
                        SdpsError::Config(format!("{key}.points_m: missing: planform = \"free_form\" needs it"))
                    })?,
                }
            }
        };
        p.validate(key)?;
        Ok(p)
    }

    fn planform_name(&self) -> &'static str {
        match self.planform {
            PlanformKind::Trapezoidal => "trapezoidal",
            PlanformKind::Elliptical => "elliptical",
            PlanformKind::FreeForm => "free_form",
        }
    }
}

/// A set of tube fins (OpenRocket's tube fin set): `count` tubes along the
/// body, touching it, evenly spaced in roll.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TubeFinSetGeometry {
    pub count: u32,
    pub length_m: f64,
    pub outer_diameter_m: f64,
    pub inner_diameter_m: f64,
    /// Fore end, m aft of the nose tip.
    pub position_m: f64,
    /// Surface roughness height, m (default: the geometry's `roughness_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness_m: Option<f64>,
    /// Cant angle of each tube, deg (-15 to 15).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cant_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Name in the per-component breakdown (default "tube_fins[i]").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
}

/// A launch lug: a tube on the body surface.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LaunchLugGeometry {
    pub length_m: f64,
    pub outer_diameter_m: f64,
    pub inner_diameter_m: f64,
    /// Fore end, m aft of the nose tip.
    pub position_m: f64,
    /// Surface roughness height (of the bore, for its pressure loss), m
    /// (default: the geometry's `roughness_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Name in the per-component breakdown (default "launch_lugs[i]").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
}

/// A rail button (OpenRocket's dimensions).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RailButtonGeometry {
    pub outer_diameter_m: f64,
    pub inner_diameter_m: f64,
    /// Total height above the body, m.
    pub height_m: f64,
    /// Standoff under the waist, m (default 0).
    #[serde(default)]
    pub base_height_m: f64,
    pub flange_height_m: f64,
    /// Station of the button's axis, m aft of the nose tip.
    pub position_m: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Name in the per-component breakdown (default "rail_buttons[i]").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
}

/// What a component's surface adds to the estimate: its own roughness, for
/// fins the cross-section of their edges and their cant, and a drag override.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ComponentSurface {
    pub roughness_m: Option<f64>,
    pub fin_profile: Option<FinProfile>,
    pub cant_deg: Option<f64>,
    pub cd_override: Option<f64>,
}

/// The outer geometry for the aerodynamics estimate.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AeroGeometry {
    pub nose: NoseGeometry,
    /// Sections aft of the nose, fore to aft, each starting where the previous ends.
    #[serde(default)]
    pub body: Vec<BodySection>,
    /// Planar fin sets (trapezoidal, elliptical or free-form).
    #[serde(default)]
    pub fins: Vec<FinSetGeometry>,
    /// Tube fin sets.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tube_fins: Vec<TubeFinSetGeometry>,
    /// Launch lugs (drag only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub launch_lugs: Vec<LaunchLugGeometry>,
    /// Rail buttons, one entry per button (drag only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rail_buttons: Vec<RailButtonGeometry>,
    /// Surface roughness height, m (default 60e-6, OpenRocket's "regular paint").
    #[serde(default = "default_roughness")]
    pub roughness_m: f64,
    /// Nozzle exit diameter, m: the plume fills that much of the base when the motor runs.
    #[serde(default)]
    pub nozzle_exit_diameter_m: f64,
}

fn default_roughness() -> f64 {
    60e-6
}

/// A segment of the outer profile: stations x0..x1 (m aft of the tip), radii r0..r1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub x0: f64,
    pub x1: f64,
    pub r0: f64,
    pub r1: f64,
    pub is_nose: bool,
    /// Surface roughness height, m (resolved: the section's own or the geometry's).
    pub roughness_m: f64,
}

impl NoseGeometry {
    /// The vehicle module's profile (radius and slope functions).
    pub fn profile(&self) -> NoseProfile {
        let p = self.shape_parameter;
        match self.shape {
            NoseShape::Conical => NoseProfile::Conical,
            NoseShape::TangentOgive => NoseProfile::TangentOgive,
            NoseShape::Elliptical => NoseProfile::Elliptical,
            NoseShape::Parabolic => NoseProfile::Parabolic { k: p.unwrap_or(1.0) },
            NoseShape::PowerSeries => NoseProfile::PowerSeries { n: p.unwrap_or(0.5) },
            NoseShape::Haack => NoseProfile::Haack { c: p.unwrap_or(0.0) },
        }
    }

    /// The nose as a body of revolution (the fill is irrelevant here).
    pub fn cone(&self) -> NoseCone {
        NoseCone::solid(self.profile(), self.length_m, self.diameter_m / 2.0, Fill::density(1.0))
    }
}

fn check_positive(key: &str, v: f64) -> SdpsResult<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SdpsError::invalid(key, v, "a finite number > 0"))
    }
}

fn check_non_negative(key: &str, v: f64) -> SdpsResult<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(SdpsError::invalid(key, v, "a finite number >= 0"))
    }
}

fn check_cd_override(key: &str, v: f64) -> SdpsResult<()> {
    crate::error::require_in_range(key, v, 0.0, 100.0, "").map(|_| ())
}

fn check_cant(key: &str, cant_deg: Option<f64>) -> SdpsResult<()> {
    match cant_deg {
        Some(d) => crate::error::require_in_range(&format!("{key}.cant_deg"), d, -15.0, 15.0, "deg").map(|_| ()),
        None => Ok(()),
    }
}

/// An inner diameter from 0 to below the outer one.
fn check_inner(key: &str, inner: f64, outer: f64) -> SdpsResult<()> {
    if inner.is_finite() && inner >= 0.0 && inner < outer {
        Ok(())
    } else {
        Err(SdpsError::invalid(
            format!("{key}.inner_diameter_m"),
            inner,
            format!("a diameter >= 0 and < outer_diameter_m ({outer} m)"),
        ))
    }
}

/// A piece's optional surface keys: `{k}.roughness_m` (>= 0) and `{k}.cd_override`.
fn check_surface(k: &str, roughness_m: Option<f64>, cd_override: Option<f64>) -> SdpsResult<()> {
    if let Some(r) = roughness_m {
        check_non_negative(&format!("{k}.roughness_m"), r)?;
    }
    if let Some(cd) = cd_override {
        check_cd_override(&format!("{k}.cd_override"), cd)?;
    }
    Ok(())
}

impl AeroGeometry {
    /// Checks every dimension; `prefix` is the key path of the section.
    pub fn validate(&self, prefix: &str) -> SdpsResult<()> {
        let n = &self.nose;
        check_positive(&format!("{prefix}.nose.length_m"), n.length_m)?;
        check_positive(&format!("{prefix}.nose.diameter_m"), n.diameter_m)?;
        check_surface(&format!("{prefix}.nose"), n.roughness_m, n.cd_override)?;
        n.cone().validate(&format!("{prefix}.nose"))?;
        for (i, s) in self.body.iter().enumerate() {
            let k = format!("{prefix}.body[{i}]");
            check_positive(&format!("{k}.length_m"), s.length_m)?;
            check_positive(&format!("{k}.diameter_m"), s.diameter_m)?;
            if let Some(d) = s.aft_diameter_m {
                check_non_negative(&format!("{k}.aft_diameter_m"), d)?;
            }
            check_surface(&k, s.roughness_m, s.cd_override)?;
        }
        let length = self.length_m();
        let station = |key: String, x: f64| {
            if x.is_finite() && x >= 0.0 && x < length {
                Ok(())
            } else {
                Err(SdpsError::invalid(
                    key,
                    x,
                    format!("a station on the body (0 to {length} m)"),
                ))
            }
        };
        for (i, f) in self.fins.iter().enumerate() {
            let k = format!("{prefix}.fins[{i}]");
            if f.count == 0 {
                return Err(SdpsError::invalid(format!("{k}.count"), 0, "at least 1 fin"));
            }
            f.outline(&k)?;
            check_positive(&format!("{k}.thickness_m"), f.thickness_m)?;
            check_surface(&k, f.roughness_m, f.cd_override)?;
            check_cant(&k, f.cant_deg)?;
            station(format!("{k}.position_m"), f.position_m)?;
        }
        for (i, t) in self.tube_fins.iter().enumerate() {
            let k = format!("{prefix}.tube_fins[{i}]");
            if t.count == 0 {
                return Err(SdpsError::invalid(format!("{k}.count"), 0, "at least 1 tube"));
            }
            check_positive(&format!("{k}.length_m"), t.length_m)?;
            check_positive(&format!("{k}.outer_diameter_m"), t.outer_diameter_m)?;
            check_inner(&k, t.inner_diameter_m, t.outer_diameter_m)?;
            check_surface(&k, t.roughness_m, t.cd_override)?;
            check_cant(&k, t.cant_deg)?;
            station(format!("{k}.position_m"), t.position_m)?;
        }
        for (i, l) in self.launch_lugs.iter().enumerate() {
            let k = format!("{prefix}.launch_lugs[{i}]");
            check_positive(&format!("{k}.length_m"), l.length_m)?;
            check_positive(&format!("{k}.outer_diameter_m"), l.outer_diameter_m)?;
            check_inner(&k, l.inner_diameter_m, l.outer_diameter_m)?;
            check_surface(&k, l.roughness_m, l.cd_override)?;
            station(format!("{k}.position_m"), l.position_m)?;
        }
        for (i, b) in self.rail_buttons.iter().enumerate() {
            let k = format!("{prefix}.rail_buttons[{i}]");
            crate::vehicle::RailButton {
                outer_diameter_m: b.outer_diameter_m,
                inner_diameter_m: b.inner_diameter_m,
                height_m: b.height_m,
                base_height_m: b.base_height_m,
                flange_height_m: b.flange_height_m,
                body_radius_m: 0.0,
                direction_rad: 0.0,
                fill: Fill::density(1.0),
            }
            .validate(&k)?;
            check_surface(&k, None, b.cd_override)?;
            station(format!("{k}.position_m"), b.position_m)?;
        }
        check_non_negative(&format!("{prefix}.roughness_m"), self.roughness_m)?;
        check_non_negative(&format!("{prefix}.nozzle_exit_diameter_m"), self.nozzle_exit_diameter_m)?;
        Ok(())
    }

    /// The outer profile, nose first.
    pub fn segments(&self) -> Vec<Segment> {
        let r = self.nose.diameter_m / 2.0;
        let mut out = vec![Segment {
            x0: 0.0,
            x1: self.nose.length_m,
            r0: 0.0,
            r1: r,
            is_nose: true,
            roughness_m: self.nose.roughness_m.unwrap_or(self.roughness_m),
        }];
        let mut x = self.nose.length_m;
        for s in &self.body {
            let r0 = s.diameter_m / 2.0;
            let r1 = s.aft_diameter_m.unwrap_or(s.diameter_m) / 2.0;
            out.push(Segment {
                x0: x,
                x1: x + s.length_m,
                r0,
                r1,
                is_nose: false,
                roughness_m: s.roughness_m.unwrap_or(self.roughness_m),
            });
            x += s.length_m;
        }
        out
    }

    /// Overall length of the body, m.
    pub fn length_m(&self) -> f64 {
        self.nose.length_m + self.body.iter().map(|s| s.length_m).sum::<f64>()
    }

    /// Largest body diameter, m.
    pub fn max_diameter_m(&self) -> f64 {
        self.segments().iter().map(|s| 2.0 * s.r0.max(s.r1)).fold(0.0, f64::max)
    }

    /// Outer radius at a station (the aft radius of the last section beyond the end), m.
    pub fn radius_at_m(&self, x: f64) -> f64 {
        let cone = self.nose.cone();
        for s in self.segments() {
            if x <= s.x1 {
                if s.is_nose {
                    if s.x1 <= 0.0 {
                        return s.r1; // a pod's zero-length nose (none)
                    }
                    return cone.radius_m(x.max(0.0));
                }
                let f = ((x - s.x0) / (s.x1 - s.x0)).clamp(0.0, 1.0);
                return s.r0 + f * (s.r1 - s.r0);
            }
        }
        self.segments().last().map(|s| s.r1).unwrap_or(0.0)
    }

    /// Builds the geometry from a component list: the outer profile is the
    /// largest radius of the nose cones, tubes and frusta at each station
    /// (inner parts such as motor tubes and tanks lie inside it); fin sets,
    /// tube fins, launch lugs and rail buttons become those pieces at their
    /// stations. `surface` gives a component's own roughness, fin
    /// cross-section and cant, and drag override by its name (None: `roughness_m`,
    /// square edges, no cant, the estimate); each section of the outer
    /// profile takes the name, roughness and override of the component that
    /// forms it.
    pub fn from_vehicle(
        vehicle: &Vehicle,
        roughness_m: f64,
        nozzle_exit_diameter_m: f64,
        surface: &dyn Fn(&str) -> ComponentSurface,
    ) -> SdpsResult<Self> {
        Self::from_components(vehicle, roughness_m, nozzle_exit_diameter_m, surface, true)
    }

    /// [`AeroGeometry::from_vehicle`]; without `nose_required`, a vehicle
    /// without a nose cone at station 0 (a pod that starts with a tube, or a
    /// pod of fins on a phantom body) takes a zero-length, zero-radius nose,
    /// which the estimate leaves out (its first section then has a blunt face).
    pub(crate) fn from_components(
        vehicle: &Vehicle,
        roughness_m: f64,
        nozzle_exit_diameter_m: f64,
        surface: &dyn Fn(&str) -> ComponentSurface,
        nose_required: bool,
    ) -> SdpsResult<Self> {
        let mut nose = None;
        let mut pieces: Vec<Piece> = Vec::new();
        let mut fins = Vec::new();
        let mut tube_fins = Vec::new();
        let mut launch_lugs = Vec::new();
        let mut rail_buttons = Vec::new();
        for c in &vehicle.components {
            let x = c.position_m;
            let sf = surface(&c.name);
            let name = Some(c.name.clone());
            match &c.shape {
                Shape::NoseCone(n) if x.abs() < 1e-9 => {
                    nose = Some(NoseGeometry {
                        shape: match n.profile {
                            NoseProfile::Conical => NoseShape::Conical,
                            NoseProfile::TangentOgive => NoseShape::TangentOgive,
                            NoseProfile::Elliptical => NoseShape::Elliptical,
                            NoseProfile::Parabolic { .. } => NoseShape::Parabolic,
                            NoseProfile::PowerSeries { .. } => NoseShape::PowerSeries,
                            NoseProfile::Haack { .. } => NoseShape::Haack,
                        },
                        shape_parameter: match n.profile {
                            NoseProfile::Parabolic { k } => Some(k),
                            NoseProfile::PowerSeries { n } => Some(n),
                            NoseProfile::Haack { c } => Some(c),
                            _ => None,
                        },
                        length_m: n.length_m,
                        diameter_m: 2.0 * n.base_radius_m,
                        roughness_m: sf.roughness_m,
                        cd_override: sf.cd_override,
                        name,
                    });
                }
                Shape::Cylinder(t) => pieces.push(Piece {
                    x0: x,
                    x1: x + t.length_m,
                    r0: t.outer_radius_m,
                    r1: t.outer_radius_m,
                    roughness_m: sf.roughness_m,
                    cd_override: sf.cd_override,
                    name: c.name.clone(),
                }),
                Shape::Frustum(f) => pieces.push(Piece {
                    x0: x,
                    x1: x + f.length_m,
                    r0: f.fore_radius_m,
                    r1: f.aft_radius_m,
                    roughness_m: sf.roughness_m,
                    cd_override: sf.cd_override,
                    name: c.name.clone(),
                }),
                Shape::FinSet(f) => {
                    let fin = &f.fin;
                    let mut g = FinSetGeometry::trapezoidal(
                        f.count,
                        fin.root_chord_m,
                        fin.tip_chord_m,
                        fin.span_m,
                        fin.sweep_m,
                        fin.thickness_m,
                        x,
                        sf.fin_profile.unwrap_or_default(),
                    );
                    (g.roughness_m, g.cant_deg, g.cd_override, g.name) =
                        (sf.roughness_m, sf.cant_deg, sf.cd_override, name);
                    fins.push(g);
                }
                Shape::PlanarFins(f) => {
                    let mut g = FinSetGeometry::with_planform(f.count, &f.planform, f.thickness_m, x);
                    g.profile = sf.fin_profile.unwrap_or_default();
                    (g.roughness_m, g.cant_deg, g.cd_override, g.name) =
                        (sf.roughness_m, sf.cant_deg, sf.cd_override, name);
                    fins.push(g);
                }
                Shape::TubeFins(t) => tube_fins.push(TubeFinSetGeometry {
                    count: t.count,
                    length_m: t.length_m,
                    outer_diameter_m: 2.0 * t.outer_radius_m,
                    inner_diameter_m: 2.0 * t.inner_radius_m,
                    position_m: x,
                    roughness_m: sf.roughness_m,
                    cant_deg: sf.cant_deg,
                    cd_override: sf.cd_override,
                    name,
                }),
                Shape::LaunchLug(l) => launch_lugs.push(LaunchLugGeometry {
                    length_m: l.length_m,
                    outer_diameter_m: 2.0 * l.outer_radius_m,
                    inner_diameter_m: 2.0 * l.inner_radius_m,
                    position_m: x,
                    roughness_m: sf.roughness_m,
                    cd_override: sf.cd_override,
                    name,
                }),
                Shape::RailButton(b) => rail_buttons.push(RailButtonGeometry {
                    outer_diameter_m: b.outer_diameter_m,
                    inner_diameter_m: b.inner_diameter_m,
                    height_m: b.height_m,
                    base_height_m: b.base_height_m,
                    flange_height_m: b.flange_height_m,
                    position_m: x,
                    cd_override: sf.cd_override,
                    name,
                }),
                _ => {}
            }
        }
        let nose = match nose {
            Some(n) => n,
            None if !nose_required => NoseGeometry {
                shape: NoseShape::Conical,
                shape_parameter: None,
                length_m: 0.0,
                diameter_m: 0.0,
                roughness_m: None,
                cd_override: None,
                name: None,
            },
            None => {
                return Err(SdpsError::Config(
                    "vehicle.components: no nose cone at position_m = 0 for the aerodynamics estimate".into(),
                ))
            }
        };
        let (is_outer, body_end) = outer_chain(nose.length_m, nose.diameter_m / 2.0, &pieces);
        let pieces: Vec<Piece> = pieces
            .into_iter()
            .zip(is_outer)
            .filter(|(_, o)| *o)
            .map(|(p, _)| p)
            .collect();
        // Breakpoints of the outer profile aft of the nose.
        let mut xs: Vec<f64> = pieces
            .iter()
            .flat_map(|p| [p.x0, p.x1])
            .map(|x| x.min(body_end))
            .filter(|x| *x > nose.length_m)
            .collect();
        xs.push(nose.length_m);
        xs.sort_by(f64::total_cmp);
        xs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        // The outermost piece at a station and its radius there.
        let outermost = |x: f64| {
            pieces
                .iter()
                .filter(|p| x >= p.x0 - 1e-9 && x <= p.x1 + 1e-9)
                .map(|p| (p.radius_at(x), p))
                .fold(
                    (0.0, None),
                    |best: (f64, Option<&Piece>), c| {
                        if c.0 > best.0 {
                            (c.0, Some(c.1))
                        } else {
                            best
                        }
                    },
                )
        };
        let mut body = Vec::new();
        for w in xs.windows(2) {
            let (a, b) = (w[0], w[1]);
            let eps = 1e-7 * (b - a);
            let (r0, r1) = (outermost(a + eps).0, outermost(b - eps).0);
            if r0 <= 0.0 && r1 <= 0.0 {
                break; // the outer body ends here
            }
            let owner = outermost(0.5 * (a + b)).1;
            body.push(BodySection {
                length_m: b - a,
                diameter_m: 2.0 * r0,
                aft_diameter_m: ((r1 - r0).abs() > 1e-9).then_some(2.0 * r1),
                roughness_m: owner.and_then(|p| p.roughness_m),
                cd_override: owner.and_then(|p| p.cd_override),
                name: owner.map(|p| p.name.clone()),
            });
        }
        // Merge consecutive equal cylinders of the same component.
        let mut merged: Vec<BodySection> = Vec::new();
        for s in body {
            match merged.last_mut() {
                Some(p)
                    if p.aft_diameter_m.is_none()
                        && s.aft_diameter_m.is_none()
                        && p.diameter_m == s.diameter_m
                        && p.roughness_m == s.roughness_m
                        && p.name == s.name =>
                {
                    p.length_m += s.length_m
                }
                _ => merged.push(s),
            }
        }
        Ok(AeroGeometry {
            nose,
            body: merged,
            fins,
            tube_fins,
            launch_lugs,
            rail_buttons,
            roughness_m,
            nozzle_exit_diameter_m,
        })
    }
}

/// A nose-aft piece of the outer profile: stations, radii, its component's
/// surface roughness, drag override and name.
struct Piece {
    x0: f64,
    x1: f64,
    r0: f64,
    r1: f64,
    roughness_m: Option<f64>,
    cd_override: Option<f64>,
    name: String,
}

/// The pieces that form the outer body: the chain aft of the nose, each piece
/// starting at the chain's aft end (a stacked body tube, a transition) or
/// reaching across it flush with the outside (a tube over a joint). Parts
/// inside the body are never part of it, even where they stand out of its aft
/// end or out of a flared transition's narrow fore end (a motor tube or motor
/// case, as OpenRocket's designs have): OpenRocket's outer shape is its external
/// components only, and the base drag acts on the aft end of the last of them.
/// Returns the flags of the chain's pieces and the station where it ends.
fn outer_chain(nose_length_m: f64, nose_radius_m: f64, pieces: &[Piece]) -> (Vec<bool>, f64) {
    const TOL: f64 = 1e-9;
    let mut outer = vec![false; pieces.len()];
    let (mut end, mut r_end) = (nose_length_m, nose_radius_m);
    loop {
        let mut next = f64::NAN;
        for (i, p) in pieces.iter().enumerate() {
            let continues = p.x1 > end + TOL
                && p.x0 <= end + TOL
                && ((p.x0 - end).abs() <= TOL || p.radius_at(end) >= r_end * (1.0 - 1e-6));
            if continues {
                outer[i] = true;
                next = next.max(p.x1);
            }
        }
        if next.is_nan() {
            return (outer, end);
        }
        end = next;
        let just_fore = end - 1e-7 * (end - nose_length_m);
        r_end = pieces
            .iter()
            .zip(&outer)
            .filter(|(p, &o)| o && just_fore >= p.x0 - TOL && just_fore <= p.x1 + TOL)
            .map(|(p, _)| p.radius_at(just_fore))
            .fold(0.0, f64::max);
    }
}

impl Piece {
    fn radius_at(&self, x: f64) -> f64 {
        self.r0 + (self.r1 - self.r0) * ((x - self.x0) / (self.x1 - self.x0)).clamp(0.0, 1.0)
    }
}
