//! Vehicle mass properties against independent references:
//! - textbook closed forms (Meriam & Kraige, *Engineering Mechanics: Dynamics*,
//!   appendix B; Beer & Johnston, *Vector Mechanics for Engineers*) and closed
//!   forms derived here in comments;
//! - Monte Carlo integration of each shape's indicator function, written here
//!   from the shape's definition (not from the library's formulas), for the
//!   shapes whose closed forms are easy to get wrong;
//! - hand calculations for composition, and finite differences for rates.

use nalgebra::{Matrix3, Vector3};
use sdps_core::vehicle::*;
use std::f64::consts::PI;

/// Closed forms evaluated in floating point agree to a few ulps; 1e-12
/// relative leaves room for the dozen or so roundings in each formula.
const TOL: f64 = 1e-12;

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / b.abs().max(a.abs())
    }
}

fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(rel(got, want) <= tol, "{what}: got {got:e}, want {want:e}");
}

/// `close` at the closed-form tolerance.
fn ck(got: f64, want: f64, what: &str) {
    close(got, want, TOL, what);
}

/// Matrices equal to `tol` relative to the largest entry of `want`.
fn close_m(got: &Matrix3<f64>, want: &Matrix3<f64>, tol: f64, what: &str) {
    let err = (got - want).abs().max();
    assert!(err <= tol * want.abs().max(), "{what}: got {got}, want {want}");
}

fn mp(s: impl MassModel) -> MassProperties {
    s.mass_properties("test").unwrap()
}

/// Moments about the CG.
fn ixx(p: &MassProperties) -> f64 {
    p.components().ixx_kg_m2
}
fn iyy(p: &MassProperties) -> f64 {
    p.components().iyy_kg_m2
}
fn izz(p: &MassProperties) -> f64 {
    p.components().izz_kg_m2
}

fn p(path: &str) -> String {
    format!("vehicle.components.{path}")
}

/// A component's mass properties in the vehicle, with its key path.
fn placed(c: Component) -> MassProperties {
    let path = p(&c.name);
    c.mass_properties(&path).unwrap()
}

fn rho(r: f64) -> Fill {
    Fill::density(r)
}

// ---------------------------------------------------------------- Monte Carlo

/// SplitMix64 (Steele, Lea & Flood 2014): a small seeded generator.
struct SplitMix(u64);

