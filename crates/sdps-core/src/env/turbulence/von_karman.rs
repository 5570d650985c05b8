//! von Karman turbulence through the rational approximations of MIL-HDBK-1797
//! (Appendix A, 4.9.2 discussion; the forms MATLAB's Aerospace Blockset also flies).
//!
//! The von Karman spectra of MIL-F-8785C 3.7.2.1 (one-sided, spatial frequency
//! Omega in rad/m; the lateral form in MIL-F-8785C's convention, MIL-HDBK-1797
//! writing 2 L_v for its L_v):
//! - longitudinal: Phi(Omega) = sigma^2 (2 L / pi) / (1 + (1.339 L Omega)^2)^(5/6)
//! - lateral:      Phi(Omega) = sigma^2 (L / pi) (1 + 8/3 (1.339 L Omega)^2) / (1 + (1.339 L Omega)^2)^(11/6)
//!
//! are irrational, so no finite filter produces them exactly. MIL-HDBK-1797's
//! filters, in the scaled variable s (per scale length), driven by unit white noise:
//! - longitudinal: H(s) = sqrt(2) (1 + 0.25 s) / (1 + 1.357 s + 0.1987 s^2)
//! - lateral:      H(s) = (1 + 2.7478 s + 0.3398 s^2) / (1 + 2.9958 s + 1.9754 s^2 + 0.1539 s^3)
//!
//! give (1 / pi) |H(i Omega L)|^2 within 1.6 % (longitudinal) and 1 % (lateral) of the
//! spectra for Omega L <= 1, and 3.3 % and 4.6 % for Omega L <= 10; above that they
//! fall off as Omega^-2 instead of Omega^-5/3. Their variances are 0.9687 and 0.9623
//! sigma^2 (the missing 3 to 4 % is that short-wavelength tail).
//!
//! # Generation
//! Both denominators have real, distinct roots p_i, so H(s) = sum r_i / (s - p_i)
//! and the process is a sum y = sum r_i x_i of first-order modes x_i' = p_i x_i + w
//! driven by the same white noise w. Their stationary covariance is
//! P_ij = -1 / (p_i + p_j) and a step of d scale lengths is exact: x_i' = e^(p_i d) x_i
//! plus a normal vector of covariance Q_ij = P_ij (1 - e^((p_i + p_j) d)), drawn
//! through its Cholesky factor. The poles and residues below are those of the
//! published coefficients (numpy.roots, scipy.signal.residue), to 1e-8.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// The rational approximation of one von Karman component, in modal form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalFilter<const N: usize> {
    /// Poles p_i of H(s), per scale length (negative).
    pub poles: [f64; N],
    /// Residues r_i of H(s) at the poles.
    pub residues: [f64; N],
}

/// MIL-HDBK-1797's longitudinal approximation sqrt(2) (1 + 0.25 s) / (1 + 1.357 s + 0.1987 s^2).
pub const LONGITUDINAL: ModalFilter<2> = ModalFilter {
    poles: [-0.840_315_43, -5.989_075_61],
    residues: [1.091_938_57, 0.687_394_05],
};

/// MIL-HDBK-1797's lateral approximation
/// (1 + 2.7478 s + 0.3398 s^2) / (1 + 2.9958 s + 1.9754 s^2 + 0.1539 s^3).
pub const LATERAL: ModalFilter<3> = ModalFilter {
    poles: [-0.480_106_21, -1.214_821_16, -11.140_680_17],
    residues: [-0.199_856_86, 1.636_408_84, 0.771_375_24],
};

