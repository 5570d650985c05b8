//! Empirical aerodynamics from the geometry: the component build-up of
//! Barrowman (1967) as extended in the OpenRocket technical documentation
//! (S. Niskanen, *Development of an Open Source model rocket simulation
//! software*, M.Sc. thesis, Helsinki University of Technology, 2009; "N09"
//! below, equation numbers of its ch. 3), with a stated model for high
//! angles of attack. Every formula names its source; docs/models/aerodynamics.md
//! collects them. The fin sets are in [`super::fins`], the launch guides in
//! [`super::protuberances`], the shared drag laws in [`super::laws`].
//!
//! Output: a table on (Mach, total alpha 0..180 deg, motor state) with
//! `ca` (power off / on), `cn`, `cp_station_m`, and the damping derivatives
//! `clp`, `cmq`, `cnr`, in the sdps format; and per Mach number the drag by
//! source, the roll forcing and each component's share ([`MachPoint`]).

use super::estimate_nose::NosePressureDrag;
use super::fins::{PlanarFins, TubeFins};
use super::geometry::{AeroGeometry, Segment};
use super::grid::{ALPHA, MACH, THRUST};
pub use super::laws::{base_drag, skin_friction, stagnation_drag};
use super::laws::{forebody_pressure_drag, simpson, MIN_FRICTION_MACH};
use super::pods::PodGeometry;
use super::protuberances::{Button, Lug};
use super::table::{AeroTable, Coef, Rows};
use crate::env::StandardAtmosphere;
use crate::error::{SdpsError, SdpsResult};
use std::f64::consts::PI;
use std::path::Path;

/// Galejs' body-lift constant K (N09 eq. 3.26; Hoerner, *Fluid-Dynamic Lift*, p. 3-11).
const BODY_LIFT_K: f64 = 1.1;

/// Where the estimate is tabulated.
#[derive(Debug, Clone, PartialEq)]
pub struct EstimateGrid {
    pub mach: Vec<f64>,
    /// Total angle of attack nodes, deg (0..180).
    pub alpha_deg: Vec<f64>,
    /// Altitude whose air sets the Reynolds number (via the speed of sound and viscosity), m.
    pub altitude_m: f64,
}

impl Default for EstimateGrid {
    fn default() -> Self {
        EstimateGrid {
            mach: vec![
                0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.3, 1.4, 1.5, 1.75,
                2.0, 2.5, 3.0, 3.5, 4.0, 5.0,
            ],
            alpha_deg: vec![
                0.0, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0, 75.0, 90.0, 105.0,
                120.0, 135.0, 150.0, 165.0, 180.0,
            ],
            altitude_m: 0.0,
        }
    }
}

/// The references of the coefficients and the CG the damping is taken about.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    pub area_m2: f64,
    pub diameter_m: f64,
    /// Station of the CG for Cmq and Cnr, m aft of the tip.
    pub cg_station_m: f64,
}

/// Zero-alpha drag by source, on the reference area. A component with a
/// `cd_override` adds nothing to the estimated terms; its value is `overridden`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DragBreakdown {
    pub friction: f64,
    pub nose_pressure: f64,
    pub transition_pressure: f64,
    /// Fin leading and trailing edges, and tube fins' pressure drag.
    pub fin_pressure: f64,
    /// Launch lugs and rail buttons.
    pub protuberance: f64,
    /// The sum of the components' `cd_override` values.
    pub overridden: f64,
    pub base_power_off: f64,
    pub base_power_on: f64,
}

impl DragBreakdown {
    pub fn power_off(&self) -> f64 {
        self.friction
            + self.nose_pressure
            + self.transition_pressure
            + self.fin_pressure
            + self.protuberance
            + self.overridden
            + self.base_power_off
    }
    pub fn power_on(&self) -> f64 {
        self.power_off() - self.base_power_off + self.base_power_on
    }
}

/// One component's share of the estimate at a Mach number.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentShare {
    /// The case component's name (`[[vehicle.components]]`), or the piece's
    /// `name` in `[aerodynamics.geometry]` (default "nose", "body[i]",
    /// "fins[i]", "tube_fins[i]", "launch_lugs[i]", "rail_buttons[i]").
    pub name: String,
    /// Its zero-alpha drag, power off, on the reference area: its skin
    /// friction (body surfaces with the fineness correction), pressure and
    /// base drag, or its `cd_override`.
    pub cd_power_off: f64,
    /// Its normal-force slope, per rad (fins with their body interference;
    /// zero for cylinders, lugs and buttons).
    pub cn_alpha_per_rad: f64,
}