impl SplitMix {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

const MC_SAMPLES: usize = 4_000_000;
const NAMES: [&str; 10] = ["m", "m dx", "m dy", "m dz", "Ixx", "Iyy", "Izz", "I01", "I02", "I12"];
const ENTRIES: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

/// [m, m d, tensor entries] for a mass m at offset d with tensor `i`.
fn quantities(m: f64, d: Vector3<f64>, i: &Matrix3<f64>) -> [f64; 10] {
    std::array::from_fn(|k| match k {
        0 => m,
        1..=3 => m * d[k - 1],
        _ => i[ENTRIES[k - 4]],
    })
}

type Box3 = ([f64; 3], [f64; 3]);

/// Monte Carlo check of `props` about `point` for a body of density `density`:
/// the set where `map` (from a uniform point in the box; a rigid motion)
/// returns a vehicle-frame position. Estimates mass, first moment and tensor
/// with standard errors σ = V_box ρ std(f)/√N and requires each within 5σ:
/// with ~150 such comparisons in this file a false alarm has a chance below
/// 1e-4, and each call has its own fixed seed, so the test is deterministic.
/// The sampling error must also be small enough for the check to mean something.
fn check_mc(
    what: &str,
    seed: u64,
    props: &MassProperties,
    density: f64,
    point: Vector3<f64>,
    bbox: Box3,
    map: impl Fn([f64; 3]) -> Option<Vector3<f64>>,
) {
    let (lo, hi) = bbox;
    let mut rng = SplitMix(seed);
    let (mut sum, mut sum2) = ([0.0; 10], [0.0; 10]);
    for _ in 0..MC_SAMPLES {
        let u = [0, 1, 2].map(|i| lo[i] + (hi[i] - lo[i]) * rng.next_f64());
        let Some(r) = map(u) else { continue };
        let d = r - point;
        let j = Matrix3::identity() * d.norm_squared() - d * d.transpose();
        for (k, q) in quantities(1.0, d, &j).into_iter().enumerate() {
            sum[k] += q;
            sum2[k] += q * q;
        }
    }
    let n = MC_SAMPLES as f64;
    let scale = density * (0..3).map(|i| hi[i] - lo[i]).product::<f64>();
    let exact = quantities(props.mass_kg, props.cg_m - point, &props.inertia_about(&point));
    for k in 0..10 {
        let (mean, mean2) = (sum[k] / n, sum2[k] / n);
        let (est, sigma) = (scale * mean, scale * ((mean2 - mean * mean).max(0.0) / n).sqrt());
        let dev = (est - exact[k]).abs();
        let (name, want) = (NAMES[k], exact[k]);
        println!("{what} {name}: exact {want:.6e} mc {est:.6e} sigma {sigma:.1e}");
        assert!(dev <= 5.0 * sigma + 1e-14, "{what} {name}: {want} vs {est} +- {sigma}");
        if k == 0 {
            assert!(sigma < 3e-3 * est, "{what}: Monte Carlo too coarse");
        }
    }
}

// ----------------------------------------------------------- closed forms

#[test]
fn cylinder_tube_annulus_bulkhead_match_textbook() {
    let (l, r) = (0.5, 0.1);
    let c = mp(Cylinder::solid(l, r, rho(2700.0)));
    let m = 2700.0 * PI * r * r * l;
    ck(c.mass_kg, m, "solid cylinder mass");
    assert_eq!(c.cg_m, Vector3::new(-l / 2.0, 0.0, 0.0));
    ck(ixx(&c), m * r * r / 2.0, "cylinder Ixx = m r^2/2");
    ck(iyy(&c), m * (3.0 * r * r + l * l) / 12.0, "cylinder Iyy");
    ck(izz(&c), m * (3.0 * r * r + l * l) / 12.0, "cylinder Izz");

    // Thin-wall tube: Ixx = m (R^2 + r^2)/2 = m (Rmean^2 + t^2/4) exactly, -> m R^2 as t -> 0.
    let (ro, ri) = (0.1, 0.097);
    let t = mp(Cylinder::tube(1.0, ro, ri, rho(1850.0)));
    let mt = 1850.0 * PI * (ro * ro - ri * ri);
    ck(t.mass_kg, mt, "tube mass");
    let rm = 0.5 * (ro + ri);
    ck(ixx(&t), mt * (rm * rm + 0.0015f64.powi(2)), "thin tube Ixx");
    ck(iyy(&t), mt * (3.0 * (ro * ro + ri * ri) + 1.0) / 12.0, "tube Iyy");

    // Annulus and bulkhead are short tubes / discs; an explicit mass keeps the distribution.
    let a = mp(Cylinder::annulus(0.006, 0.097, 0.04, Fill::mass(0.2)));
    ck(a.mass_kg, 0.2, "annulus mass override");
    ck(ixx(&a), 0.2 * (0.097f64.powi(2) + 0.04f64.powi(2)) / 2.0, "ring Ixx");
    let b = mp(Cylinder::bulkhead(0.01, 0.097, rho(630.0)));
    let mb = 630.0 * PI * 0.097f64.powi(2) * 0.01;
    ck(iyy(&b), mb * (3.0 * 0.097f64.powi(2) + 1e-4) / 12.0, "disc Iyy");

    // Packed parachute: solid cylinder of given mass.
    let chute = mp(packed_parachute(0.3, 0.15, 1.2));
    ck(ixx(&chute), 1.2 * 0.075f64.powi(2) / 2.0, "packed chute Ixx");
}

#[test]
fn solid_cone_matches_textbook() {
    let (h, r, density) = (0.6, 0.1, 1250.0);
    let m = density * PI * r * r * h / 3.0;
    // Apex forward at the origin (a nose cone).
    let c = mp(Frustum::solid(h, 0.0, r, rho(density)));
    ck(c.mass_kg, m, "cone mass");
    ck(c.cg_station_m(), 0.75 * h, "cone CG 3h/4 from the apex");
    ck(ixx(&c), 0.3 * m * r * r, "cone Ixx = 3/10 m r^2");
    let apex = c.inertia_about(&Vector3::zeros());
    let want = m * (0.6 * h * h + 0.15 * r * r);
    ck(apex[(1, 1)], want, "apex: 3/5 m h^2 + 3/20 m r^2");
    ck(iyy(&c), 3.0 / 80.0 * m * (4.0 * r * r + h * h), "CG: 3/80 m (4r^2+h^2)");
    // Apex aft (a tail cone): the mirror image.
    let t = mp(Frustum::solid(h, r, 0.0, rho(density)));
    ck(t.cg_station_m(), 0.25 * h, "tail cone CG h/4 from the base");
    close_m(&t.inertia_cg_kg_m2, &c.inertia_cg_kg_m2, TOL, "mirror cone");
    // A conical nose cone and the generic revolve() of a linear profile.
    let n = mp(NoseCone::solid(NoseProfile::Conical, h, r, rho(density)));
    close_m(&n.inertia_cg_kg_m2, &c.inertia_cg_kg_m2, TOL, "conical nose");
    let v = revolve(h, |x| r * x / h, |_| r / h, None);
    let v = v.with_fill("v", &rho(density)).unwrap();
    close(v.mass_kg, m, 1e-13, "revolve(cone) mass");
    close(v.cg_m.x, c.cg_m.x, 1e-13, "revolve(cone) CG");
    close_m(&v.inertia_cg_kg_m2, &c.inertia_cg_kg_m2, TOL, "revolve(cone)");
}

/// Textbook cone with its apex at x = apex_x, opening toward -x.
fn textbook_cone(density: f64, apex_x: f64, h: f64, r: f64) -> MassProperties {
    let m = density * PI * r * r * h / 3.0;
    let it = 3.0 / 80.0 * m * (4.0 * r * r + h * h);
    let cg = Vector3::new(apex_x - 0.75 * h, 0.0, 0.0);
    MassProperties::new(m, cg, Matrix3::from_diagonal(&Vector3::new(0.3 * m * r * r, it, it)))
}

#[test]
fn solid_frustum_is_difference_of_two_cones() {
    // Frustum r0 = 0.05 at x = 0 to r1 = 0.09 at x = -0.3: the cone with apex at
    // x = +L r0/(r1 - r0) minus the small cone ahead of the origin.
    let (l, r0, r1, density) = (0.3, 0.05, 0.09, 1850.0);
    let a = l * r0 / (r1 - r0);
    let big = textbook_cone(density, a, a + l, r1);
    let small = textbook_cone(density, a, a, r0);
    let m = big.mass_kg - small.mass_kg;
    let cg = (big.cg_m * big.mass_kg - small.cg_m * small.mass_kg) / m;
    let i = big.inertia_about(&cg) - small.inertia_about(&cg);
    let f = mp(Frustum::solid(l, r0, r1, rho(density)));
    // The subtraction loses about one digit (the small cone is 17 % of the big one).
    close(f.mass_kg, m, 1e-11, "frustum mass");
    close(f.cg_m.x, cg.x, 1e-11, "frustum CG");
    close_m(&f.inertia_cg_kg_m2, &i, 1e-11, "frustum inertia");
}

#[test]
fn hemispherical_canopy_matches_textbook_and_surface_integral() {
    let (d, m) = (3.0, 1.4);
    let r = d / 2.0;
    let c = mp(HemisphericalShell::new(d, m));
    // Thin hemispherical shell: CG at r/2 from the rim plane (the rim is at x = -r).
    ck(c.cg_m.x, -r + r / 2.0, "canopy CG r/2 from the rim");
    let centre = c.inertia_about(&Vector3::new(-r, 0.0, 0.0));
    let want = Matrix3::identity() * (2.0 / 3.0 * m * r * r);
    close_m(&centre, &want, TOL, "I = 2/3 m r^2 about the centre");
    // Independent: midpoint rule over the polar angle phi from the apex,
    // dm = m sin(phi) dphi, x = -r + r cos(phi), ring radius r sin(phi):
    // Ixx = dm rr^2, Iyy about the origin = dm (rr^2/2 + x^2).
    let n = 200_000;
    let (mut mass, mut mx, mut ixx_sum, mut iyy_o) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        let phi = (k as f64 + 0.5) / n as f64 * PI / 2.0;
        let dm = m * phi.sin() * (PI / 2.0 / n as f64);
        let (x, rr) = (-r + r * phi.cos(), r * phi.sin());
        mass += dm;
        mx += dm * x;
        ixx_sum += dm * rr * rr;
        iyy_o += dm * (rr * rr / 2.0 + x * x);
    }
    let xcg = mx / mass;
    // Midpoint rule error ~ (pi/2n)^2/24 ~ 3e-12 relative.
    close(mass, m, 1e-10, "surface integral mass");
    close(xcg, c.cg_m.x, 1e-10, "surface integral CG");
    close(ixx_sum, ixx(&c), 1e-10, "surface integral Ixx");
    close(iyy_o - mass * xcg * xcg, iyy(&c), 1e-9, "surface integral Iyy");
}

