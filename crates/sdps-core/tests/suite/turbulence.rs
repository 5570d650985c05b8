//! Dryden and von Karman turbulence: the generated series against the analytic
//! MIL-F-8785C spectra and autocorrelations, the field's intensities, and its wiring into
//! flights (seeded, a Monte Carlo sample a pure function of (seed, index), and
//! no change to a flight without it).

use sdps_core::case::Case;
use sdps_core::env::turbulence::von_karman::{LateralVonKarman, LongitudinalVonKarman, LATERAL, LONGITUDINAL};
use sdps_core::env::turbulence::{
    LateralProcess, LongitudinalProcess, TurbulenceConfig, TurbulenceField, TurbulenceModel, TurbulenceSpec,
    FIELD_STEP_M,
};
use sdps_core::flight::FlightSetup;
use sdps_core::montecarlo::Plan;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Welch estimate of the one-sided spectrum Phi(Omega) (integral over Omega from
/// 0 to infinity = variance) of a series sampled every `dx`, with Hann-windowed
/// segments of `m` samples, at the bins `bins` (Omega_k = 2 pi k / (m dx)):
/// Phi = (dx / pi) |X|^2 / sum w^2, averaged over the segments.
fn welch(series: &[f64], dx: f64, m: usize, bins: &[usize]) -> Vec<f64> {
    let w: Vec<f64> = (0..m)
        .map(|n| 0.5 - 0.5 * (2.0 * PI * n as f64 / m as f64).cos())
        .collect();
    let sw2: f64 = w.iter().map(|v| v * v).sum();
    let segments = series.len() / m;
    let mut out = vec![0.0; bins.len()];
    for s in 0..segments {
        let seg = &series[s * m..(s + 1) * m];
        let mean = seg.iter().sum::<f64>() / m as f64;
        for (o, &k) in out.iter_mut().zip(bins) {
            let (mut re, mut im) = (0.0, 0.0);
            for (n, x) in seg.iter().enumerate() {
                let a = -2.0 * PI * (k * n) as f64 / m as f64;
                re += w[n] * (x - mean) * a.cos();
                im += w[n] * (x - mean) * a.sin();
            }
            *o += dx / PI * (re * re + im * im) / sw2;
        }
    }
    out.iter().map(|v| v / segments as f64).collect()
}

/// MIL-F-8785C spectra of unit intensity and unit scale length.
fn phi_longitudinal(omega: f64) -> f64 {
    2.0 / PI / (1.0 + omega * omega)
}
fn phi_lateral(omega: f64) -> f64 {
    (1.0 + 3.0 * omega * omega) / PI / (1.0 + omega * omega).powi(2)
}

fn variance(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64
}

#[test]
fn unit_processes_have_the_dryden_spectra_and_unit_variance() {
    // 2^18 samples 0.05 scale lengths apart (13 000 scale lengths).
    let (n, dxi, m) = (1usize << 18, 0.05, 1024usize);
    let mut rng = TurbulenceField::rng_for_seed(2024);
    let mut lon = LongitudinalProcess::new(&mut rng);
    let mut lat = LateralProcess::new(&mut rng);
    let (mut xs, mut ys) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        xs.push(lon.value());
        ys.push(lat.value());
        lon.step(dxi, &mut rng);
        lat.step(dxi, &mut rng);
    }
    // Variance against sigma^2 = 1: about 13 000 / 2 independent stretches, so the
    // standard error of the sample variance is sqrt(2 / 6500) = 1.8 %; 6 % is over 3 of them.
    assert!(
        (variance(&xs) - 1.0).abs() < 0.06,
        "longitudinal variance {}",
        variance(&xs)
    );
    assert!((variance(&ys) - 1.0).abs() < 0.06, "lateral variance {}", variance(&ys));

    // Bands of 5 bins from Omega = 0.6 to 4.9 (bins 5 to 40 of a 51.2-length segment): 256
    // segments x 5 bins give a standard error of 1/sqrt(1280) = 2.8 % per band; the Hann
    // leakage on spectra this smooth and the aliasing (Nyquist 63 / L) stay below 1 %.
    // Tolerance 12 %: over 4 standard errors.
    let bins: Vec<usize> = (5..45).collect();
    let px = welch(&xs, dxi, m, &bins);
    let py = welch(&ys, dxi, m, &bins);
    for band in 0..8 {
        let r = band * 5..band * 5 + 5;
        let omega_mid: Vec<f64> = bins[r.clone()]
            .iter()
            .map(|&k| 2.0 * PI * k as f64 / (m as f64 * dxi))
            .collect();
        let est_x: f64 = px[r.clone()].iter().sum::<f64>();
        let est_y: f64 = py[r.clone()].iter().sum::<f64>();
        let ref_x: f64 = omega_mid.iter().map(|&o| phi_longitudinal(o)).sum();
        let ref_y: f64 = omega_mid.iter().map(|&o| phi_lateral(o)).sum();
        assert!(
            (est_x / ref_x - 1.0).abs() < 0.12,
            "longitudinal band {band}: {est_x} vs {ref_x}"
        );
        assert!(
            (est_y / ref_y - 1.0).abs() < 0.12,
            "lateral band {band}: {est_y} vs {ref_y}"
        );
    }
}

