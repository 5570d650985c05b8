//! Fin planforms (the outline of one fin in its own plane) and their exact
//! integrals, shared by the mass model (a fin is a plate of its planform) and
//! the aerodynamics estimate (MAC, sweep, roll integrals).
//!
//! Coordinates: x aft of the root leading edge, y outward from the root (the
//! body surface), m. The chord c(y) is the length of the fin's cross-section
//! at height y, x_LE(y) and x_TE(y) its fore- and aftmost points.
//!
//! - Trapezoid: the closed forms of Niskanen (M.Sc. thesis 2009, "N09",
//!   eqs. 3.30-3.34 for the MAC; eq. 3.70 for the roll integral) and the
//!   polynomial moments of [`TrapezoidalFin`](super::TrapezoidalFin).
//! - Ellipse (OpenRocket's elliptical fin: a half ellipse of semi-axes c_r/2
//!   along x, centred on the root mid-chord, and s along y): c(y) =
//!   c_r sqrt(1 - (y/s)^2); every integral in closed form (below; the roll
//!   integral is N09's C_r (pi/4 r^2 s + 2/3 r s^2 + pi/16 s^3)).
//! - Free-form polygon: cut into strips between consecutive vertex heights.
//!   Within a strip every edge that crosses it is a straight line x(y), so
//!   x_LE, x_TE and c are linear in y and every integrand below is a
//!   polynomial of degree <= 3; Simpson's rule is exact for those, which
//!   makes the polygon's integrals exact (no sampling error, unlike the
//!   48-strip sums of OpenRocket's FinSetCalc).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::error::{SdpsError, SdpsResult};

use super::mass::{field, finite, non_negative, positive};

/// The outline of one fin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FinPlanform {
    /// A trapezoid: root chord on the body, a tip chord parallel to it `span_m`
    /// out, its leading edge `sweep_m` aft of the root leading edge.
    Trapezoidal {
        root_chord_m: f64,
        tip_chord_m: f64,
        span_m: f64,
        sweep_m: f64,
    },
    /// A half ellipse on the root chord (OpenRocket's elliptical fin set).
    Elliptical { root_chord_m: f64, span_m: f64 },
    /// A polygon through `points_m` ([x, y] pairs) starting at the root
    /// leading edge [0, 0] and ending on the root (y = 0) at the root trailing
    /// edge; the root closes it (OpenRocket's free-form fin set).
    FreeForm { points_m: Vec<[f64; 2]> },
}

/// The integrals of one fin's planform. The MAC and the sweep follow N09
/// §3.2.2: the MAC length is (1/A) int c^2 dy, its leading edge (1/A) int
/// x_LE c dy, its spanwise position Y_MAC (1/A) int y c dy; the mid-chord
/// sweep is the span average of the local sweep of the mid-chord line (N09's
/// definition for free-form fins, equal to the natural angle for a trapezoid
/// and an ellipse).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanformIntegrals {
    pub area_m2: f64,
    pub span_m: f64,
    pub root_chord_m: f64,
    /// Mean aerodynamic chord, m.
    pub mac_length_m: f64,
    /// Leading edge of the MAC, m aft of the root leading edge.
    pub mac_leading_edge_m: f64,
    /// Spanwise position of the MAC (Y_MAC), m from the root.
    pub mac_span_position_m: f64,
    /// cos of the mid-chord sweep (span average for a polygon).
    pub cos_mid_chord_sweep: f64,
    /// The span average of cos^2(Gamma_LE): (1/s) int cos^2 dy, the share of
    /// the leading edge's frontal length the crossflow principle keeps (N09 eq. 3.91).
    pub leading_edge_cos2_mean: f64,
    /// Chordwise station of the planform centroid, (1/A) int int x dA, m aft
    /// of the root leading edge.
    pub centroid_x_m: f64,
    /// int int x dA, int int y dA, m^3.
    pub first_x_m3: f64,
    pub first_y_m3: f64,
    /// int int x^2 dA, int int y^2 dA, int int x y dA, m^4.
    pub second_x_m4: f64,
    pub second_y_m4: f64,
    pub product_xy_m4: f64,
    /// The fore- and aftmost stations of the outline, m aft of the root leading edge.
    pub x_min_m: f64,
    pub x_max_m: f64,
}