#[test]
fn flat_plate_matches_box_formula() {
    let (t, w, h) = (0.01, 0.2, 0.1);
    let m = 2700.0 * t * w * h;
    let a = mp(FlatPlate::new(t, w, h, Axis::X, rho(2700.0)));
    ck(a.mass_kg, m, "plate mass");
    assert_eq!(a.cg_m, Vector3::new(-t / 2.0, 0.0, 0.0));
    let d = Vector3::new(w * w + h * h, t * t + h * h, t * t + w * w);
    let want = Matrix3::from_diagonal(&(d * m / 12.0));
    close_m(&a.inertia_cg_kg_m2, &want, TOL, "normal x");
    let z = mp(FlatPlate::new(t, w, h, Axis::Z, rho(2700.0)));
    assert_eq!(z.cg_m, Vector3::new(-w / 2.0, 0.0, 0.0));
    let d = Vector3::new(h * h + t * t, w * w + t * t, w * w + h * h);
    let want = Matrix3::from_diagonal(&(d * m / 12.0));
    close_m(&z.inertia_cg_kg_m2, &want, TOL, "normal z");
}

#[test]
fn nose_profiles_match_closed_forms() {
    let (l, r) = (0.5, 0.08);
    let solid = |profile| mp(NoseCone::solid(profile, l, r, rho(1.0)));
    // Quadrature of integrands analytic in the quadrature variable: exact to rounding.
    let tol = 1e-11;

    // Tangent ogive volume, derived with u = L - x and rho_o = (R^2 + L^2)/(2R), using
    // sqrt(rho_o^2 - L^2) = rho_o - R:  V = pi [rho_o^2 L - L^3/3 - (rho_o - R) rho_o^2 asin(L/rho_o)].
    let ro = (r * r + l * l) / (2.0 * r);
    let v = PI * (ro * ro * l - l.powi(3) / 3.0 - (ro - r) * ro * ro * (l / ro).asin());
    close(solid(NoseProfile::TangentOgive).mass_kg, v, tol, "ogive volume");
    // L = R: the tangent ogive is a hemisphere: CG 3R/8 from the base, Ixx = 2/5 m R^2.
    let hemi = mp(NoseCone::solid(NoseProfile::TangentOgive, r, r, rho(1.0)));
    close(hemi.mass_kg, 2.0 / 3.0 * PI * r.powi(3), tol, "hemisphere volume");
    close(hemi.cg_station_m(), r - 3.0 * r / 8.0, tol, "hemisphere CG");
    close(ixx(&hemi), 0.4 * hemi.mass_kg * r * r, tol, "hemisphere Ixx");

    // Elliptical = half spheroid (semi-axes R, L): V = 2/3 pi R^2 L, CG 3L/8 from the base,
    // Ixx = 2/5 m R^2, about a base diameter m (R^2 + L^2)/5.
    let e = solid(NoseProfile::Elliptical);
    let m = 2.0 / 3.0 * PI * r * r * l;
    close(e.mass_kg, m, tol, "elliptical volume");
    close(e.cg_station_m(), l - 3.0 * l / 8.0, tol, "elliptical CG");
    close(ixx(&e), 0.4 * m * r * r, tol, "elliptical Ixx");
    let want = m * (r * r + l * l) / 5.0 - m * (3.0 * l / 8.0).powi(2);
    close(iyy(&e), want, tol, "elliptical Iyy");

    // Power series n = 1/2 = paraboloid: V = pi R^2 L/2, CG 2L/3 from the tip, Ixx = m R^2/3,
    // Iyy about the CG = m (R^2/6 + L^2/18).
    let q = solid(NoseProfile::PowerSeries { n: 0.5 });
    let m = PI * r * r * l / 2.0;
    close(q.mass_kg, m, tol, "paraboloid volume");
    close(q.cg_station_m(), 2.0 * l / 3.0, tol, "paraboloid CG");
    close(ixx(&q), m * r * r / 3.0, tol, "paraboloid Ixx");
    close(iyy(&q), m * (r * r / 6.0 + l * l / 18.0), tol, "paraboloid Iyy");

    // Parabolic K = 1: V = pi R^2 L int (2s - s^2)^2 ds = 8/15 pi R^2 L.
    let k1 = solid(NoseProfile::Parabolic { k: 1.0 });
    close(k1.mass_kg, 8.0 / 15.0 * PI * r * r * l, tol, "parabolic volume");

    // Haack series: with x = L(1 - cos t)/2,
    // V = R^2 L/2 int_0^pi (t - sin 2t/2 + C sin^3 t) sin t dt = pi R^2 L (1/2 + 3C/16).
    for c in [0.0, 1.0 / 3.0] {
        let hk = solid(NoseProfile::Haack { c });
        close(hk.mass_kg, PI * r * r * l * (0.5 + 3.0 * c / 16.0), tol, "Haack volume");
    }
}

