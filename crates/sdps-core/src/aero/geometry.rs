//! The vehicle's outer geometry as the aerodynamics estimator sees it: a nose,
//! body sections aft of it (cylinders, or conical transitions), fin sets, the
//! surface roughness and the nozzle exit. This is the `[aerodynamics.geometry]`
//! section of a case, and can be built from a component list
//! ([`AeroGeometry::from_vehicle`]).

use crate::error::{SdpsError, SdpsResult};
use crate::vehicle::{Fill, NoseCone, NoseProfile, Shape, Vehicle};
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
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, JsonSchema)]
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
}

/// A body section aft of the previous one: a cylinder of `diameter_m`, or a
/// conical transition from `diameter_m` (fore) to `aft_diameter_m`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodySection {
    pub length_m: f64,
    pub diameter_m: f64,
    #[serde(default)]
    pub aft_diameter_m: Option<f64>,
    /// Surface roughness height of this section, m (default: the geometry's `roughness_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness_m: Option<f64>,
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

/// A set of identical trapezoidal fins evenly spaced in roll.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FinSetGeometry {
    pub count: u32,
    pub root_chord_m: f64,
    pub tip_chord_m: f64,
    /// Semi-span from the body surface to the tip, m.
    pub span_m: f64,
    /// Distance the tip leading edge lies aft of the root leading edge, m.
    #[serde(default)]
    pub sweep_m: f64,
    pub thickness_m: f64,
    /// Root leading edge, m aft of the nose tip.
    pub position_m: f64,
    #[serde(default)]
    pub profile: FinProfile,
    /// Surface roughness height of the fins, m (default: the geometry's `roughness_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness_m: Option<f64>,
}

/// What a component's surface adds to the estimate: its own roughness and,
/// for fins, the cross-section of their edges.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ComponentSurface {
    pub roughness_m: Option<f64>,
    pub fin_profile: Option<FinProfile>,
}

/// The outer geometry for the aerodynamics estimate.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AeroGeometry {
    pub nose: NoseGeometry,
    /// Sections aft of the nose, fore to aft, each starting where the previous ends.
    #[serde(default)]
    pub body: Vec<BodySection>,
    #[serde(default)]
    pub fins: Vec<FinSetGeometry>,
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