/// The estimate at one Mach number (zero incidence).
#[derive(Debug, Clone, PartialEq)]
pub struct MachPoint {
    pub mach: f64,
    pub drag: DragBreakdown,
    pub cn_alpha_per_rad: f64,
    pub cp_station_m: f64,
    /// Planar and tube fins, with body interference.
    pub cn_alpha_fins_per_rad: f64,
    /// Roll damping per unit p d / 2V, on the reference area and diameter.
    pub clp: f64,
    /// Pitch damping about `Reference::cg_station_m`, per unit q d / 2V.
    pub cmq: f64,
    /// Normal force from the pitch rate about the same point, per unit q d / 2V
    /// (positive with the lifting surfaces aft; docs/models/aero-rates.md): with
    /// `cmq` and `cn_alpha_per_rad` it moves the damping to any CG exactly.
    pub cn_q: f64,
    /// Roll-moment coefficient at zero roll rate from the fins' cant, on the
    /// reference area and diameter like `clp` (N09 eq. 3.66). Positive
    /// `cant_deg` gives a positive roll moment about +x body (nose forward);
    /// with `clp` the steady roll rate is p = -2 V cl_forcing / (clp d).
    pub cl_forcing: f64,
    /// Each component's share of `drag.power_off()` and `cn_alpha_per_rad`,
    /// in the geometry's order (nose, body, fins, tube fins, lugs, buttons);
    /// the shares sum to the totals: what `sdps aero` is to print for each component.
    pub components: Vec<ComponentShare>,
}

/// A table and its per-Mach summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    pub table: AeroTable,
    pub points: Vec<MachPoint>,
}

/// A body component with a potential-flow normal force (nose, transition).
#[derive(Debug, Clone, Copy)]
struct BodyLift {
    owner: usize,
    cn_alpha: f64,
    x_cp: f64,
}

/// A component of the estimate: its name and drag override.
#[derive(Debug, Clone)]
struct Owner {
    name: String,
    cd_override: Option<f64>,
}

/// The geometry prepared once for all flow conditions.
struct Prepared {
    segments: Vec<Segment>,
    /// The owner of each segment.
    segment_owner: Vec<usize>,
    owners: Vec<Owner>,
    length: f64,
    /// Length over diameter of the drag-computed body (see `Prepared::new`).
    fineness: f64,
    lifts: Vec<BodyLift>,
    /// Body planform area and its centroid (body-lift term).
    plan_area: f64,
    plan_x: f64,
    fins: Vec<PlanarFins>,
    tube_fins: Vec<TubeFins>,
    lugs: Vec<Lug>,
    buttons: Vec<Button>,
    /// The wetted area of each segment, m^2.
    wet: Vec<f64>,
    nose_base_area: f64,
    /// The nose's pressure drag law (N09 §3.4.3, App. B); none for a pod without a nose.
    nose_pressure: Option<NosePressureDrag>,
    base_area: f64,
    exit_area: f64,
    /// The geometry's default roughness height, m.
    roughness: f64,
    /// The pod sets (none inside a pod).
    pods: Vec<PreparedPod>,
}

/// Drag accounts per component: each estimated term goes to its source's
/// total and its component's share, unless the component is overridden.
struct DragAccount<'a> {
    owners: &'a [Owner],
    breakdown: DragBreakdown,
    shares: Vec<f64>,
}

impl DragAccount<'_> {
    fn add(&mut self, owner: usize, term: fn(&mut DragBreakdown) -> &mut f64, value: f64) {
        if self.owners[owner].cd_override.is_none() {
            *term(&mut self.breakdown) += value;
            self.shares[owner] += value;
        }
    }
}

impl Prepared {
    /// The body with its pod sets. Each pod's friction takes the whole
    /// vehicle's length (Reynolds number) and body fineness ratio; the
    /// fineness spans the body pieces of the body and of the pods, as
    /// OpenRocket's calculateFrictionCD takes the extent and largest radius of
    /// every body component, pods included.
    fn with_pods(g: &AeroGeometry, pods: &[PodGeometry], r: &Reference) -> Self {
        let mut main = Prepared::new(g, r);
        if pods.is_empty() {
            return main;
        }
        let kept = |p: &Prepared, shift: f64| -> Vec<(f64, f64, f64)> {
            p.segments
                .iter()
                .zip(&p.segment_owner)
                .filter(|(s, o)| p.owners[**o].cd_override.is_none() && s.x1 > s.x0)
                .map(|(s, _)| (s.x0 + shift, s.x1 + shift, s.r0.max(s.r1)))
                .collect()
        };
        let mut pieces = kept(&main, 0.0);
        let prepared: Vec<PreparedPod> = pods
            .iter()
            .map(|pod| PreparedPod {
                count: pod.count as f64,
                shift_m: pod.position_m,
                has_nose: pod.geometry.nose.length_m > 0.0 && pod.geometry.nose.diameter_m > 0.0,
                p: Prepared::new(&pod.geometry, r),
            })
            .collect();
        for pod in &prepared {
            pieces.extend(kept(&pod.p, pod.shift_m));
        }
        if !pieces.is_empty() {
            let x0 = pieces.iter().map(|p| p.0).fold(f64::MAX, f64::min);
            let x1 = pieces.iter().map(|p| p.1).fold(f64::MIN, f64::max);
            let r_max = pieces.iter().map(|p| p.2).fold(0.0, f64::max);
            main.fineness = (x1 - x0) / (2.0 * r_max);
        }
        main.pods = prepared
            .into_iter()
            .map(|mut pod| {
                (pod.p.length, pod.p.fineness) = (main.length, main.fineness);
                pod
            })
            .collect();
        main
    }