impl<const N: usize> ModalFilter<N> {
    /// Stationary covariance of the modes, P_ij = -1 / (p_i + p_j).
    fn stationary(&self) -> [[f64; N]; N] {
        let mut p = [[0.0; N]; N];
        for (i, row) in p.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = -1.0 / (self.poles[i] + self.poles[j]);
            }
        }
        p
    }

    /// The variance of the generated process, sum r_i r_j P_ij (unit sigma).
    pub fn variance(&self) -> f64 {
        let p = self.stationary();
        let mut v = 0.0;
        for (ri, row) in self.residues.iter().zip(&p) {
            for (rj, pij) in self.residues.iter().zip(row) {
                v += ri * rj * pij;
            }
        }
        v
    }

    /// (1 / pi) |H(i omega)|^2: the one-sided spectrum the filter produces at
    /// the scaled frequency omega = Omega L.
    pub fn spectrum(&self, omega: f64) -> f64 {
        let (mut re, mut im) = (0.0, 0.0);
        for i in 0..N {
            // r / (i omega - p) = r (-p - i omega) / (p^2 + omega^2)
            let p = self.poles[i];
            let den = p * p + omega * omega;
            re += self.residues[i] * -p / den;
            im += self.residues[i] * -omega / den;
        }
        (re * re + im * im) / std::f64::consts::PI
    }
}

/// Lower-triangular Cholesky factor of a symmetric positive semi-definite
/// matrix; a pivot that rounding leaves at or below zero gives a zero column
/// (the covariance of a short step is nearly rank one).
fn cholesky<const N: usize>(a: &[[f64; N]; N]) -> [[f64; N]; N] {
    let mut l = [[0.0; N]; N];
    for j in 0..N {
        let mut d = a[j][j];
        for v in &l[j][..j] {
            d -= v * v;
        }
        if d <= 1e-300 {
            continue;
        }
        let ljj = d.sqrt();
        l[j][j] = ljj;
        for i in j + 1..N {
            let mut s = a[i][j];
            for (x, y) in l[i][..j].iter().zip(&l[j][..j]) {
                s -= x * y;
            }
            l[i][j] = s / ljj;
        }
    }
    l
}

/// A unit-sigma von Karman component, advanced exactly by steps in scaled distance.
#[derive(Debug, Clone, Copy)]
pub struct VonKarmanProcess<const N: usize> {
    filter: ModalFilter<N>,
    x: [f64; N],
    /// The last step and its transition and noise factor (the step repeats
    /// wherever the scale length is constant, above 2000 ft).
    cached_step: f64,
    decay: [f64; N],
    noise: [[f64; N]; N],
}

/// The longitudinal (vertical) component.
pub type LongitudinalVonKarman = VonKarmanProcess<2>;
/// A lateral (horizontal) component.
pub type LateralVonKarman = VonKarmanProcess<3>;

impl VonKarmanProcess<2> {
    /// The longitudinal process, started from its stationary distribution.
    pub fn longitudinal(rng: &mut ChaCha8Rng) -> Self {
        Self::new(LONGITUDINAL, rng)
    }
}

impl VonKarmanProcess<3> {
    /// A lateral process, started from its stationary distribution.
    pub fn lateral(rng: &mut ChaCha8Rng) -> Self {
        Self::new(LATERAL, rng)
    }
}

impl<const N: usize> VonKarmanProcess<N> {
    /// Starts from the stationary distribution N(0, P).
    pub fn new(filter: ModalFilter<N>, rng: &mut ChaCha8Rng) -> Self {
        let l = cholesky(&filter.stationary());
        let n = normals::<N>(rng);
        VonKarmanProcess {
            filter,
            x: lower_times(&l, &n),
            cached_step: f64::NAN,
            decay: [0.0; N],
            noise: [[0.0; N]; N],
        }
    }

    /// The current value, sum r_i x_i.
    pub fn value(&self) -> f64 {
        self.x.iter().zip(&self.filter.residues).map(|(x, r)| x * r).sum()
    }