// ------------------------------------------------------ Monte Carlo shapes

/// The test's own tangent ogive profile.
fn ogive_radius(l: f64, r: f64, x: f64) -> f64 {
    let ro = (r * r + l * l) / (2.0 * r);
    let u = l - x.clamp(0.0, l);
    (ro * ro - u * u).sqrt() - (ro - r)
}

/// Inner radius of a shell whose wall t is normal to the surface: r - t sqrt(1 + r'^2),
/// clipped at the axis, with r' by central difference.
fn inner_radius(profile: &impl Fn(f64) -> f64, x: f64, wall: f64, l: f64) -> f64 {
    let dx = 1e-7 * l;
    let (a, b) = ((x - dx).max(0.0), (x + dx).min(l));
    let slope = (profile(b) - profile(a)) / (b - a);
    (profile(x) - wall * (1.0 + slope * slope).sqrt()).max(0.0)
}

/// Monte Carlo check of a body of revolution of length `l` between the radii
/// `inner(x)` and `outer(x)` (x aft of its fore end, at `station`), about its CG.
fn check_revolution(
    what: &str,
    seed: u64,
    props: &MassProperties,
    density: f64,
    dims: (f64, f64, f64),
    outer: impl Fn(f64) -> f64,
    inner: impl Fn(f64) -> f64,
) {
    let (l, rmax, station) = dims;
    let bbox = ([0.0, -rmax, -rmax], [l, rmax, rmax]);
    check_mc(what, seed, props, density, props.cg_m, bbox, |[x, y, z]| {
        let rr = (y * y + z * z).sqrt();
        (rr <= outer(x) && rr > inner(x)).then(|| Vector3::new(-(station + x), y, z))
    });
}

#[test]
fn tangent_ogive_solid_and_shell_match_monte_carlo() {
    // A blunt ogive (L/D = 1.25) and a thick wall, so that the wall convention (normal, not
    // radial, thickness) changes the mass by 4 %, some 30 sampling errors.
    let (l, r, wall, density) = (0.25, 0.1, 0.012, 1850.0);
    let prof = |x: f64| ogive_radius(l, r, x);
    let solid = NoseCone::solid(NoseProfile::TangentOgive, l, r, rho(density));
    let s = placed(Component::new("nose", 0.0, solid));
    check_revolution("solid ogive", 1, &s, density, (l, r, 0.0), prof, |_| 0.0);

    let shell = NoseCone::shell(NoseProfile::TangentOgive, l, r, wall, rho(density));
    let sh = placed(Component::new("nose", 0.0, shell));
    let inner = |x: f64| inner_radius(&prof, x, wall, l);
    check_revolution("ogive shell", 2, &sh, density, (l, r, 0.0), prof, inner);
}

#[test]
fn von_karman_shell_matches_monte_carlo() {
    // The Haack tip has an infinite slope: the shell is solid near the tip.
    let (l, r, wall, density) = (0.25, 0.1, 0.015, 1250.0);
    let prof = |x: f64| {
        let th = (1.0 - 2.0 * (x / l).clamp(0.0, 1.0)).acos();
        r * ((th - (2.0 * th).sin() / 2.0) / PI).max(0.0).sqrt()
    };
    let nose = NoseCone::shell(NoseProfile::VON_KARMAN, l, r, wall, rho(density));
    let s = placed(Component::new("nose", 0.0, nose));
    let inner = |x: f64| inner_radius(&prof, x, wall, l);
    check_revolution("von Karman shell", 3, &s, density, (l, r, 0.0), prof, inner);
}

#[test]
fn frustum_shells_match_monte_carlo() {
    // A transition (both radii > wall) and a cone shell (solid near the apex), placed at 1.2 m.
    for (seed, r0, r1) in [(4, 0.05, 0.09), (5, 0.0, 0.08)] {
        let (l, wall, density, station) = (0.3, 0.01, 2700.0, 1.2);
        let f = Frustum::shell(l, r0, r1, wall, rho(density));
        let c = placed(Component::new("boattail", station, f));
        let outer = |x: f64| r0 + (r1 - r0) * x / l;
        let inner = |x: f64| inner_radius(&outer, x, wall, l);
        let what = format!("frustum shell {r0}->{r1}");
        check_revolution(&what, seed, &c, density, (l, r1, station), outer, inner);
    }
}

/// Root 0.30, tip 0.12, span 0.15, sweep 0.20, thickness 0.006, on a 0.08 m body.
fn test_fin() -> TrapezoidalFin {
    TrapezoidalFin::new(0.30, 0.12, 0.15, 0.20, 0.006, 0.08, rho(1850.0))
}