impl PlanformIntegrals {
    /// Aspect ratio 2 s^2 / A (N09 §3.2.2).
    pub fn aspect_ratio(&self) -> f64 {
        2.0 * self.span_m * self.span_m / self.area_m2
    }

    /// int c (r + y)^2 dy = r^2 A + 2 r int y c dy + int y^2 c dy: the strip
    /// integral of the roll damping (N09 eq. 3.69) for a root at radius r
    /// (see [`FinPlanform::roll_integral_m5`] for the closed forms).
    pub fn roll_integral_m5(&self, root_radius_m: f64) -> f64 {
        let r = root_radius_m;
        r * r * self.area_m2 + 2.0 * r * self.first_y_m3 + self.second_y_m4
    }
}

/// The trapezoid's polynomial moments (see [`FinPlanform::integrals`]): the
/// leading edge is x = beta y and the trailing edge x = c_r + alpha y (beta =
/// sweep/s, alpha = (sweep + c_t - c_r)/s), so each moment is a polynomial
/// integral over y in [0, s]: int x dA = 1/2 int (te^2 - le^2) dy, int x^2 dA =
/// 1/3 int (te^3 - le^3) dy, int x y dA = 1/2 int y (te^2 - le^2) dy.
pub(crate) struct TrapezoidMoments {
    pub area: f64,
    pub x: f64,
    pub y: f64,
    pub xx: f64,
    pub yy: f64,
    pub xy: f64,
}

pub(crate) fn trapezoid_moments(cr: f64, ct: f64, b: f64, sweep: f64) -> TrapezoidMoments {
    let beta = sweep / b;
    let alpha = (sweep + ct - cr) / b;
    let (b2, b3, b4) = (b * b, b * b * b, b * b * b * b);
    TrapezoidMoments {
        area: b * (cr + ct) / 2.0,
        y: b2 * (cr + 2.0 * ct) / 6.0,
        yy: b3 * (cr + 3.0 * ct) / 12.0,
        x: 0.5 * (cr * cr * b + cr * alpha * b2 + (alpha * alpha - beta * beta) * b3 / 3.0),
        xx: (cr.powi(3) * b
            + 1.5 * cr * cr * alpha * b2
            + cr * alpha * alpha * b3
            + (alpha.powi(3) - beta.powi(3)) * b4 / 4.0)
            / 3.0,
        xy: 0.5 * (cr * cr * b2 / 2.0 + 2.0 * cr * alpha * b3 / 3.0 + (alpha * alpha - beta * beta) * b4 / 4.0),
    }
}

/// int_0^1 (1 - u^2) / (1 - k u^2) du, k = 1 - a^2: the span average of
/// cos^2 of the leading-edge angle of an ellipse whose x semi-axis is a times
/// its span (dx_LE/dy = a u / sqrt(1 - u^2), cos^2 = 1/(1 + (dx/dy)^2)).
/// (1 - u^2)/(1 - k u^2) = 1/k + (1 - 1/k)/(1 - k u^2), and int_0^1 du/(1 - k u^2)
/// is atanh(sqrt k)/sqrt k (k > 0) or atan(sqrt -k)/sqrt -k (k < 0); near k = 0
/// the series sum_n 2 k^n / ((2n + 1)(2n + 3)) avoids the cancellation.
pub(crate) fn ellipse_leading_edge_cos2(a: f64) -> f64 {
    let k = 1.0 - a * a;
    if k.abs() < 0.5 {
        let mut sum = 0.0;
        let mut kn = 1.0;
        for n in 0..80 {
            let nf = n as f64;
            sum += 2.0 * kn / ((2.0 * nf + 1.0) * (2.0 * nf + 3.0));
            kn *= k;
        }
        return sum;
    }
    let f = if k > 0.0 {
        k.sqrt().atanh() / k.sqrt()
    } else {
        (-k).sqrt().atan() / (-k).sqrt()
    };
    1.0 / k + (1.0 - 1.0 / k) * f
}