    /// Advances by `d` scale lengths.
    pub fn step(&mut self, d: f64, rng: &mut ChaCha8Rng) {
        if d.to_bits() != self.cached_step.to_bits() {
            let p = self.filter.poles;
            let mut q = [[0.0; N]; N];
            for (i, row) in q.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    let s = p[i] + p[j];
                    // P_ij (1 - e^(s d)) = (e^(s d) - 1) / s, through expm1 for short steps.
                    *v = (s * d).exp_m1() / s;
                }
            }
            self.noise = cholesky(&q);
            for (k, pk) in p.iter().enumerate() {
                self.decay[k] = (pk * d).exp();
            }
            self.cached_step = d;
        }
        let n = normals::<N>(rng);
        let kick = lower_times(&self.noise, &n);
        for ((x, decay), k) in self.x.iter_mut().zip(&self.decay).zip(&kick) {
            *x = decay * *x + k;
        }
    }
}

fn normals<const N: usize>(rng: &mut ChaCha8Rng) -> [f64; N] {
    let mut n = [0.0; N];
    for v in n.iter_mut() {
        *v = rng.sample(StandardNormal);
    }
    n
}

fn lower_times<const N: usize>(l: &[[f64; N]; N], n: &[f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for i in 0..N {
        for k in 0..=i {
            out[i] += l[i][k] * n[k];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The transfer functions as published, evaluated directly.
    fn published_longitudinal(w: f64) -> f64 {
        let (nr, ni) = (1.0, 0.25 * w);
        let (dr, di) = (1.0 - 0.1987 * w * w, 1.357 * w);
        2.0 * (nr * nr + ni * ni) / (dr * dr + di * di) / std::f64::consts::PI
    }
    fn published_lateral(w: f64) -> f64 {
        let (nr, ni) = (1.0 - 0.3398 * w * w, 2.7478 * w);
        let (dr, di) = (1.0 - 1.9754 * w * w, 2.9958 * w - 0.1539 * w * w * w);
        (nr * nr + ni * ni) / (dr * dr + di * di) / std::f64::consts::PI
    }

    #[test]
    fn modal_forms_are_the_published_filters() {
        // The poles and residues are rounded to 1e-8: the spectra agree to 1e-7.
        for &w in &[0.0, 0.01, 0.3, 1.0, 3.0, 10.0, 100.0] {
            let (a, b) = (LONGITUDINAL.spectrum(w), published_longitudinal(w));
            assert!((a / b - 1.0).abs() < 1e-7, "longitudinal at {w}: {a} vs {b}");
            let (a, b) = (LATERAL.spectrum(w), published_lateral(w));
            assert!((a / b - 1.0).abs() < 1e-7, "lateral at {w}: {a} vs {b}");
        }
    }

    #[test]
    fn filters_follow_the_von_karman_spectra_up_to_ten_per_scale_length() {
        // Against the analytic MIL-F-8785C forms: 1.6 % and 1 % up to Omega L = 1, 3.3 % and 4.6 %
        // up to 10 (the approximations' own error, evaluated on a fine grid).
        let a = 1.339_f64;
        let lon = |w: f64| 2.0 / std::f64::consts::PI / (1.0 + (a * w).powi(2)).powf(5.0 / 6.0);
        let lat = |w: f64| {
            (1.0 + 8.0 / 3.0 * (a * w).powi(2)) / std::f64::consts::PI / (1.0 + (a * w).powi(2)).powf(11.0 / 6.0)
        };
        for k in 0..=400 {
            let w = 10f64.powf(-3.0 + 4.0 * k as f64 / 400.0);
            let (el, et) = (
                LONGITUDINAL.spectrum(w) / lon(w) - 1.0,
                LATERAL.spectrum(w) / lat(w) - 1.0,
            );
            let (tl, tt) = if w <= 1.0 { (0.016, 0.01) } else { (0.033, 0.046) };
            assert!(el.abs() < tl, "longitudinal {el} at {w}");
            assert!(et.abs() < tt, "lateral {et} at {w}");
        }
        // Variance: (1/pi) integral |H|^2 in closed form (residues), short of 1 by the tail.
        assert!((LONGITUDINAL.variance() - 0.9687).abs() < 1e-4);
        assert!((LATERAL.variance() - 0.9623).abs() < 1e-4);
    }
}