#[test]
fn swept_fin_off_axis_matches_monte_carlo_about_vehicle_origin() {
    let (station, roll) = (2.5, 30f64.to_radians());
    let c = placed(Component::new("fin", station, test_fin()).with_roll(roll));
    // The test's own trapezoid: local (s aft of the root LE, h from the root, z through
    // the thickness), rolled about x and moved to the station.
    let (cr, ct, b, sw, t, rb) = (0.30, 0.12, 0.15, 0.20, 0.006, 0.08);
    let map = |[s, h, z]: [f64; 3]| {
        let (le, te) = (sw * h / b, cr + (sw + ct - cr) * h / b);
        let (sn, cs) = roll.sin_cos();
        let y = rb + h;
        (s >= le && s <= te).then(|| Vector3::new(-(station + s), cs * y - sn * z, sn * y + cs * z))
    };
    let bbox = ([0.0, 0.0, -t / 2.0], [sw + ct, b, t / 2.0]);
    // Products of inertia about the vehicle origin (all three non-zero with the roll) ...
    let o = Vector3::zeros();
    check_mc("fin about origin", 10, &c, 1850.0, o, bbox, map);
    let i = c.inertia_about(&o);
    assert!(i[(0, 1)].abs() > 1e-3 && i[(0, 2)].abs() > 1e-3 && i[(1, 2)].abs() > 1e-5);
    // ... and the moments about its own CG.
    check_mc("fin about CG", 11, &c, 1850.0, c.cg_m, bbox, map);
}

#[test]
fn rectangular_fin_is_a_box() {
    // No sweep, equal chords: a plate of chord x span x thickness, centred at
    // x = -c/2, y = rb + b/2. Includes the t^2/12 thickness terms.
    let fin = TrapezoidalFin::new(0.3, 0.3, 0.15, 0.0, 0.006, 0.08, rho(1850.0));
    let f = mp(fin);
    let b = mp(FlatPlate::new(0.006, 0.3, 0.15, Axis::Z, fin.fill));
    ck(f.mass_kg, b.mass_kg, "fin = box mass");
    ck(f.cg_m.y, 0.08 + 0.075, "fin CG y");
    ck(f.cg_m.x, -0.15, "fin CG x");
    close_m(&f.inertia_cg_kg_m2, &b.inertia_cg_kg_m2, 1e-11, "fin = box inertia");
    // Sweep angle form: sweep = span tan(angle).
    let angle = 0.2f64.atan2(0.15);
    let swept = TrapezoidalFin::with_sweep_angle(0.3, 0.12, 0.15, angle, 0.006, 0.08, fin.fill);
    close(swept.sweep_m, 0.2, 1e-14, "sweep from angle");
}

// ------------------------------------------------------------- composition

#[test]
fn fin_sets_have_the_expected_symmetry() {
    let one = mp(test_fin());
    let one_ixx = one.inertia_about(&Vector3::zeros())[(0, 0)];
    for (count, offset_deg) in [(3u32, 0.0), (3, 17.0), (4, 0.0), (4, 45.0), (6, 10.0)] {
        let s = mp(FinSet::new(test_fin(), count, f64::to_radians(offset_deg)));
        let i = s.inertia_about(&Vector3::zeros());
        let n = count as f64;
        ck(s.mass_kg, n * one.mass_kg, "fin set mass");
        // Rotation-invariant parts: on the axis, and Ixx = N x one fin's Ixx about the axis.
        assert!(s.cg_m.y.abs() < 1e-15 && s.cg_m.z.abs() < 1e-15, "{count} fins");
        close(i[(0, 0)], n * one_ixx, 1e-13, "fin set Ixx");
        // 3 or more evenly spaced fins: all products vanish and Iyy = Izz.
        for e in [(0, 1), (0, 2), (1, 2)] {
            assert!(i[e].abs() < 1e-14 * i.abs().max(), "{count} fins: product {e:?}");
        }
        close(i[(1, 1)], i[(2, 2)], 1e-13, "fin set Iyy = Izz");
    }
    // Two fins are not axisymmetric: Iyy != Izz.
    let two = mp(FinSet::new(test_fin(), 2, 0.0));
    assert!(rel(iyy(&two), izz(&two)) > 1e-3);
}

#[test]
fn composition_matches_hand_calculation() {
    // 2 kg at station 0.5, 3 kg at station 1.5, and a 6 kg solid cylinder (L = 1, r = 0.1)
    // whose fore end is at 1.0 (CG at station 1.5).
    let rod = Cylinder::solid(1.0, 0.1, Fill::mass(6.0));
    let v = Vehicle::new()
        .with(Component::new("a", 0.5, PointMass::new(2.0)))
        .with(Component::new("b", 1.5, PointMass::new(3.0)))
        .with(Component::new("rod", 1.0, rod));
    let t = v.mass_properties().unwrap();
    // m = 11; CG station = (2*0.5 + 3*1.5 + 6*1.5)/11 = 14.5/11.
    ck(t.mass_kg, 11.0, "mass");
    ck(t.cg_station_m(), 14.5 / 11.0, "CG station");
    // Ixx = rod only, 6 * 0.1^2/2 = 0.03.
    ck(ixx(&t), 0.03, "Ixx");
    // Iyy = rod 6 (3*0.01 + 1)/12 = 0.515, plus 9 kg at 2/11 m and 2 kg at 9/11 m from the CG:
    // 0.515 + 9*4/121 + 2*81/121 = 0.515 + 18/11.
    ck(iyy(&t), 0.515 + 18.0 / 11.0, "Iyy");
    ck(izz(&t), 0.515 + 18.0 / 11.0, "Izz");

    // A point mass off the axis at (x, y, 0) gives I[0,1] = -m x y about the origin (Ixy = m x y).
    let (m, x, y) = (1.5, -1.2, 0.05);
    let o = placed(Component::new("camera", -x, PointMass::new(m)).with_offset(y, 0.0));
    let i = o.inertia_about(&Vector3::zeros());
    ck(i[(0, 1)], -m * x * y, "point mass I[0,1]");
    ck(i[(1, 0)], -m * x * y, "symmetric");
    ck(i[(0, 0)], m * y * y, "point mass Ixx");
    ck(i[(2, 2)], m * (x * x + y * y), "point mass Izz");
    assert_eq!(i[(0, 2)], 0.0);
    assert_eq!(o.components().ixy_kg_m2, 0.0, "no product about its own CG");
    // About the combined CG, two bodies give the paper's F = Ixy = mu dx dy with the
    // reduced mass mu = m1 m2/(m1 + m2) and dx, dy the offsets between their CGs.
    let f = t.mass_kg * m / (t.mass_kg + m) * (x - t.cg_m.x) * y;
    ck((t + o).components().ixy_kg_m2, f, "paper's F about the combined CG");
    ck((t + o).inertia_cg_kg_m2[(0, 1)], -f, "tensor entry -F");
}