    /// Of a geometry that passed [`AeroGeometry::validate`].
    fn new(g: &AeroGeometry, r: &Reference) -> Self {
        let segments = g.segments();
        let length = g.length_m();
        let cone = g.nose.cone();
        let ln = g.nose.length_m;
        let rn = g.nose.diameter_m / 2.0;
        let area = |r: f64| PI * r * r;
        // The components by name, in the geometry's order.
        let mut owners: Vec<Owner> = Vec::new();
        let mut owner = |name: Option<&String>, default: String, cd: Option<f64>| -> usize {
            let name = name.cloned().unwrap_or(default);
            match owners.iter().position(|o| o.name == name) {
                Some(i) => {
                    if owners[i].cd_override.is_none() {
                        owners[i].cd_override = cd;
                    }
                    i
                }
                None => {
                    owners.push(Owner { name, cd_override: cd });
                    owners.len() - 1
                }
            }
        };
        let mut segment_owner = vec![owner(g.nose.name.as_ref(), "nose".into(), g.nose.cd_override)];
        for (i, s) in g.body.iter().enumerate() {
            segment_owner.push(owner(s.name.as_ref(), format!("body[{i}]"), s.cd_override));
        }
        let mut lifts = Vec::new();
        // A pod without a nose (a blunt tube, or fins on a phantom body) has a zero-length,
        // zero-radius nose here: no nose terms, and the stagnation drag of the step up to the
        // first section (OpenRocket's blunt fore face).
        let has_nose = ln > 0.0 && rn > 0.0;
        // Nose: CN_alpha = 2 A(l) / A_ref (N09 eq. 3.19); X = (l A(l) - V) / (A(l) - A(0)) (eq. 3.28).
        let nose_volume = simpson(|x| area(cone.radius_m(x)), 0.0, ln, 400);
        if has_nose {
            lifts.push(BodyLift {
                owner: segment_owner[0],
                cn_alpha: 2.0 * area(rn) / r.area_m2,
                x_cp: (ln * area(rn) - nose_volume) / area(rn),
            });
        }
        let nose_wet = if !has_nose {
            0.0
        } else {
            simpson(
                |x| {
                    let h = 1e-6 * ln;
                    let slope = (cone.radius_m((x + h).min(ln)) - cone.radius_m((x - h).max(0.0))) / (2.0 * h);
                    2.0 * PI * cone.radius_m(x) * (1.0 + slope * slope).sqrt()
                },
                1e-6 * ln,
                ln,
                400,
            )
        };
        let mut wet = vec![nose_wet];
        let (mut plan_area, mut plan_moment) = if has_nose {
            (
                simpson(|x| 2.0 * cone.radius_m(x), 0.0, ln, 400),
                simpson(|x| x * 2.0 * cone.radius_m(x), 0.0, ln, 400),
            )
        } else {
            (0.0, 0.0)
        };
        for (i, s) in segments.iter().enumerate().skip(1) {
            let l = s.x1 - s.x0;
            if (s.r1 - s.r0).abs() > 1e-12 {
                // Conical transition: same relations, volume of a frustum.
                let v = PI * l * (s.r0 * s.r0 + s.r0 * s.r1 + s.r1 * s.r1) / 3.0;
                let da = area(s.r1) - area(s.r0);
                lifts.push(BodyLift {
                    owner: segment_owner[i],
                    cn_alpha: 2.0 * da / r.area_m2,
                    x_cp: s.x0 + (l * area(s.r1) - v) / da,
                });
            }
            wet.push(PI * (s.r0 + s.r1) * (l * l + (s.r1 - s.r0).powi(2)).sqrt());
            plan_area += l * (s.r0 + s.r1);
            // Centroid of a trapezoid of parallel sides 2 r0, 2 r1.
            let xc = s.x0 + l * (s.r0 + 2.0 * s.r1) / (3.0 * (s.r0 + s.r1).max(1e-300));
            plan_moment += l * (s.r0 + s.r1) * xc;
        }
        let outlines: Vec<_> = g
            .fins
            .iter()
            .enumerate()
            .map(|(i, f)| {
                f.outline(&format!("aerodynamics.geometry.fins[{i}]"))
                    .expect("a validated geometry")
            })
            .collect();
        // The fin-fin interference (N09 eq. 3.54) counts the fins around the body at the
        // same station: the sets whose roots overlap this one's (the fins of one can split
        // over several sets, as OpenRocket's single-fin sets); canards far forward do not.
        let span = |i: usize| (g.fins[i].position_m, g.fins[i].position_m + outlines[i].root_chord_m());
        let mut fins = Vec::new();
        for (i, f) in g.fins.iter().enumerate() {
            let (a0, a1) = span(i);
            let fins_around: u32 = (0..g.fins.len())
                .filter(|&j| {
                    let (b0, b1) = span(j);
                    b0 < a1 && a0 < b1
                })
                .map(|j| g.fins[j].count)
                .sum();
            let rt = g.radius_at_m(f.position_m + outlines[i].root_chord_m() / 2.0);
            let o = owner(f.name.as_ref(), format!("fins[{i}]"), f.cd_override);
            fins.push(PlanarFins::new(f, &outlines[i], rt, fins_around, g.roughness_m, o));
        }
        let mut tube_fins = Vec::new();
        for (i, t) in g.tube_fins.iter().enumerate() {
            let rb = g.radius_at_m(t.position_m + t.length_m / 2.0);
            let o = owner(t.name.as_ref(), format!("tube_fins[{i}]"), t.cd_override);
            tube_fins.push(TubeFins::new(t, rb, g.roughness_m, o));
        }
        let mut lugs = Vec::new();
        for (i, l) in g.launch_lugs.iter().enumerate() {
            let o = owner(l.name.as_ref(), format!("launch_lugs[{i}]"), l.cd_override);
            lugs.push(Lug::new(l, g.roughness_m, o));
        }
        let mut buttons = Vec::new();
        for (i, b) in g.rail_buttons.iter().enumerate() {
            let o = owner(b.name.as_ref(), format!("rail_buttons[{i}]"), b.cd_override);
            buttons.push(Button::new(b, o));
        }
        let last = segments.last().expect("a nose");
        // The fineness ratio of the body-friction correction (N09 eq. 3.85) spans the body
        // pieces whose drag is computed: as OpenRocket's BarrowmanCalculator, the extent and the
        // largest radius of the pieces without a CD override (a drag-overridden tail flare does
        // not make the body more slender).
        let overridden =
            std::iter::once(g.nose.cd_override.is_some()).chain(g.body.iter().map(|b| b.cd_override.is_some()));
        let kept: Vec<&Segment> = segments
            .iter()
            .zip(overridden)
            .filter(|(_, o)| !o)
            .map(|(s, _)| s)
            .collect();
        let (fineness_length, fineness_diameter) = if kept.is_empty() {
            (length, g.max_diameter_m())
        } else {
            (
                kept.iter().map(|s| s.x1).fold(f64::MIN, f64::max) - kept.iter().map(|s| s.x0).fold(f64::MAX, f64::min),
                2.0 * kept.iter().map(|s| s.r0.max(s.r1)).fold(0.0, f64::max),
            )
        };
        Prepared {
            length,
            fineness: fineness_length / fineness_diameter,
            lifts,
            plan_area,
            plan_x: if plan_area > 0.0 { plan_moment / plan_area } else { 0.0 },
            fins,
            tube_fins,
            lugs,
            buttons,
            wet,
            nose_base_area: area(rn),
            nose_pressure: has_nose.then(|| NosePressureDrag::new(g.nose.profile(), ln, rn, cone.slope(ln).atan())),
            base_area: area(last.r1),
            exit_area: PI * g.nozzle_exit_diameter_m.powi(2) / 4.0,
            roughness: g.roughness_m,
            pods: Vec::new(),
            segment_owner,
            owners,
            segments,
        }
    }