impl AeroGeometry {
    /// Checks every dimension; `prefix` is the key path of the section.
    pub fn validate(&self, prefix: &str) -> SdpsResult<()> {
        let n = &self.nose;
        check_positive(&format!("{prefix}.nose.length_m"), n.length_m)?;
        check_positive(&format!("{prefix}.nose.diameter_m"), n.diameter_m)?;
        if let Some(k) = n.roughness_m {
            check_non_negative(&format!("{prefix}.nose.roughness_m"), k)?;
        }
        n.cone().validate(&format!("{prefix}.nose"))?;
        for (i, s) in self.body.iter().enumerate() {
            let k = format!("{prefix}.body[{i}]");
            check_positive(&format!("{k}.length_m"), s.length_m)?;
            check_positive(&format!("{k}.diameter_m"), s.diameter_m)?;
            if let Some(d) = s.aft_diameter_m {
                check_non_negative(&format!("{k}.aft_diameter_m"), d)?;
            }
            if let Some(r) = s.roughness_m {
                check_non_negative(&format!("{k}.roughness_m"), r)?;
            }
        }
        let length = self.length_m();
        for (i, f) in self.fins.iter().enumerate() {
            let k = format!("{prefix}.fins[{i}]");
            if f.count == 0 {
                return Err(SdpsError::invalid(format!("{k}.count"), 0, "at least 1 fin"));
            }
            check_positive(&format!("{k}.root_chord_m"), f.root_chord_m)?;
            check_non_negative(&format!("{k}.tip_chord_m"), f.tip_chord_m)?;
            check_positive(&format!("{k}.span_m"), f.span_m)?;
            check_positive(&format!("{k}.thickness_m"), f.thickness_m)?;
            if let Some(r) = f.roughness_m {
                check_non_negative(&format!("{k}.roughness_m"), r)?;
            }
            if !f.sweep_m.is_finite() {
                return Err(SdpsError::invalid(format!("{k}.sweep_m"), f.sweep_m, "a finite number"));
            }
            if !(f.position_m.is_finite() && f.position_m >= 0.0 && f.position_m < length) {
                return Err(SdpsError::invalid(
                    format!("{k}.position_m"),
                    f.position_m,
                    format!("a station on the body (0 to {length} m)"),
                ));
            }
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
    /// (inner parts such as motor tubes and tanks lie inside it); fin sets
    /// become fin sets at their stations. `surface` gives a component's own
    /// roughness and fin cross-section by its name (None: `roughness_m` and
    /// square edges); each section of the outer profile takes the roughness of
    /// the component that forms it.
    pub fn from_vehicle(
        vehicle: &Vehicle,
        roughness_m: f64,
        nozzle_exit_diameter_m: f64,
        surface: &dyn Fn(&str) -> ComponentSurface,
    ) -> SdpsResult<Self> {
        let mut nose = None;
        // (fore station, aft station, fore radius, aft radius, roughness).
        let mut pieces: Vec<(f64, f64, f64, f64, Option<f64>)> = Vec::new();
        let mut fins = Vec::new();
        for c in &vehicle.components {
            let x = c.position_m;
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
                        roughness_m: surface(&c.name).roughness_m,
                    });
                }
                Shape::Cylinder(t) => pieces.push((
                    x,
                    x + t.length_m,
                    t.outer_radius_m,
                    t.outer_radius_m,
                    surface(&c.name).roughness_m,
                )),
                Shape::Frustum(f) => pieces.push((
                    x,
                    x + f.length_m,
                    f.fore_radius_m,
                    f.aft_radius_m,
                    surface(&c.name).roughness_m,
                )),
                Shape::FinSet(f) => fins.push(FinSetGeometry {
                    count: f.count,
                    root_chord_m: f.fin.root_chord_m,
                    tip_chord_m: f.fin.tip_chord_m,
                    span_m: f.fin.span_m,
                    sweep_m: f.fin.sweep_m,
                    thickness_m: f.fin.thickness_m,
                    position_m: x,
                    profile: surface(&c.name).fin_profile.unwrap_or_default(),
                    roughness_m: surface(&c.name).roughness_m,
                }),
                _ => {}
            }
        }
        let nose = nose.ok_or_else(|| {
            SdpsError::Config("vehicle.components: no nose cone at position_m = 0 for the aerodynamics estimate".into())
        })?;
        // Breakpoints of the outer profile aft of the nose.
        let mut xs: Vec<f64> = pieces
            .iter()
            .flat_map(|p| [p.0, p.1])
            .filter(|x| *x > nose.length_m)
            .collect();
        xs.push(nose.length_m);
        xs.sort_by(f64::total_cmp);
        xs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let radius = |x: f64| {
            pieces
                .iter()
                .filter(|p| x >= p.0 - 1e-9 && x <= p.1 + 1e-9)
                .map(|p| p.2 + (p.3 - p.2) * ((x - p.0) / (p.1 - p.0)).clamp(0.0, 1.0))
                .fold(0.0, f64::max)
        };
        // The roughness of the outermost piece at a station.
        let roughness_at = |x: f64| {
            pieces
                .iter()
                .filter(|p| x >= p.0 - 1e-9 && x <= p.1 + 1e-9)
                .map(|p| (p.2 + (p.3 - p.2) * ((x - p.0) / (p.1 - p.0)).clamp(0.0, 1.0), p.4))
                .fold((0.0, None), |best, c| if c.0 > best.0 { c } else { best })
                .1
        };
        let mut body = Vec::new();
        for w in xs.windows(2) {
            let (a, b) = (w[0], w[1]);
            let eps = 1e-7 * (b - a);
            let (r0, r1) = (radius(a + eps), radius(b - eps));
            if r0 <= 0.0 && r1 <= 0.0 {
                break; // the outer body ends here
            }
            body.push(BodySection {
                length_m: b - a,
                diameter_m: 2.0 * r0,
                aft_diameter_m: ((r1 - r0).abs() > 1e-9).then_some(2.0 * r1),
                roughness_m: roughness_at(0.5 * (a + b)),
            });
        }
        // Merge consecutive equal cylinders.
        let mut merged: Vec<BodySection> = Vec::new();
        for s in body {
            match merged.last_mut() {
                Some(p)
                    if p.aft_diameter_m.is_none()
                        && s.aft_diameter_m.is_none()
                        && p.diameter_m == s.diameter_m
                        && p.roughness_m == s.roughness_m =>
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
            roughness_m,
            nozzle_exit_diameter_m,
        })
    }
}