#[test]
fn composition_equals_direct_sum_over_point_cloud() {
    // Composition through the parallel-axis theorem against the definition
    // I_O = sum m (|r|^2 E - r r^T) for random point masses, and rigid motions.
    let mut g = SplitMix(7);
    let mut pts = Vec::new();
    let mut direct = Matrix3::zeros();
    for _ in 0..50 {
        let r = Vector3::new(-3.0 * g.next_f64(), g.next_f64() - 0.5, g.next_f64() - 0.5);
        let m = 0.1 + g.next_f64();
        direct += (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * m;
        pts.push(MassProperties::point(m, r));
    }
    let total = MassProperties::combine(&pts);
    let about_o = total.inertia_about(&Vector3::zeros());
    close_m(&about_o, &direct, 1e-13, "parallel axis vs direct sum");
    // Roll then recombine = rotate the combined tensor; translation leaves I_cg alone.
    let rolled: MassProperties = pts.iter().map(|q| q.rolled(0.7)).sum();
    let r = roll_matrix(0.7);
    let want = r * total.inertia_cg_kg_m2 * r.transpose();
    close_m(&rolled.inertia_cg_kg_m2, &want, 1e-13, "roll");
    let moved = total.translated(&Vector3::new(-1.0, 0.2, 0.0));
    assert_eq!(moved.inertia_cg_kg_m2, total.inertia_cg_kg_m2);
    close(moved.cg_station_m(), total.cg_station_m() + 1.0, 1e-14, "station");
}

#[test]
fn vehicle_budget_lists_components_in_order() {
    let glass = Materials::new().fill(&p("body.material"), "fiberglass").unwrap();
    let nose = NoseCone::shell(NoseProfile::TangentOgive, 0.8, 0.1, 0.003, glass);
    let mut fin = test_fin();
    fin.body_radius_m = 0.1;
    let v = Vehicle::new()
        .with(Component::new("nose", 0.0, nose))
        .with(Component::new("body", 0.8, Cylinder::tube(3.2, 0.1, 0.097, glass)))
        .with(Component::new("fins", 3.6, FinSet::new(fin, 4, 0.0)))
        .with(Component::new("payload", 0.6, PointMass::new(1.0)));
    let b = v.budget().unwrap();
    let names: Vec<&str> = b.lines.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, ["nose", "body", "fins", "payload"]);
    ck(b.lines[1].cg_station_m, 0.8 + 1.6, "body CG station");
    let body_mass = 1850.0 * PI * (0.01 - 0.097f64.powi(2)) * 3.2;
    ck(b.lines[1].mass_kg, body_mass, "body mass");
    ck(b.lines[3].cg_station_m, 0.6, "payload station");
    let sum: f64 = b.lines.iter().map(|l| l.mass_kg).sum();
    close(b.total.mass_kg, sum, 1e-14, "total mass");
    let moment: f64 = b.lines.iter().map(|l| l.mass_kg * l.cg_station_m).sum();
    close(b.total.cg_station_m(), moment / sum, 1e-13, "total CG");
}

// ------------------------------------------------------------- propellant

fn dry_vehicle() -> MassProperties {
    let nose = NoseCone::solid(NoseProfile::VON_KARMAN, 0.6, 0.1, Fill::mass(3.0));
    let body = Cylinder::tube(3.4, 0.1, 0.096, rho(1850.0));
    let v = Vehicle::new()
        .with(Component::new("nose", 0.0, nose))
        .with(Component::new("body", 0.6, body))
        .with(Component::new("payload", 0.4, PointMass::new(4.0)));
    v.mass_properties().unwrap()
}

fn grain() -> FuelGrain {
    let paraffin = Materials::new().density_kg_m3("paraffin").unwrap();
    FuelGrain::new(3.0, 0.5, 0.06, paraffin)
}

fn tank() -> OxidizerTank {
    OxidizerTank::new(1.6, 1.2, 0.09)
}

#[test]
fn fuel_grain_mass_and_cg_follow_the_port() {
    let (g, dry) = (grain(), dry_vehicle());
    let (big_r, l, r) = (0.06, 0.5, 0.02);
    let s = g.state("motor.grain", r, 0.0).unwrap().props;
    // Hollow cylinder: m = rho V, textbook Ixx = m (R^2 + r^2)/2, Iyy = m (3 (R^2 + r^2) + L^2)/12.
    let (m, sq) = (924.0 * PI * (big_r * big_r - r * r) * l, big_r * big_r + r * r);
    ck(s.mass_kg, m, "grain mass = rho V");
    ck(ixx(&s), m * sq / 2.0, "grain Ixx");
    ck(iyy(&s), m * (3.0 * sq + l * l) / 12.0, "grain Iyy");
    ck(s.cg_station_m(), 3.25, "grain CG mid-length");
    let port = g.port_radius_for_mass_m("motor.grain", m).unwrap();
    ck(port, r, "port radius from mass");
    // The grain is aft of the vehicle CG: as the port grows the vehicle CG moves forward.
    assert!(dry.cg_station_m() < 3.25);
    let mut last = f64::INFINITY;
    for k in 0..=6 {
        let port = 0.01 * k as f64;
        let station = (dry + g.state("g", port, 0.0).unwrap().props).cg_station_m();
        assert!(station < last, "CG station {station} at port {port}");
        last = station;
    }
    // Burnt out: no mass, and the vehicle is the dry vehicle.
    let out = g.state("g", big_r, 0.0).unwrap().props;
    assert_eq!(out.mass_kg, 0.0);
    let with = dry + out;
    close(with.cg_m.x, dry.cg_m.x, 1e-14, "burnt-out CG");
    close_m(&with.inertia_cg_kg_m2, &dry.inertia_cg_kg_m2, 1e-14, "burnt-out I");
}