    /// Total normal force and centre of pressure at total angle of attack alpha.
    ///
    /// High-alpha model (stated): body components carry their slender-body
    /// slope as CN_alpha sin(2a)/2 cos(a/2) (Jorgensen, NASA TR R-474, 1977)
    /// plus the viscous crossflow K A_plan/A_ref sin^2 a at the planform
    /// centroid (N09 eq. 3.26); fins carry CN_alpha sin(a)|cos(a)| (the linear
    /// lift, vanishing broadside and reversing with the flow) plus a flat-plate
    /// crossflow 1.2 (N/2) A_fin/A_ref sin^2 a at the fin centroid; tube fins
    /// the same linear term and the crossflow 1.2 N L D/A_ref sin^2 a of
    /// cylinders at their mid-length. Below ~10 deg this is Barrowman's linear
    /// result; at 90 deg it is the crossflow drag; every term is continuous in
    /// alpha over 0..180 deg.
    fn normal_force(&self, m: f64, alpha: f64, a_ref: f64) -> (f64, f64) {
        let mut sums = self.normal_force_sums(m, alpha, a_ref);
        // Each pod's components at their stations, once per pod (OpenRocket's
        // BarrowmanCalculator sums every instance, its CP moved to the axis).
        for pod in &self.pods {
            let s = pod.p.normal_force_sums(m, alpha, a_ref);
            sums.add_shifted(&s, pod.count, pod.shift_m);
        }
        let NormalSums {
            cn,
            moment,
            slope,
            slope_moment,
        } = sums;
        let cp = if cn.abs() > 1e-9 * slope.max(1.0) {
            moment / cn
        } else if slope > 0.0 {
            slope_moment / slope
        } else {
            0.0
        };
        (cn, cp.clamp(0.0, self.extent_m()))
    }

    /// The aft end of the body or of any pod, m.
    fn extent_m(&self) -> f64 {
        self.pods
            .iter()
            .map(|p| p.shift_m + p.p.length)
            .fold(self.length, f64::max)
    }

    /// The slope of the body components (noses, transitions) of the body and the pods, per rad.
    fn body_slope(&self) -> f64 {
        self.lifts.iter().map(|l| l.cn_alpha).sum::<f64>()
            + self.pods.iter().map(|p| p.count * p.p.body_slope()).sum::<f64>()
    }