impl FinPlanform {
    /// Root chord, m.
    pub fn root_chord_m(&self) -> f64 {
        match self {
            FinPlanform::Trapezoidal { root_chord_m, .. } | FinPlanform::Elliptical { root_chord_m, .. } => {
                *root_chord_m
            }
            FinPlanform::FreeForm { points_m } => points_m.last().map_or(0.0, |p| p[0]),
        }
    }

    /// Span from the root to the tip, m.
    pub fn span_m(&self) -> f64 {
        match self {
            FinPlanform::Trapezoidal { span_m, .. } | FinPlanform::Elliptical { span_m, .. } => *span_m,
            FinPlanform::FreeForm { points_m } => points_m.iter().map(|p| p[1]).fold(0.0, f64::max),
        }
    }

    /// Checks the dimensions; errors name `path.<field>` (`path.points_m[i]` for a polygon).
    pub fn validate(&self, path: &str) -> SdpsResult<()> {
        match self {
            FinPlanform::Trapezoidal {
                root_chord_m,
                tip_chord_m,
                span_m,
                sweep_m,
            } => {
                positive(path, "root_chord_m", *root_chord_m)?;
                non_negative(path, "tip_chord_m", *tip_chord_m)?;
                positive(path, "span_m", *span_m)?;
                finite(path, "sweep_m", *sweep_m)?;
            }
            FinPlanform::Elliptical { root_chord_m, span_m } => {
                positive(path, "root_chord_m", *root_chord_m)?;
                positive(path, "span_m", *span_m)?;
            }
            FinPlanform::FreeForm { points_m } => validate_polygon(&field(path, "points_m"), points_m)?,
        }
        Ok(())
    }

    /// The exact integrals of the planform (see the module docs). Call
    /// [`FinPlanform::validate`] first: a degenerate outline gives NaN.
    pub fn integrals(&self) -> PlanformIntegrals {
        match self {
            FinPlanform::Trapezoidal {
                root_chord_m: cr,
                tip_chord_m: ct,
                span_m: s,
                sweep_m: xt,
            } => {
                let (cr, ct, s, xt) = (*cr, *ct, *s, *xt);
                let m = trapezoid_moments(cr, ct, s, xt);
                let le = xt.atan2(s).cos();
                PlanformIntegrals {
                    area_m2: s * (cr + ct) / 2.0,
                    span_m: s,
                    root_chord_m: cr,
                    // N09 eqs. 3.30-3.34.
                    mac_length_m: 2.0 / 3.0 * (cr + ct - cr * ct / (cr + ct)),
                    mac_leading_edge_m: xt * (cr + 2.0 * ct) / (3.0 * (cr + ct)),
                    mac_span_position_m: s / 3.0 * (cr + 2.0 * ct) / (cr + ct),
                    cos_mid_chord_sweep: (xt + ct / 2.0 - cr / 2.0).atan2(s).cos(),
                    leading_edge_cos2_mean: le.powi(2),
                    centroid_x_m: (cr * cr + cr * ct + ct * ct + xt * (cr + 2.0 * ct)) / (3.0 * (cr + ct)),
                    first_x_m3: m.x,
                    first_y_m3: m.y,
                    second_x_m4: m.xx,
                    second_y_m4: m.yy,
                    product_xy_m4: m.xy,
                    x_min_m: 0.0f64.min(xt),
                    x_max_m: cr.max(xt + ct),
                }
            }
            FinPlanform::Elliptical {
                root_chord_m: cr,
                span_m: s,
            } => {
                let (cr, s) = (*cr, *s);
                let area = PI * cr * s / 4.0;
                // (1/A) int c^2 dy = cr^2 (2 s / 3) / A = 8 cr / (3 pi).
                let mac = 8.0 * cr / (3.0 * PI);
                PlanformIntegrals {
                    area_m2: area,
                    span_m: s,
                    root_chord_m: cr,
                    mac_length_m: mac,
                    // x_LE = (cr - c)/2: (1/A) int x_LE c dy = cr/2 - MAC/2.
                    mac_leading_edge_m: cr / 2.0 - mac / 2.0,
                    // (1/A) int y c dy = (cr s^2 / 3) / A = 4 s / (3 pi).
                    mac_span_position_m: 4.0 * s / (3.0 * PI),
                    // The mid-chord line x = cr/2 is straight and unswept.
                    cos_mid_chord_sweep: 1.0,
                    leading_edge_cos2_mean: ellipse_leading_edge_cos2(cr / (2.0 * s)),
                    centroid_x_m: cr / 2.0,
                    first_x_m3: cr / 2.0 * area,
                    first_y_m3: cr * s * s / 3.0,
                    // int int (x - cr/2)^2 dA = pi (cr/2)^3 s / 8; plus (cr/2)^2 A.
                    second_x_m4: 5.0 * PI * cr.powi(3) * s / 64.0,
                    second_y_m4: PI * cr * s.powi(3) / 16.0,
                    product_xy_m4: cr * cr * s * s / 6.0,
                    x_min_m: 0.0,
                    x_max_m: cr,
                }
            }
            FinPlanform::FreeForm { points_m } => polygon_integrals(points_m),
        }
    }