#[test]
fn oxidizer_tank_mass_and_cg_follow_the_liquid() {
    let (t, dry) = (tank(), dry_vehicle());
    let (rho_l, rho_v, a, l) = (790.0, 160.0, 0.09, 1.2);
    let area = PI * a * a;
    let at = |ml: f64, mv: f64| t.state("tank", &TankContents::new(ml, mv, rho_l)).unwrap();
    let with_vapour = |ml: f64| at(ml, t.vapour_mass_kg(ml, rho_l, rho_v)).props;
    // Hand calculation at 12 kg of liquid: h = 12/(790 A); liquid CG at station 2.8 - h/2,
    // vapour rho_v A (L - h) at station 1.6 + (L - h)/2.
    let s = with_vapour(12.0);
    let h = 12.0 / (rho_l * area);
    let mv = rho_v * area * (l - h);
    ck(s.mass_kg, 12.0 + mv, "tank mass = rho_l V_l + rho_v V_v");
    let station = (12.0 * (2.8 - h / 2.0) + mv * (1.6 + (l - h) / 2.0)) / (12.0 + mv);
    ck(s.cg_station_m(), station, "tank CG");
    // Liquid only: draining moves the CG aft monotonically (the column shortens
    // against the aft end).
    let mut last = f64::NEG_INFINITY;
    for k in (1..=8).rev() {
        let st = at(3.0 * k as f64, 0.0).props.cg_station_m();
        assert!(st > last, "contents CG station {st} not aft of {last}");
        last = st;
    }
    // With vapour, the CG height above the aft end is c(h) = (a h^2 + b L)/(2 (a h + b)),
    // a = rho_l - rho_v, b = rho_v L (moments of two uniform slugs): aft while h > h*,
    // then forward again toward L/2 (an all-vapour tank).
    let (ca, cb) = (rho_l - rho_v, rho_v * l);
    let c_of = |h: f64| (ca * h * h + cb * l) / (2.0 * (ca * h + cb));
    let h_star = ((cb * cb + ca * cb * l).sqrt() - cb) / ca;
    for frac in [0.95, 0.7, 0.5, h_star / l, 0.2, 0.05, 0.0] {
        let st = with_vapour(frac * rho_l * area * l).cg_station_m();
        ck(st, 2.8 - c_of(frac * l), "contents CG with vapour");
    }
    let st = |h: f64| with_vapour(h * rho_l * area).cg_station_m();
    assert!(st(h_star) > st(h_star + 0.05) && st(h_star) > st(h_star - 0.05));
    // Empty: no mass, and the vehicle is the dry vehicle.
    let empty = at(0.0, 0.0).props;
    assert_eq!(empty.mass_kg, 0.0);
    let with = dry + empty;
    close(with.cg_m.x, dry.cg_m.x, 1e-14, "empty-tank CG");
    close_m(&with.inertia_cg_kg_m2, &dry.inertia_cg_kg_m2, 1e-14, "empty-tank I");
}

#[test]
fn inertia_rates_match_finite_differences() {
    // Motor state as a function of time around t = 0: port radius, liquid and vapour
    // masses and liquid density all varying linearly.
    let (g, t, dry) = (grain(), tank(), dry_vehicle());
    let (r0, rdot) = (0.03, 8e-4);
    let contents = |time: f64| {
        let c = TankContents::new(15.0 - 1.5 * time, 2.0 + 0.1 * time, 790.0 - 2.0 * time);
        c.with_rates(-1.5, 0.1, -2.0)
    };
    let grain_at = |time: f64| g.state("g", r0 + rdot * time, rdot).unwrap();
    let tank_at = |time: f64| t.state("t", &contents(time)).unwrap();
    let total_at = |time: f64| MassState::constant(dry) + grain_at(time) + tank_at(time);
    // Central differences: truncation ~ (dt/T)^2 ~ 1e-10 and rounding ~ 1e-16 I/dt
    // ~ 1e-11 relative to the rates, so 1e-6 relative to the largest rate is safe.
    let dt = 1e-4;
    let o = Vector3::new(-1.0, 0.0, 0.0);
    let cases: [(&str, &dyn Fn(f64) -> MassState); 3] =
        [("grain", &grain_at), ("tank", &tank_at), ("vehicle", &total_at)];
    for (what, f) in cases {
        let (a, b, s) = (f(-dt).props, f(dt).props, f(0.0));
        let fd_i = (b.inertia_cg_kg_m2 - a.inertia_cg_kg_m2) / (2.0 * dt);
        close_m(&s.inertia_rate_kg_m2_s, &fd_i, 1e-6, what);
        let fd_m = (b.mass_kg - a.mass_kg) / (2.0 * dt);
        close(s.mass_rate_kg_s, fd_m, 1e-8, "mass rate");
        let fd_c = (b.cg_m - a.cg_m) / (2.0 * dt);
        assert!((s.cg_rate_m_s - fd_c).norm() <= 1e-6 * fd_c.norm().max(1e-9), "{what}");
        // Rate about a point fixed in the body.
        let fd_o = (b.inertia_about(&o) - a.inertia_about(&o)) / (2.0 * dt);
        close_m(&s.inertia_rate_about(&o), &fd_o, 1e-6, what);
    }
    assert!(grain_at(0.0).inertia_rate_kg_m2_s[(0, 0)] < 0.0);
    assert!(tank_at(0.0).cg_rate_m_s.x < 0.0, "draining: the tank CG moves aft");
}

// ------------------------------------------------------------- bad input

fn err_of<T: std::fmt::Debug>(r: sdps_core::SdpsResult<T>) -> String {
    r.expect_err("expected an error").to_string()
}