    /// The normal force and its moment about the tip of this body's own components.
    fn normal_force_sums(&self, m: f64, alpha: f64, a_ref: f64) -> NormalSums {
        let (sa, ca) = alpha.sin_cos();
        let body_shape = 0.5 * (2.0 * alpha).sin() * (alpha / 2.0).cos();
        let cross = sa * sa;
        let mut cn = 0.0;
        let mut moment = 0.0;
        let mut slope = 0.0;
        let mut slope_moment = 0.0;
        for l in &self.lifts {
            cn += l.cn_alpha * body_shape;
            moment += l.cn_alpha * body_shape * l.x_cp;
            slope += l.cn_alpha;
            slope_moment += l.cn_alpha * l.x_cp;
        }
        let body = BODY_LIFT_K * self.plan_area / a_ref * cross;
        cn += body;
        moment += body * self.plan_x;
        let mut surface = |cna: f64, xf: f64, plate: f64, x_plate: f64| {
            let lin = cna * sa * ca.abs();
            cn += lin + plate * cross;
            moment += lin * xf + plate * cross * x_plate;
            slope += cna;
            slope_moment += cna * xf;
        };
        for f in &self.fins {
            surface(f.cn_alpha(m, a_ref), f.cp_station(m), f.crossflow(a_ref), f.x_centroid);
        }
        for t in &self.tube_fins {
            surface(
                t.cn_alpha(a_ref),
                t.cp_station(m),
                t.crossflow(a_ref),
                t.x0 + 0.5 * t.length,
            );
        }
        NormalSums {
            cn,
            moment,
            slope,
            slope_moment,
        }
    }

    /// Zero-alpha drag build-up (N09 §3.4), by source and by component.
    fn drag(&self, m: f64, speed_of_sound: f64, kinematic_viscosity: f64, a_ref: f64) -> (DragBreakdown, Vec<f64>) {
        let mut acc = DragAccount {
            owners: &self.owners,
            breakdown: DragBreakdown::default(),
            shares: vec![0.0; self.owners.len()],
        };
        let mf = m.max(MIN_FRICTION_MACH);
        let re = mf * speed_of_sound * self.length / kinematic_viscosity;
        let fineness = self.fineness;
        let cf = |k: f64| skin_friction(re, mf, k, self.length);
        // N09 eq. 3.85: body wetted area with (1 + 1/(2 f_B)), fins with (1 + 2 t / MAC),
        // each surface with the friction coefficient of its own roughness (N09
        // §3.4.1: the roughness-limited Cf is taken per component, the Reynolds
        // number on the whole body length).
        let body_factor = 1.0 + 1.0 / (2.0 * fineness);
        let overridden = |owner: usize| self.owners[owner].cd_override.is_some();
        // The total, summed as the equation reads: the body's wetted area by
        // runs of equal roughness, the fins' one by one.
        let mut body_runs: Vec<(f64, f64)> = Vec::new();
        for (i, s) in self.segments.iter().enumerate() {
            if overridden(self.segment_owner[i]) {
                continue;
            }
            match body_runs.last_mut() {
                Some(run) if run.0 == s.roughness_m => run.1 += self.wet[i],
                _ => body_runs.push((s.roughness_m, self.wet[i])),
            }
        }
        let fin_areas: Vec<(f64, f64)> = (self.fins.iter().map(|f| (f.owner, f.roughness, f.wetted_area())))
            .chain(self.tube_fins.iter().map(|t| (t.owner, t.roughness, t.wetted_area())))
            .filter(|(o, ..)| !overridden(*o))
            .map(|(_, k, a)| (k, a))
            .collect();
        let uniform =
            body_runs.iter().all(|w| w.0 == self.roughness) && fin_areas.iter().all(|f| f.0 == self.roughness);
        acc.breakdown.friction = if uniform {
            let body: f64 = body_runs.iter().map(|w| w.1).sum();
            let fins: f64 = fin_areas.iter().map(|f| f.1).sum();
            cf(self.roughness) * (body_factor * body + fins) / a_ref
        } else {
            let body: f64 = body_runs.iter().map(|(k, a)| cf(*k) * a).sum();
            let fins: f64 = fin_areas.iter().map(|(k, a)| cf(*k) * a).sum();
            (body_factor * body + fins) / a_ref
        };
        // Each component's share (the same terms, summed per component).
        for (i, s) in self.segments.iter().enumerate() {
            let o = self.segment_owner[i];
            if !overridden(o) {
                acc.shares[o] += cf(s.roughness_m) * body_factor * self.wet[i] / a_ref;
            }
        }
        for (o, k, a) in (self.fins.iter().map(|f| (f.owner, f.roughness, f.wetted_area())))
            .chain(self.tube_fins.iter().map(|t| (t.owner, t.roughness, t.wetted_area())))
        {
            if !overridden(o) {
                acc.shares[o] += cf(k) * a / a_ref;
            }
        }
        if let Some(nose) = &self.nose_pressure {
            acc.add(
                self.segment_owner[0],
                |d| &mut d.nose_pressure,
                nose.cd(m) * self.nose_base_area / a_ref,
            );
        }
        for (i, s) in self.segments.iter().enumerate().skip(1) {
            let (a0, a1) = (PI * s.r0 * s.r0, PI * s.r1 * s.r1);
            let l = s.x1 - s.x0;
            let cd = if a1 > a0 + 1e-15 {
                // Shoulder: as a nose cone on the area increase (N09 §3.4.3).
                let eps = (s.r1 - s.r0).atan2(l);
                forebody_pressure_drag(m, eps, eps) * (a1 - a0) / a_ref
            } else if a0 > a1 + 1e-15 {
                // Boattail: base drag times (3 - gamma)/2 for 1 < gamma < 3 (N09 eq. 3.88).
                let gamma = l / (2.0 * (s.r0 - s.r1));
                let k = if gamma < 1.0 {
                    1.0
                } else if gamma > 3.0 {
                    0.0
                } else {
                    (3.0 - gamma) / 2.0
                };
                base_drag(m) * k * (a0 - a1) / a_ref
            } else {
                continue;
            };
            acc.add(self.segment_owner[i], |d| &mut d.transition_pressure, cd);
        }
        // A radius step between consecutive sections (OpenRocket's
        // BarrowmanCalculator): a step up is a blunt face, the stagnation
        // drag on the area increase, the aft section's; a step down a base,
        // base drag on the area decrease, the fore section's, motor on or off.
        let mut step_base = 0.0;
        for i in 1..self.segments.len() {
            let (prev, next) = (self.segments[i - 1].r1, self.segments[i].r0);
            let da = PI * (next * next - prev * prev);
            if da > 1e-15 {
                acc.add(
                    self.segment_owner[i],
                    |d| &mut d.transition_pressure,
                    stagnation_drag(m) * da / a_ref,
                );
            } else if da < -1e-15 {
                let cd = base_drag(m) * -da / a_ref;
                if !overridden(self.segment_owner[i - 1]) {
                    step_base += cd;
                }
                acc.add(self.segment_owner[i - 1], |d| &mut d.base_power_off, cd);
            }
        }
        let v = mf * speed_of_sound;
        for f in &self.fins {
            acc.add(f.owner, |d| &mut d.fin_pressure, f.pressure_drag(m, a_ref));
        }
        for t in &self.tube_fins {
            acc.add(
                t.owner,
                |d| &mut d.fin_pressure,
                t.pressure_drag(m, v, kinematic_viscosity, a_ref),
            );
        }
        for l in &self.lugs {
            acc.add(
                l.owner,
                |d| &mut d.protuberance,
                l.drag(m, speed_of_sound, kinematic_viscosity, a_ref),
            );
        }
        for b in &self.buttons {
            acc.add(
                b.owner,
                |d| &mut d.protuberance,
                b.drag(m, speed_of_sound, kinematic_viscosity, a_ref),
            );
        }
        // Base drag; the plume fills the nozzle exit (N09 §3.4.5). It belongs
        // to the last section (none when that is overridden).
        let base = base_drag(m);
        let base_owner = *self.segment_owner.last().expect("a nose");
        acc.add(base_owner, |d| &mut d.base_power_off, base * self.base_area / a_ref);
        if self.owners[base_owner].cd_override.is_none() {
            acc.breakdown.base_power_on = base * (self.base_area - self.exit_area).max(0.0) / a_ref;
        }
        acc.breakdown.base_power_on += step_base;
        for (i, o) in self.owners.iter().enumerate() {
            if let Some(cd) = o.cd_override {
                acc.breakdown.overridden += cd;
                acc.shares[i] += cd;
            }
        }
        let (mut breakdown, mut shares) = (acc.breakdown, acc.shares);
        // The pods' friction (on the whole vehicle's Reynolds number and body
        // fineness, as OpenRocket's calculateFrictionCD), pressure and base
        // drag, once per pod. A pod has no motor: its base drags power on too.
        for pod in &self.pods {
            let (d, pod_shares) = pod.p.drag(m, speed_of_sound, kinematic_viscosity, a_ref);
            let n = pod.count;
            breakdown.friction += n * d.friction;
            breakdown.nose_pressure += n * d.nose_pressure;
            breakdown.transition_pressure += n * d.transition_pressure;
            breakdown.fin_pressure += n * d.fin_pressure;
            breakdown.protuberance += n * d.protuberance;
            breakdown.overridden += n * d.overridden;
            breakdown.base_power_off += n * d.base_power_off;
            breakdown.base_power_on += n * d.base_power_off;
            shares.extend(pod.shares(&pod_shares));
        }
        (breakdown, shares)
    }