/// MIL-F-8785C von Karman spectra of unit intensity and unit scale length.
fn phi_von_karman_longitudinal(omega: f64) -> f64 {
    2.0 / PI / (1.0 + (1.339 * omega).powi(2)).powf(5.0 / 6.0)
}
fn phi_von_karman_lateral(omega: f64) -> f64 {
    let a2 = (1.339 * omega).powi(2);
    (1.0 + 8.0 / 3.0 * a2) / PI / (1.0 + a2).powf(11.0 / 6.0)
}

#[test]
fn von_karman_processes_have_the_von_karman_spectra() {
    // 2^19 samples 0.05 scale lengths apart (26 000 scale lengths), 512 Welch segments.
    let (n, dxi, m) = (1usize << 19, 0.05, 1024usize);
    let mut rng = TurbulenceField::rng_for_seed(1797);
    let mut lon = LongitudinalVonKarman::longitudinal(&mut rng);
    let mut lat = LateralVonKarman::lateral(&mut rng);
    let (mut xs, mut ys) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        xs.push(lon.value());
        ys.push(lat.value());
        lon.step(dxi, &mut rng);
        lat.step(dxi, &mut rng);
    }
    // Variance against the filters' closed form sum r_i r_j P_ij (0.9687 and 0.9623: the
    // rational forms miss the von Karman tail above 10 rad per scale length); standard
    // error about sqrt(2 / 13000) = 1.2 %, tolerance 5 % (4 of them).
    for (name, x, v) in [
        ("longitudinal", &xs, LONGITUDINAL.variance()),
        ("lateral", &ys, LATERAL.variance()),
    ] {
        assert!(
            (variance(x) / v - 1.0).abs() < 0.05,
            "{name} variance {} vs {v}",
            variance(x)
        );
    }
    // Bands of 5 bins from Omega L = 0.6 to 5.4 (as for Dryden): 512 segments x 5 bins
    // give 2.0 % standard error per band; the filters' own departure from the analytic
    // von Karman form is below 3.3 % (longitudinal) and 4.6 % (lateral) there (unit test
    // of von_karman.rs). Tolerance 12 %: that bias plus over 3.5 standard errors.
    let bins: Vec<usize> = (5..45).collect();
    let px = welch(&xs, dxi, m, &bins);
    let py = welch(&ys, dxi, m, &bins);
    for band in 0..8 {
        let r = band * 5..band * 5 + 5;
        let omega: Vec<f64> = bins[r.clone()]
            .iter()
            .map(|&k| 2.0 * PI * k as f64 / (m as f64 * dxi))
            .collect();
        let est_x: f64 = px[r.clone()].iter().sum();
        let est_y: f64 = py[r.clone()].iter().sum();
        let ref_x: f64 = omega.iter().map(|&o| phi_von_karman_longitudinal(o)).sum();
        let ref_y: f64 = omega.iter().map(|&o| phi_von_karman_lateral(o)).sum();
        assert!(
            (est_x / ref_x - 1.0).abs() < 0.12,
            "longitudinal band {band}: {est_x} vs {ref_x}"
        );
        assert!(
            (est_y / ref_y - 1.0).abs() < 0.12,
            "lateral band {band}: {est_y} vs {ref_y}"
        );
    }
    // And it is not the Dryden spectrum: for Omega L = 1.2 to 2.5 (bins 10 to 20) the von
    // Karman lateral spectrum lies 12 to 18 % below Dryden's (the 1.339 factor moves its
    // knee). The estimate there (1.3 % standard error) must be nearer the von Karman sum.
    let band: Vec<f64> = (10..=20).map(|k| 2.0 * PI * k as f64 / (m as f64 * dxi)).collect();
    let est: f64 = py[5..=15].iter().sum();
    let vk: f64 = band.iter().map(|&o| phi_von_karman_lateral(o)).sum();
    let dryden: f64 = band.iter().map(|&o| phi_lateral(o)).sum();
    assert!(
        (est - vk).abs() < (est - dryden).abs(),
        "lateral {est}: von Karman {vk}, Dryden {dryden}"
    );
}