/// The error of a one-component vehicle; must start with `vehicle.components.<prefix>`.
fn bad(c: Component, prefix: &str) {
    let e = err_of(Vehicle::new().with(c).mass_properties());
    assert!(e.starts_with(&p(prefix)), "{e}");
}

#[test]
fn bad_input_names_component_and_field() {
    let glass = rho(1850.0);
    let one = |c: Component| err_of(Vehicle::new().with(c).mass_properties());
    let nose = NoseCone::solid(NoseProfile::TangentOgive, -1.0, 0.1, glass);
    let want = "vehicle.components.nose.length_m = -1: expected a finite number > 0";
    assert_eq!(one(Component::new("nose", 0.0, nose)), want);
    let tube = Cylinder::tube(1.0, 0.1, 0.1, glass);
    let want = "vehicle.components.body.inner_radius_m = 0.1: expected a radius < outer_radius_m (0.1)";
    assert_eq!(one(Component::new("body", 0.8, tube)), want);
    let rod = Cylinder::solid(1.0, 0.1, rho(0.0));
    let want = "vehicle.components.body.density_kg_m3 = 0: expected a finite number > 0";
    assert_eq!(one(Component::new("body", 0.8, rod)), want);
    let rod = Cylinder::solid(1.0, 0.1, glass);
    let want = "vehicle.components.body.position_m = NaN: expected a finite number";
    assert_eq!(one(Component::new("body", f64::NAN, rod)), want);
    let m = err_of(Materials::new().fill(&p("fins.material"), "unobtainium"));
    let want = "vehicle.components.fins.material = \"unobtainium\": expected a known material (";
    assert!(
        m.starts_with(want) && m.contains("fiberglass") && m.contains("paraffin"),
        "{m}"
    );

    let mut fin = test_fin();
    fin.span_m = 0.0;
    bad(Component::new("fins", 3.0, FinSet::new(fin, 4, 0.0)), "fins.span_m = 0");
    let none = FinSet::new(test_fin(), 0, 0.0);
    bad(Component::new("fins", 3.0, none), "fins.count = 0");
    let stubby = NoseCone::solid(NoseProfile::TangentOgive, 0.05, 0.1, glass);
    bad(Component::new("nose", 0.0, stubby), "nose.length_m = 0.05: expected");
    let haack = NoseCone::solid(NoseProfile::Haack { c: 0.5 }, 0.5, 0.1, glass);
    bad(Component::new("nose", 0.0, haack), "nose.profile.c = 0.5");
    let shell = NoseCone::shell(NoseProfile::Elliptical, 0.5, 0.1, -0.002, glass);
    bad(Component::new("nose", 0.0, shell), "nose.wall_m = -0.002");
    let point = Frustum::solid(0.3, 0.0, 0.0, glass);
    bad(Component::new("tail", 0.0, point), "tail.aft_radius_m = 0");
    // Ixx > Iyy + Izz is not a body.
    let bad_i = PointMass::with_inertia(1.0, InertiaComponents::principal(3.0, 1.0, 1.0));
    bad(Component::new("avionics", 1.0, bad_i), "avionics.inertia_kg_m2 = ");
    let negative = PointMass::new(-2.0);
    bad(Component::new("ballast", 1.0, negative), "ballast.mass_kg = -2");
    let canopy = HemisphericalShell::new(f64::INFINITY, 1.0);
    bad(Component::new("main", 1.0, canopy), "main.diameter_m = inf");
    // Duplicate names would make key paths ambiguous.
    let dup = Vehicle::new()
        .with(Component::new("body", 0.0, PointMass::new(1.0)))
        .with(Component::new("body", 1.0, PointMass::new(1.0)));
    let e = err_of(dup.mass_properties());
    assert!(e.starts_with("vehicle.components[1].name = \"body\""), "{e}");

    // Propellant.
    let (g, t) = (grain(), tank());
    let e = err_of(g.state("motor.grain", 0.07, 0.0));
    assert!(e.starts_with("motor.grain.port_radius_m = 0.07: expected"), "{e}");
    let e = err_of(g.state("motor.grain", 0.02, f64::NAN));
    assert!(e.starts_with("motor.grain.port_radius_rate_m_s = NaN"), "{e}");
    let e = err_of(t.state("motor.tank", &TankContents::new(100.0, 0.0, 790.0)));
    assert!(
        e.starts_with("motor.tank.liquid_mass_kg = 100: expected at most"),
        "{e}"
    );
    let full = TankContents::new(t.volume_m3() * 790.0, 0.1, 790.0);
    let e = err_of(t.state("motor.tank", &full));
    assert!(e.starts_with("motor.tank.vapour_mass_kg = 0.1"), "{e}");
    let e = err_of(t.state("motor.tank", &TankContents::new(1.0, 0.0, 0.0)));
    assert!(e.starts_with("motor.tank.liquid_density_kg_m3 = 0"), "{e}");
}

#[test]
fn materials_registry() {
    let mut m = Materials::new();
    let d = |m: &Materials, name: &str| m.density_kg_m3(name).unwrap();
    assert_eq!(d(&m, "aluminium"), 2700.0);
    assert_eq!(d(&m, "Aluminum"), 2700.0);
    assert_eq!(d(&m, "G10"), 1850.0);
    assert_eq!(d(&m, "Kraft Phenolic"), 950.0);
    assert_eq!(d(&m, "paraffin"), 924.0, "the CEA card's rho = .924");
    for (name, density) in DEFAULT_MATERIALS {
        assert_eq!(d(&m, name), *density);
    }
    m.insert("Rohacell 51", 52.0).unwrap();
    assert_eq!(d(&m, "rohacell_51"), 52.0);
    assert!(m.names().contains(&"rohacell_51"));
    let e = err_of(m.insert("lead", -1.0));
    assert!(e.starts_with("materials.lead.density_kg_m3 = -1"), "{e}");
    assert!(err_of(m.density_kg_m3("lead")).starts_with("material = \"lead\""));
}