    /// Damping derivatives (per unit omega d / 2V) about the CG station, the
    /// roll forcing, and each component's slope. Cmq = -2 sum CN_alpha_i
    /// ((x_i - x_cg)/d)^2: each component's normal force at the incidence
    /// q (x_i - x_cg)/V the pitch rate induces (quasi-steady tail damping,
    /// Etkin & Reid, *Dynamics of Flight*, 3rd ed., 1996, §5.9). Clp and the
    /// roll forcing are the fin sets' ([`PlanarFins::clp`],
    /// [`TubeFins::clp`], N09 eqs. 3.66-3.70).
    fn damping(&self, m: f64, r: &Reference) -> Damping {
        let (d, a_ref) = (r.diameter_m, r.area_m2);
        let mut out = Damping {
            cn_alpha: vec![0.0; self.owners.len()],
            ..Damping::default()
        };
        for l in &self.lifts {
            out.cmq -= 2.0 * l.cn_alpha * ((l.x_cp - r.cg_station_m) / d).powi(2);
            out.cn_q += 2.0 * l.cn_alpha * (l.x_cp - r.cg_station_m) / d;
            out.cn_alpha[l.owner] += l.cn_alpha;
        }
        for f in &self.fins {
            let cna = f.cn_alpha(m, a_ref);
            out.cna_fins += cna;
            out.cn_alpha[f.owner] += cna;
            out.cmq -= 2.0 * cna * ((f.cp_station(m) - r.cg_station_m) / d).powi(2);
            out.cn_q += 2.0 * cna * (f.cp_station(m) - r.cg_station_m) / d;
            out.clp += f.clp(m, a_ref, d);
            out.cl_forcing += f.roll_forcing(m, a_ref, d);
        }
        for t in &self.tube_fins {
            let cna = t.cn_alpha(a_ref);
            out.cna_fins += cna;
            out.cn_alpha[t.owner] += cna;
            out.cmq -= 2.0 * cna * ((t.cp_station(m) - r.cg_station_m) / d).powi(2);
            out.cn_q += 2.0 * cna * (t.cp_station(m) - r.cg_station_m) / d;
            out.clp += t.clp(a_ref, d);
            out.cl_forcing += t.roll_forcing(a_ref, d);
        }
        // The pods' components about the same CG, once per pod; their roll
        // damping and forcing as about their own axes (the sum OpenRocket makes).
        for pod in &self.pods {
            let about = Reference {
                cg_station_m: r.cg_station_m - pod.shift_m,
                ..*r
            };
            let p = pod.p.damping(m, &about);
            let n = pod.count;
            out.clp += n * p.clp;
            out.cmq += n * p.cmq;
            out.cn_q += n * p.cn_q;
            out.cna_fins += n * p.cna_fins;
            out.cl_forcing += n * p.cl_forcing;
            out.cn_alpha.extend(pod.shares(&p.cn_alpha));
        }
        out
    }