#[test]
fn the_field_has_the_intensity_and_the_scale_length_it_is_given() {
    // A constant 2 m/s intensity above 2000 ft, where MIL-F-8785C's scale is 1750 ft
    // for every component; 24 independent fields of 180 km each (8000 scale lengths).
    let config = TurbulenceConfig {
        intensity: Some(vec![[0.0, 2.0]]),
        ceiling_agl_m: Some(200_000.0),
        vertical: true,
        ..Default::default()
    };
    let spec = TurbulenceSpec::from_config(&config, 0.0, 0.0).unwrap();
    let scale_m = 1750.0 * 0.3048;
    let (mut north, mut down) = (Vec::new(), Vec::new());
    let lag = (scale_m / FIELD_STEP_M).round() as usize;
    let (mut r_north, mut r_down, mut pairs) = (0.0, 0.0, 0usize);
    for seed in 0..24 {
        let field = TurbulenceField::generate(spec.clone(), &mut TurbulenceField::rng_for_seed(seed));
        let nodes: Vec<_> = field
            .nodes()
            .filter(|(h, _)| (1000.0..180_000.0).contains(h))
            .map(|n| n.1)
            .collect();
        for k in 0..nodes.len() - lag {
            r_north += nodes[k].x * nodes[k + lag].x;
            r_down += nodes[k].z * nodes[k + lag].z;
            pairs += 1;
        }
        north.extend(nodes.iter().map(|v| v.x));
        down.extend(nodes.iter().map(|v| v.z));
    }
    // sigma^2 = 4 within 5 % (standard error about 1/sqrt(8000 / 2) = 1.6 % for the
    // vertical component, less for the lateral ones).
    assert!(
        (variance(&north) / 4.0 - 1.0).abs() < 0.05,
        "north variance {}",
        variance(&north)
    );
    assert!(
        (variance(&down) / 4.0 - 1.0).abs() < 0.05,
        "down variance {}",
        variance(&down)
    );
    // Autocorrelation at one scale length: exp(-1) = 0.368 (longitudinal, vertical) and
    // exp(-1) (1 - 1/2) = 0.184 (lateral, horizontal); within 0.04 (2.5 standard errors).
    let rho_down = r_down / pairs as f64 / 4.0;
    let rho_north = r_north / pairs as f64 / 4.0;
    assert!((rho_down - (-1f64).exp()).abs() < 0.04, "vertical R(L) {rho_down}");
    assert!(
        (rho_north - 0.5 * (-1f64).exp()).abs() < 0.04,
        "horizontal R(L) {rho_north}"
    );
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// The validation vehicle (fast tolerances) with extra TOML.
fn case_with(extra: &str) -> Case {
    let text = std::fs::read_to_string(examples().join("validation-vehicle-parachute.toml")).unwrap();
    let text = text
        .replace("rtol = 1e-8", "rtol = 1e-6")
        .replace("atol = 1e-6", "atol = 1e-3");
    Case::from_toml_str(&format!("{text}\n{extra}"), &examples()).unwrap()
}

fn landing(case: &Case) -> (f64, f64) {
    let f = FlightSetup::from_case(case).unwrap().run(false);
    let s = f.summary;
    let why = s.end_reason.clone();
    (
        s.apogee_agl_m.expect(&why),
        s.impact_distance_m.unwrap_or_else(|| panic!("no impact: {why}")),
    )
}

#[test]
fn turbulence_moves_the_flight_by_its_seed_and_only_with_it() {
    let calm = case_with("");
    let turbulent = |seed: u64| {
        let mut c = calm.clone();
        c.environment.turbulence = Some(TurbulenceConfig {
            severity: sdps_core::env::turbulence::Severity::Severe,
            seed,
            ..Default::default()
        });
        c
    };
    let base = landing(&calm);
    let a = landing(&turbulent(1));
    let a_again = landing(&turbulent(1));
    let b = landing(&turbulent(2));
    // The same seed flies bit-identically, another seed differently, and both differ from calm.
    assert_eq!(
        (a.0.to_bits(), a.1.to_bits()),
        (a_again.0.to_bits(), a_again.1.to_bits())
    );
    assert_ne!(a.1, b.1);
    assert_ne!(a.1, base.1);
    // A gust-only section with a zero gust leaves the flight bit-identical.
    let mut zero_gust = calm.clone();
    zero_gust.environment.turbulence = Some(TurbulenceConfig {
        gust_only: true,
        gust: Some(sdps_core::env::turbulence::GustConfig {
            speed_m_s: 0.0,
            from_deg: 0.0,
            start_agl_m: 100.0,
            length_m: 100.0,
        }),
        ..Default::default()
    });
    let z = landing(&zero_gust);
    assert_eq!((z.0.to_bits(), z.1.to_bits()), (base.0.to_bits(), base.1.to_bits()));
}

#[test]
fn von_karman_turbulence_is_seeded_and_differs_from_dryden() {
    let calm = case_with("");
    let turbulent = |model: TurbulenceModel, seed: u64| {
        let mut c = calm.clone();
        c.environment.turbulence = Some(TurbulenceConfig {
            model,
            severity: sdps_core::env::turbulence::Severity::Severe,
            seed,
            ..Default::default()
        });
        c
    };
    let a = landing(&turbulent(TurbulenceModel::VonKarman, 4));
    let a_again = landing(&turbulent(TurbulenceModel::VonKarman, 4));
    let dryden = landing(&turbulent(TurbulenceModel::Dryden, 4));
    assert_eq!(
        (a.0.to_bits(), a.1.to_bits()),
        (a_again.0.to_bits(), a_again.1.to_bits())
    );
    assert_ne!(a.1, dryden.1);
    assert_ne!(a.1, landing(&calm).1);
}

#[test]
fn a_monte_carlo_sample_draws_its_own_turbulence_as_a_function_of_seed_and_index() {
    let case = case_with(
        r#"
[environment.turbulence]
severity = "moderate"
[montecarlo]
samples = 3
seed = 5
"#,
    );
    let plan = Plan::monte_carlo(&case, None, None).unwrap();
    let forward = plan.run(&[0, 1, 2], 1).unwrap();
    let backward = plan.run(&[2, 1, 0], 2).unwrap();
    let drift = |r: &sdps_core::montecarlo::SampleResult| {
        let s = r.summary.as_ref().unwrap();
        s.impact_north_m.unwrap().to_bits()
    };
    assert_eq!(drift(&forward[0]), drift(&backward[2]));
    assert_eq!(drift(&forward[2]), drift(&backward[0]));
    // Nothing else varies: the samples differ only by their turbulence.
    assert_ne!(drift(&forward[0]), drift(&forward[1]));
    assert_ne!(drift(&forward[1]), drift(&forward[2]));
}

#[test]
fn turbulence_keys_are_checked_with_their_names() {
    let err = |extra: &str| {
        let text = std::fs::read_to_string(examples().join("validation-vehicle.toml")).unwrap();
        let case = Case::from_toml_str(&format!("{text}\n{extra}"), &examples()).unwrap();
        FlightSetup::from_case(&case).err().unwrap().to_string()
    };
    let e = err("[environment.turbulence]\nwind_20ft_m_s = -1\n");
    assert!(
        e.contains("environment.turbulence.wind_20ft_m_s") && e.contains("-1"),
        "{e}"
    );
    let e = err("[environment.turbulence]\nintensity = [[100, 1], [50, 1]]\n");
    assert!(e.contains("environment.turbulence.intensity[1][0]"), "{e}");
    let e = err("[environment.turbulence.gust]\nspeed_m_s = 5\nfrom_deg = 0\nstart_agl_m = 10\nlength_m = 0\n");
    assert!(e.contains("environment.turbulence.gust.length_m"), "{e}");
}