    /// int c (r + y)^2 dy for a root at radius r (N09 eq. 3.70): the
    /// trapezoid's (c_r + c_t)/2 r^2 s + (c_r + 2 c_t)/3 r s^2 + (c_r + 3 c_t)/12 s^3,
    /// the ellipse's c_r (pi/4 r^2 s + 2/3 r s^2 + pi/16 s^3), a polygon's from
    /// its exact moments.
    pub fn roll_integral_m5(&self, r: f64) -> f64 {
        match self {
            FinPlanform::Trapezoidal {
                root_chord_m: cr,
                tip_chord_m: ct,
                span_m: s,
                ..
            } => (cr + ct) / 2.0 * r * r * s + (cr + 2.0 * ct) / 3.0 * r * s * s + (cr + 3.0 * ct) / 12.0 * s.powi(3),
            FinPlanform::Elliptical {
                root_chord_m: cr,
                span_m: s,
            } => cr * (PI / 4.0 * r * r * s + 2.0 / 3.0 * r * s * s + PI / 16.0 * s.powi(3)),
            FinPlanform::FreeForm { .. } => self.integrals().roll_integral_m5(r),
        }
    }

    /// The outline as a closed list of points (the ellipse sampled every
    /// 5 deg), for drawing.
    pub fn outline_m(&self) -> Vec<[f64; 2]> {
        match self {
            FinPlanform::Trapezoidal {
                root_chord_m,
                tip_chord_m,
                span_m,
                sweep_m,
            } => vec![
                [0.0, 0.0],
                [*sweep_m, *span_m],
                [sweep_m + tip_chord_m, *span_m],
                [*root_chord_m, 0.0],
            ],
            FinPlanform::Elliptical { root_chord_m, span_m } => (0..=36)
                .map(|i| {
                    let t = PI * i as f64 / 36.0;
                    [root_chord_m * (1.0 - t.cos()) / 2.0, span_m * t.sin()]
                })
                .collect(),
            FinPlanform::FreeForm { points_m } => points_m.clone(),
        }
    }
}