    /// The components' names: the body's, then each pod's (one entry per pod
    /// set: its share is that of all its pods).
    fn owner_names(&self) -> Vec<String> {
        let mut names: Vec<String> = self.owners.iter().map(|o| o.name.clone()).collect();
        for pod in &self.pods {
            names.extend(pod.kept_owners().map(|i| pod.p.owners[i].name.clone()));
        }
        names
    }
}

/// A normal force and its moment about the tip, with the slope and its moment.
#[derive(Debug, Clone, Copy, Default)]
struct NormalSums {
    cn: f64,
    moment: f64,
    slope: f64,
    slope_moment: f64,
}

impl NormalSums {
    /// Adds `count` times a pod's sums, its stations `shift_m` aft of its own origin.
    fn add_shifted(&mut self, pod: &NormalSums, count: f64, shift_m: f64) {
        self.cn += count * pod.cn;
        self.moment += count * (pod.moment + pod.cn * shift_m);
        self.slope += count * pod.slope;
        self.slope_moment += count * (pod.slope_moment + pod.slope * shift_m);
    }
}

/// A pod set prepared: one pod's geometry (stations from its fore end), how
/// many pods and where the fore end is.
struct PreparedPod {
    count: f64,
    /// Station of the pod's fore end, m aft of the vehicle's tip.
    shift_m: f64,
    /// False when the pod starts without a nose (its placeholder nose has no share).
    has_nose: bool,
    p: Prepared,
}

impl PreparedPod {
    /// The owners that are components (not a noseless pod's placeholder).
    fn kept_owners(&self) -> impl Iterator<Item = usize> + '_ {
        let skip = (!self.has_nose).then_some(self.p.segment_owner[0]);
        (0..self.p.owners.len()).filter(move |i| Some(*i) != skip)
    }

    /// One pod's per-component values for all the set's pods.
    fn shares(&self, per_pod: &[f64]) -> Vec<f64> {
        self.kept_owners().map(|i| self.count * per_pod[i]).collect()
    }
}

/// The damping, the roll forcing and each component's slope at a Mach number.
#[derive(Debug, Clone, Default)]
struct Damping {
    clp: f64,
    cmq: f64,
    /// Normal force per unit q d / 2V about the reference CG: 2 sum CN_alpha_i (x_i - x_cg) / d.
    cn_q: f64,
    cna_fins: f64,
    cl_forcing: f64,
    cn_alpha: Vec<f64>,
}

/// The estimate at given Mach numbers (zero incidence): drag, slope, CP,
/// damping, roll forcing and each component's share.
pub fn mach_points(
    geometry: &AeroGeometry,
    reference: &Reference,
    mach: &[f64],
    altitude_m: f64,
) -> SdpsResult<Vec<MachPoint>> {
    mach_points_with_pods(geometry, &[], reference, mach, altitude_m)
}

/// [`mach_points`] of a body with pod sets ([`PodGeometry`], docs/models/aerodynamics.md "Pods").
pub fn mach_points_with_pods(
    geometry: &AeroGeometry,
    pods: &[PodGeometry],
    reference: &Reference,
    mach: &[f64],
    altitude_m: f64,
) -> SdpsResult<Vec<MachPoint>> {
    geometry.validate("aerodynamics.geometry")?;
    let p = Prepared::with_pods(geometry, pods, reference);
    let names = p.owner_names();
    let air = StandardAtmosphere::standard().at(altitude_m)?;
    let nu = air.viscosity_pa_s / air.density_kg_m3;
    Ok(mach
        .iter()
        .map(|&m| {
            let (drag, cd_shares) = p.drag(m, air.speed_of_sound_m_s, nu, reference.area_m2);
            let (_, cp) = p.normal_force(m, 0.0, reference.area_m2);
            let damp = p.damping(m, reference);
            let cn_alpha = p.body_slope() + damp.cna_fins;
            MachPoint {
                mach: m,
                drag,
                cn_alpha_per_rad: cn_alpha,
                cp_station_m: cp,
                cn_alpha_fins_per_rad: damp.cna_fins,
                clp: damp.clp,
                cmq: damp.cmq,
                cn_q: damp.cn_q,
                cl_forcing: damp.cl_forcing,
                components: names
                    .iter()
                    .zip(cd_shares)
                    .zip(&damp.cn_alpha)
                    .map(|((name, cd), cna)| ComponentShare {
                        name: name.clone(),
                        cd_power_off: cd,
                        cn_alpha_per_rad: *cna,
                    })
                    .collect(),
            }
        })
        .collect())
}

/// Normal-force coefficient and CP at (Mach, total alpha in rad) of a checked geometry.
pub fn normal_force(
    geometry: &AeroGeometry,
    reference: &Reference,
    mach: f64,
    alpha_rad: f64,
) -> SdpsResult<(f64, f64)> {
    geometry.validate("aerodynamics.geometry")?;
    Ok(Prepared::new(geometry, reference).normal_force(mach, alpha_rad, reference.area_m2))
}

/// Builds the coefficient table of a geometry. CA(alpha) = CA0 cos(a) |cos(a)|:
/// the axial force follows the axial dynamic pressure q cos^2 a (the
/// independence or crossflow principle, Hoerner 1965 p. 3-11) and reverses
/// with the flow beyond 90 deg.
pub fn estimate_table(geometry: &AeroGeometry, reference: &Reference, grid: &EstimateGrid) -> SdpsResult<Estimate> {
    estimate_table_with_pods(geometry, &[], reference, grid)
}

/// [`estimate_table`] of a body with pod sets: each pod's components add
/// their normal force at their stations, their drag and damping, once per pod.
pub fn estimate_table_with_pods(
    geometry: &AeroGeometry,
    pods: &[PodGeometry],
    reference: &Reference,
    grid: &EstimateGrid,
) -> SdpsResult<Estimate> {
    for (name, nodes, lo, hi) in [
        ("mach", &grid.mach, 0.0, 50.0),
        ("alpha_deg", &grid.alpha_deg, 0.0, 180.0),
    ] {
        if nodes.len() < 2 || nodes.windows(2).any(|w| w[1] <= w[0]) || nodes[0] < lo || nodes[nodes.len() - 1] > hi {
            return Err(SdpsError::invalid(
                format!("estimate grid {name}"),
                format!("{nodes:?}"),
                format!("at least two increasing values in [{lo}, {hi}]"),
            ));
        }
    }
    let points = mach_points_with_pods(geometry, pods, reference, &grid.mach, grid.altitude_m)?;
    let p = Prepared::with_pods(geometry, pods, reference);
    let mut rows = Rows::new();
    for pt in &points {
        for &a_deg in &grid.alpha_deg {
            let a = a_deg.to_radians();
            let k = a.cos() * a.cos().abs();
            let (cn, cp) = p.normal_force(pt.mach, a, reference.area_m2);
            for (thrust, ca0) in [(0.0, pt.drag.power_off()), (1.0, pt.drag.power_on())] {
                let cols: [(usize, f64); 3] = [(MACH, pt.mach), (ALPHA, a_deg), (THRUST, thrust)];
                for (k_axis, v) in cols {
                    rows.axes[k_axis].get_or_insert_with(Vec::new).push(v);
                }
                // The rate derivatives are about the reference CG (the flight moves them to the
                // current CG with the slope of the lifting surfaces, docs/models/aero-rates.md);
                // the yaw pair equals the pitch pair for an axisymmetric vehicle.
                for (c, v) in [
                    (Coef::Ca, ca0 * k),
                    (Coef::Cn, cn),
                    (Coef::Cp, cp),
                    (Coef::Clp, pt.clp),
                    (Coef::Cmq, pt.cmq),
                    (Coef::Cnr, pt.cmq),
                    (Coef::CnQ, pt.cn_q),
                    (Coef::CyR, pt.cn_q),
                    (Coef::CnAlpha, pt.cn_alpha_per_rad),
                    (Coef::ClForcing, pt.cl_forcing),
                ] {
                    rows.coefs[c as usize].get_or_insert_with(Vec::new).push(v);
                }
                rows.lines.push(0);
            }
        }
    }
    let mut notes = vec!["estimated from the geometry (Barrowman / Niskanen 2009 build-up)".to_string()];
    if let Some(fineness) = p.nose_pressure.as_ref().and_then(|n| n.extrapolated_fineness()) {
        notes.push(format!(
            "nose fineness ratio {fineness:.2}: its pressure drag carries Stoney's fineness-3 data \
             (N09 App. B.3) outside the ratios 2..5 where that extrapolation is reasonable"
        ));
    }
    if !geometry.tube_fins.is_empty() && grid.mach.iter().any(|&m| m > 0.8) {
        notes.push(
            "tube fins: Ribner's incompressible ring-airfoil slope at every Mach number (as OpenRocket); \
             above Mach 0.8 outside the range of that model"
                .into(),
        );
    }
    let table = AeroTable::from_rows(Path::new("(estimated from aerodynamics.geometry)"), rows, notes)?;
    Ok(Estimate { table, points })
}