/// A free-form outline: at least three finite points, the first [0, 0], the
/// last on the root (y = 0) aft of it, every other point above the root
/// (y > 0), and edges that do not cross or touch (a simple polygon).
fn validate_polygon(key: &str, points: &[[f64; 2]]) -> SdpsResult<()> {
    let show = |p: &[f64; 2]| format!("[{}, {}]", p[0], p[1]);
    if points.len() < 3 {
        return Err(SdpsError::invalid(
            key,
            format!("{} points", points.len()),
            "at least three [x, y] points",
        ));
    }
    for (i, p) in points.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(SdpsError::invalid(format!("{key}[{i}]"), show(p), "finite numbers"));
        }
    }
    let n = points.len();
    if points[0] != [0.0, 0.0] {
        return Err(SdpsError::invalid(
            format!("{key}[0]"),
            show(&points[0]),
            "[0, 0]: the root leading edge",
        ));
    }
    let last = points[n - 1];
    if !(last[1] == 0.0 && last[0] > 0.0) {
        return Err(SdpsError::invalid(
            format!("{key}[{}]", n - 1),
            show(&last),
            "[c_r, 0] with c_r > 0: the root trailing edge",
        ));
    }
    for (i, p) in points.iter().enumerate().take(n - 1).skip(1) {
        if p[1] <= 0.0 {
            return Err(SdpsError::invalid(
                format!("{key}[{i}]"),
                show(p),
                "a point above the root (y > 0); only the first and last points lie on it",
            ));
        }
    }
    // Edges i -> i+1, the root n-1 -> 0 closing the outline.
    let edge = |i: usize| (points[i], points[(i + 1) % n]);
    for i in 0..n {
        for j in i + 1..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            let (a, b) = edge(i);
            let (c, d) = edge(j);
            if !adjacent && segments_meet(a, b, c, d) {
                return Err(SdpsError::invalid(
                    format!("{key}[{j}]"),
                    show(&c),
                    format!(
                        "an outline that does not cross itself (edge {}-{} meets edge {}-{})",
                        i,
                        (i + 1) % n,
                        j,
                        (j + 1) % n
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// True when the closed segments ab and cd share a point.
fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let cross = |o: [f64; 2], p: [f64; 2], q: [f64; 2]| (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0]);
    let on = |o: [f64; 2], p: [f64; 2], q: [f64; 2]| {
        q[0] >= o[0].min(p[0]) && q[0] <= o[0].max(p[0]) && q[1] >= o[1].min(p[1]) && q[1] <= o[1].max(p[1])
    };
    let (d1, d2, d3, d4) = (cross(c, d, a), cross(c, d, b), cross(a, b, c), cross(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    (d1 == 0.0 && on(c, d, a)) || (d2 == 0.0 && on(c, d, b)) || (d3 == 0.0 && on(a, b, c)) || (d4 == 0.0 && on(a, b, d))
}

/// The integrals of a simple polygon by exact strip integration (module docs).
fn polygon_integrals(points: &[[f64; 2]]) -> PlanformIntegrals {
    let n = points.len();
    let mut levels: Vec<f64> = points.iter().map(|p| p[1]).collect();
    levels.sort_by(f64::total_cmp);
    levels.dedup();
    let (mut area, mut c2, mut le_c, mut yc, mut y2c, mut x1, mut x2, mut xy) =
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut cos_mid, mut le_cos2) = (0.0, 0.0);
    for w in levels.windows(2) {
        let (ya, yb) = (w[0], w[1]);
        let ym = 0.5 * (ya + yb);
        // The edges crossing this strip, each as x at (ya, ym, yb), sorted fore to aft.
        let mut lines: Vec<[f64; 3]> = (0..n)
            .filter_map(|i| {
                let (p, q) = (points[i], points[(i + 1) % n]);
                let (lo, hi) = if p[1] < q[1] { (p, q) } else { (q, p) };
                (lo[1] <= ya && hi[1] >= yb && hi[1] > lo[1]).then(|| {
                    let x_at = |y: f64| lo[0] + (y - lo[1]) * (hi[0] - lo[0]) / (hi[1] - lo[1]);
                    [x_at(ya), x_at(ym), x_at(yb)]
                })
            })
            .collect();
        lines.sort_by(|a, b| a[1].total_cmp(&b[1]));
        let h = yb - ya;
        let mut edge_x = [[0.0; 2]; 3]; // (x_LE, x_TE) at ya, ym, yb
        for (k, (y, weight)) in [(ya, 1.0), (ym, 4.0), (yb, 1.0)].into_iter().enumerate() {
            let xs: Vec<f64> = lines.iter().map(|l| l[k]).collect();
            // Inside the outline between the 1st and 2nd crossing, the 3rd and 4th, ...
            let (mut c, mut s1, mut s2, mut s3) = (0.0, 0.0, 0.0, 0.0);
            for pair in xs.chunks_exact(2) {
                let (a, b) = (pair[0], pair[1]);
                c += b - a;
                s1 += (b * b - a * a) / 2.0;
                s2 += (b * b * b - a * a * a) / 3.0;
            }
            s3 += y * s1;
            let le = xs.first().copied().unwrap_or(0.0);
            edge_x[k] = [le, xs.last().copied().unwrap_or(0.0)];
            let wgt = weight * h / 6.0;
            area += wgt * c;
            c2 += wgt * c * c;
            le_c += wgt * le * c;
            yc += wgt * y * c;
            y2c += wgt * y * y * c;
            x1 += wgt * s1;
            x2 += wgt * s2;
            xy += wgt * s3;
        }
        // The local sweep's cosine h / hypot(h, dx) (hypot: no underflow for tiny strips).
        let mid = |k: usize| 0.5 * (edge_x[k][0] + edge_x[k][1]);
        cos_mid += h * (h / h.hypot(mid(2) - mid(0)));
        let cos_le = h / h.hypot(edge_x[2][0] - edge_x[0][0]);
        le_cos2 += h * cos_le * cos_le;
    }
    let span = levels.last().copied().unwrap_or(0.0);
    PlanformIntegrals {
        area_m2: area,
        span_m: span,
        root_chord_m: points[n - 1][0],
        mac_length_m: c2 / area,
        mac_leading_edge_m: le_c / area,
        mac_span_position_m: yc / area,
        cos_mid_chord_sweep: cos_mid / span,
        leading_edge_cos2_mean: le_cos2 / span,
        centroid_x_m: x1 / area,
        first_x_m3: x1,
        first_y_m3: yc,
        second_x_m4: x2,
        second_y_m4: y2c,
        product_xy_m4: xy,
        x_min_m: points.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
        x_max_m: points.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    /// A trapezoid given as a polygon has the trapezoid's integrals (both are
    /// exact: the strip integration of a polygon has no sampling error), to
    /// rounding (1e-13 relative: a few operations on numbers of order 1).
    #[test]
    fn polygon_of_a_trapezoid_is_the_trapezoid() {
        let (cr, ct, s, xt) = (0.3, 0.12, 0.15, 0.2);
        let t = FinPlanform::Trapezoidal {
            root_chord_m: cr,
            tip_chord_m: ct,
            span_m: s,
            sweep_m: xt,
        };
        let p = FinPlanform::FreeForm {
            points_m: t.outline_m(),
        };
        p.validate("fin").unwrap();
        let (a, b) = (t.integrals(), p.integrals());
        for (name, x, y) in [
            ("area", a.area_m2, b.area_m2),
            ("mac", a.mac_length_m, b.mac_length_m),
            ("mac_le", a.mac_leading_edge_m, b.mac_leading_edge_m),
            ("y_mac", a.mac_span_position_m, b.mac_span_position_m),
            ("cos_mid", a.cos_mid_chord_sweep, b.cos_mid_chord_sweep),
            ("le_cos2", a.leading_edge_cos2_mean, b.leading_edge_cos2_mean),
            ("centroid", a.centroid_x_m, b.centroid_x_m),
            ("x", a.first_x_m3, b.first_x_m3),
            ("y", a.first_y_m3, b.first_y_m3),
            ("xx", a.second_x_m4, b.second_x_m4),
            ("yy", a.second_y_m4, b.second_y_m4),
            ("xy", a.product_xy_m4, b.product_xy_m4),
            ("roll", t.roll_integral_m5(0.05), p.roll_integral_m5(0.05)),
            ("roll moments", a.roll_integral_m5(0.05), t.roll_integral_m5(0.05)),
        ] {
            assert!(rel(x, y) < 1e-13, "{name}: {x} vs {y}");
        }
    }

    /// The ellipse's closed forms against a fine midpoint sum of the defining
    /// integrals (c(y) = c_r sqrt(1 - (y/s)^2), x_LE = (c_r - c)/2). The
    /// integrands have a square-root end point at y = s, so the midpoint rule
    /// converges as h^1.5: 2e5 panels give ~1e-7 relative; 1e-6 is asserted.
    #[test]
    fn ellipse_closed_forms_match_their_integrals() {
        let (cr, s) = (0.2, 0.13);
        let e = FinPlanform::Elliptical {
            root_chord_m: cr,
            span_m: s,
        }
        .integrals();
        let n = 200_000;
        let h = s / n as f64;
        let (mut a, mut c2, mut lec, mut yc, mut y2c, mut xx, mut xy, mut lecos) =
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            let y = (i as f64 + 0.5) * h;
            let c = cr * (1.0 - (y / s).powi(2)).sqrt();
            let le = (cr - c) / 2.0;
            let te = le + c;
            a += c * h;
            c2 += c * c * h;
            lec += le * c * h;
            yc += y * c * h;
            y2c += y * y * c * h;
            xx += (te.powi(3) - le.powi(3)) / 3.0 * h;
            xy += y * (te * te - le * le) / 2.0 * h;
            let slope = cr / 2.0 * (y / (s * s)) / (1.0 - (y / s).powi(2)).sqrt();
            lecos += h / (1.0 + slope * slope);
        }
        for (name, closed, sum) in [
            ("area", e.area_m2, a),
            ("mac", e.mac_length_m, c2 / a),
            ("mac_le", e.mac_leading_edge_m, lec / a),
            ("y_mac", e.mac_span_position_m, yc / a),
            ("y", e.first_y_m3, yc),
            ("yy", e.second_y_m4, y2c),
            ("xx", e.second_x_m4, xx),
            ("xy", e.product_xy_m4, xy),
            ("le_cos2", e.leading_edge_cos2_mean, lecos / s),
            ("centroid", e.centroid_x_m, e.first_x_m3 / e.area_m2),
        ] {
            assert!(rel(closed, sum) < 1e-6, "{name}: {closed} vs {sum}");
        }
    }

    /// The series and the closed form of the leading-edge integral agree where
    /// they meet (|k| = 0.5), and its limits: a = 1 (a circle's quarter) gives
    /// 2/3 exactly, a -> 0 (no sweep) gives 1.
    #[test]
    fn ellipse_leading_edge_integral_is_continuous() {
        for a in [
            0.5f64.sqrt() - 1e-12,
            0.5f64.sqrt() + 1e-12,
            1.5f64.sqrt() - 1e-12,
            1.5f64.sqrt() + 1e-12,
        ] {
            let k = 1.0 - a * a;
            let f = if k > 0.0 {
                k.sqrt().atanh() / k.sqrt()
            } else {
                (-k).sqrt().atan() / (-k).sqrt()
            };
            assert!(rel(ellipse_leading_edge_cos2(a), 1.0 / k + (1.0 - 1.0 / k) * f) < 1e-12);
        }
        assert!(rel(ellipse_leading_edge_cos2(1.0), 2.0 / 3.0) < 1e-15);
        assert!(rel(ellipse_leading_edge_cos2(1e-4), 1.0) < 1e-6);
    }

    #[test]
    fn bad_outlines_are_refused_by_point() {
        let bad = |pts: Vec<[f64; 2]>, want: &str| {
            let e = FinPlanform::FreeForm { points_m: pts }
                .validate("vehicle.components.fins")
                .unwrap_err()
                .to_string();
            assert!(e.contains(want), "{e}");
        };
        bad(vec![[0.0, 0.0], [0.1, 0.0]], "points_m = 2 points");
        bad(vec![[0.01, 0.0], [0.1, 0.1], [0.2, 0.0]], "points_m[0] = [0.01, 0]");
        bad(vec![[0.0, 0.0], [0.1, 0.1], [0.2, 0.05]], "points_m[2]");
        bad(vec![[0.0, 0.0], [0.1, -0.1], [0.2, 0.0]], "points_m[1] = [0.1, -0.1]");
        // A bow tie: the edge 1-2 crosses the edge 3-4.
        bad(
            vec![[0.0, 0.0], [0.2, 0.1], [0.0, 0.1], [0.2, 0.05], [0.3, 0.0]],
            "does not cross itself",
        );
        bad(vec![[0.0, 0.0], [f64::NAN, 0.1], [0.2, 0.0]], "points_m[1]");
    }
}
