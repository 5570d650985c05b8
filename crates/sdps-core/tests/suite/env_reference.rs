//! Environment models against the published check values collected in
//! ../shared/validation/reference-values.md (computed there with `fluids`
//! 1.3.1 / `ambiance` 1.3.1 for the atmosphere, NIMA TR8350.2 formulas for
//! gravity, `pymap3d` 3.2.0 for geodesy) and against physical laws.

use nalgebra::Vector3;
use sdps_core::env::atmosphere::{geometric_from_geopotential_m, LaunchDayOffsets, StandardAtmosphere, G0_M_S2};
use sdps_core::env::earth::{self, EarthShape, Geodetic};
use sdps_core::env::gravity::{centrifugal, j2_gravitation, normal_gravity_m_s2, Gravity, GravityModel};
use sdps_core::env::wind::{speed_and_from_direction, wind_from_direction_ned, Wind, WindProfile};
use sdps_core::env::Sounding;
use std::path::Path;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The tables print 6-7 significant digits, so the relative tolerance is 1e-5:
/// ten times the rounding of the least precise printed value (e.g. 340.294).
const ATM_REL_TOL: f64 = 1e-5;

#[test]
fn atmosphere_at_layer_bases_matches_us1976_table() {
    // (H geopotential m', T K, p Pa, rho kg/m3, a m/s, mu Pa s)
    let rows = [
        (0.0, 288.150, 101_325.0, 1.224999, 340.294, 1.78938e-5),
        (11_000.0, 216.650, 22_632.06, 0.3639178, 295.070, 1.42161e-5),
        (20_000.0, 216.650, 5_474.889, 0.08803480, 295.070, 1.42161e-5),
        (32_000.0, 228.650, 868.0187, 0.01322500, 303.131, 1.48679e-5),
        (47_000.0, 270.650, 110.9063, 1.427533e-3, 329.799, 1.70368e-5),
        (51_000.0, 270.650, 66.93887, 8.616049e-4, 329.799, 1.70368e-5),
        (71_000.0, 214.650, 3.956420, 6.421099e-5, 293.704, 1.41060e-5),
        (80_000.0, 196.650, 0.8862795, 1.570054e-5, 281.120, 1.30945e-5),
        (84_852.0, 186.946, 0.3733836, 6.957879e-6, 274.096, 1.25334e-5),
    ];
    let atm = StandardAtmosphere::standard();
    for (h, t, p, rho, a, mu) in rows {
        let z = geometric_from_geopotential_m(h);
        let s = atm.at(z).unwrap();
        for (name, got, want) in [
            ("T", s.temperature_k, t),
            ("p", s.pressure_pa, p),
            ("rho", s.density_kg_m3, rho),
            ("a", s.speed_of_sound_m_s, a),
            ("mu", s.viscosity_pa_s, mu),
        ] {
            assert!(
                rel(got, want) < ATM_REL_TOL,
                "H = {h} m': {name} = {got}, reference {want}"
            );
        }
    }
}

#[test]
fn atmosphere_at_round_geometric_altitudes_matches_fluids() {
    // (z m, T K, p Pa, rho kg/m3, a m/s)
    let rows = [
        (0.0, 288.150, 101_325.0, 1.224999, 340.294),
        (11_000.0, 216.774, 22_699.96, 0.3648016, 295.154),
        (20_000.0, 216.650, 5_529.312, 0.08890992, 295.070),
        (32_000.0, 228.490, 889.0644, 0.01355515, 303.025),
        (47_000.0, 269.684, 115.8511, 1.496520e-3, 329.210),
        (51_000.0, 270.650, 70.45801, 9.069015e-4, 329.799),
        (71_000.0, 216.846, 4.479563, 7.196515e-5, 295.203),
        (84_852.0, 189.181, 0.4574416, 8.423546e-6, 275.730),
        (86_000.0, 186.946, 0.3733805, 6.957820e-6, 274.096),
    ];
    let atm = StandardAtmosphere::standard();
    for (z, t, p, rho, a) in rows {
        let s = atm.at(z).unwrap();
        assert!(rel(s.temperature_k, t) < ATM_REL_TOL, "z = {z}: T {}", s.temperature_k);
        assert!(rel(s.pressure_pa, p) < ATM_REL_TOL, "z = {z}: p {}", s.pressure_pa);
        assert!(
            rel(s.density_kg_m3, rho) < ATM_REL_TOL,
            "z = {z}: rho {}",
            s.density_kg_m3
        );
        assert!(
            rel(s.speed_of_sound_m_s, a) < ATM_REL_TOL,
            "z = {z}: a {}",
            s.speed_of_sound_m_s
        );
    }
}

#[test]
fn atmosphere_matches_nasa_check_case_initial_conditions() {
    // NASA TM-2015-218675 SIM 4 at t = 0, z = 9144 m: rho 0.4590404 kg/m3, a 303.23013 m/s,
    // T 228.79937 K, p 30148.94 Pa (their p carries a 1e-5 relative conversion residual).
    let s = StandardAtmosphere::standard().at(9144.0).unwrap();
    assert!(rel(s.temperature_k, 228.79937) < 1e-6);
    assert!(rel(s.density_kg_m3, 0.4590404) < 1e-6);
    assert!(rel(s.speed_of_sound_m_s, 303.23013) < 1e-6);
    assert!(rel(s.pressure_pa, 30_148.94) < 2e-5);
}

#[test]
fn atmosphere_is_hydrostatic_and_continuous() {
    // dp/dz = -rho g(z), g(z) = g0 (r0/(r0+z))^2: the defining law of the model, checked by a
    // central difference (truncation error ~ h^2 p''' ~ 1e-7 relative for h = 1 m), on standard
    // and non-standard days, and across the 86 km continuation.
    let hot = StandardAtmosphere::with_offsets(&LaunchDayOffsets {
        temperature_offset_k: 15.0,
        sea_level_pressure_pa: Some(100_000.0),
    })
    .unwrap();
    for atm in [StandardAtmosphere::standard(), hot] {
        for z in [
            -4000.0, 500.0, 10_999.0, 15_000.0, 40_000.0, 60_000.0, 85_990.0, 86_010.0, 120_000.0,
        ] {
            let dz = 1.0;
            let (lo, mid, hi) = (atm.at(z - dz).unwrap(), atm.at(z).unwrap(), atm.at(z + dz).unwrap());
            let dpdz = (hi.pressure_pa - lo.pressure_pa) / (2.0 * dz);
            let g = G0_M_S2 * (6_356_766.0f64 / (6_356_766.0 + z)).powi(2);
            assert!(
                rel(dpdz, -mid.density_kg_m3 * g) < 1e-5,
                "z = {z}: dp/dz {dpdz} vs {}",
                -mid.density_kg_m3 * g
            );
        }
    }
}

#[test]
fn launch_day_offsets_set_the_sea_level_state() {
    let atm = StandardAtmosphere::with_offsets(&LaunchDayOffsets {
        temperature_offset_k: 10.0,
        sea_level_pressure_pa: Some(102_000.0),
    })
    .unwrap();
    let s = atm.at(0.0).unwrap();
    assert!((s.temperature_k - 298.15).abs() < 1e-12);
    assert!((s.pressure_pa - 102_000.0).abs() < 1e-9);
    // Ideal gas with R = 287.0531 J/(kg K).
    assert!(rel(s.density_kg_m3, 102_000.0 / (287.0531 * 298.15)) < 1e-6);
    let err = StandardAtmosphere::with_offsets(&LaunchDayOffsets {
        temperature_offset_k: f64::NAN,
        sea_level_pressure_pa: None,
    })
    .unwrap_err()
    .to_string();
    assert!(err.contains("temperature_offset_k"), "{err}");
}

#[test]
fn atmosphere_rejects_nan_and_out_of_range_altitudes() {
    let atm = StandardAtmosphere::standard();
    for z in [f64::NAN, -5001.0, 2.0e6, f64::INFINITY] {
        let err = atm.at(z).unwrap_err().to_string();
        assert!(err.contains("altitude_m") && err.contains("-5000"), "{err}");
    }
    assert!(atm.at(-5000.0).is_ok());
    assert!(atm.at(200_000.0).unwrap().pressure_pa > 0.0);
}

/// The published gravity values carry 7 decimals; 1e-6 m/s^2 is ten times that rounding.
const G_TOL: f64 = 1e-6;

#[test]
fn normal_gravity_matches_somigliana_check_values() {
    let rows = [
        (0.0, 0.0, 9.7803253),
        (0.0, 15_000.0, 9.7341723),
        (0.0, 100_000.0, 9.4787688),
        (90.0, 0.0, 9.8321849),
        (90.0, 15_000.0, 9.7860972),
        (90.0, 100_000.0, 9.5310968),
        (45.0, 0.0, 9.8061978),
        (45.0, 15_000.0, 9.7600772),
        (45.0, 100_000.0, 9.5048745),
        (-34.58, 0.0, 9.7969803),
        (-34.58, 15_000.0, 9.7508482),
        (-34.58, 100_000.0, 9.4955738),
    ];
    for (lat, h, g) in rows {
        let got = normal_gravity_m_s2(lat, h);
        assert!((got - g).abs() < G_TOL, "lat {lat} h {h}: {got} vs {g}");
        // The vector model returns the same magnitude along local down as effective gravity.
        let grav = Gravity::wgs84(GravityModel::Normal);
        let geo = Geodetic {
            latitude_deg: lat,
            longitude_deg: 0.0,
            altitude_m: h,
        };
        let r = EarthShape::Wgs84.to_ecef(&geo);
        let down = EarthShape::Wgs84.down_ecef(lat, 0.0);
        assert!((grav.effective_ecef(&r, &geo).dot(&down) - g).abs() < G_TOL);
    }
}

#[test]
fn j2_gravity_matches_check_values() {
    let rows = [
        (0.0, 0.0, 9.7802816),
        (0.0, 15_000.0, 9.7341282),
        (0.0, 100_000.0, 9.4786215),
        (90.0, 0.0, 9.8320668),
        (90.0, 15_000.0, 9.7859802),
        (90.0, 100_000.0, 9.5308347),
        (45.0, 0.0, 9.8062457),
        (45.0, 15_000.0, 9.7601237),
        (45.0, 100_000.0, 9.5047876),
        (-34.58, 0.0, 9.7970243),
        (-34.58, 15_000.0, 9.7508908),
        (-34.58, 100_000.0, 9.4954917),
    ];
    let grav = Gravity::wgs84(GravityModel::J2);
    for (lat, h, g) in rows {
        let geo = Geodetic {
            latitude_deg: lat,
            longitude_deg: 0.0,
            altitude_m: h,
        };
        let r = EarthShape::Wgs84.to_ecef(&geo);
        let down = EarthShape::Wgs84.down_ecef(lat, 0.0);
        let got = grav.effective_ecef(&r, &geo).dot(&down);
        assert!((got - g).abs() < G_TOL, "lat {lat} h {h}: {got} vs {g}");
        let manual = (j2_gravitation(&r) + centrifugal(&r, 7.292115e-5)).dot(&down);
        assert!((manual - got).abs() < 1e-12);
    }
    // NASA check cases: J2 gravitation magnitude at the equator, 30,000 ft: 9.7860722 m/s^2.
    let r = Vector3::new(6_387_281.0, 0.0, 0.0);
    assert!((j2_gravitation(&r).norm() - 9.7860722).abs() < G_TOL);
}

#[test]
fn geodetic_to_ecef_matches_check_coordinates_and_round_trips() {
    let rows = [
        (
            51.075339,
            -114.131767,
            0.0,
            -1_641_688.5729,
            -3_664_588.4319,
            4_938_814.9149,
        ),
        (
            81.136427,
            -34.544050,
            500.0,
            812_209.7821,
            -559_136.2030,
            6_280_831.7539,
        ),
        (-34.58, 20.30, 0.0, 4_930_493.0148, 1_823_844.7470, -3_599_602.1981),
        (-34.58, 20.30, 15_000.0, 4_942_075.9600, 1_828_129.4086, -3_608_115.5438),
        (0.0, 0.0, 9_144.0, 6_387_281.0000, 0.0, 0.0),
    ];
    for (lat, lon, h, x, y, z) in rows {
        let geo = Geodetic {
            latitude_deg: lat,
            longitude_deg: lon,
            altitude_m: h,
        };
        let r = EarthShape::Wgs84.to_ecef(&geo);
        // The reference prints 4 decimals: 1e-4 m.
        assert!((r - Vector3::new(x, y, z)).norm() < 1e-4, "{lat},{lon},{h}: {r:?}");
        let back = EarthShape::Wgs84.to_geodetic(&r);
        assert!((back.latitude_deg - lat).abs() < 1e-10);
        assert!((back.longitude_deg - lon).abs() < 1e-10);
        assert!((back.altitude_m - h).abs() < 1e-4, "{back:?}");
    }
    // Round trips over the globe including the poles and heights to 1000 km.
    for i in 0..200 {
        let lat = -90.0 + 180.0 * (i as f64 * 0.618_033_988_7).fract();
        let lon = -180.0 + 360.0 * (i as f64 * 0.414_213_562_3).fract();
        let h = -1000.0 + 1.0e6 * (i as f64 * 0.732_050_807_5).fract();
        let geo = Geodetic {
            latitude_deg: lat,
            longitude_deg: lon,
            altitude_m: h,
        };
        let back = EarthShape::Wgs84.to_geodetic(&EarthShape::Wgs84.to_ecef(&geo));
        assert!(
            (back.latitude_deg - lat).abs() < 1e-9 && (back.altitude_m - h).abs() < 1e-4,
            "{geo:?} -> {back:?}"
        );
    }
    let pole = EarthShape::Wgs84.to_geodetic(&Vector3::new(0.0, 0.0, 6_356_752.3142 + 10.0));
    assert!((pole.latitude_deg - 90.0).abs() < 1e-12 && (pole.altitude_m - 10.0).abs() < 1e-4);
}

#[test]
fn ned_and_eci_rotations_are_consistent() {
    // NED axes are orthonormal and "down" points along the inward ellipsoid normal:
    // at the equator/lon 0 down = -x, north = +z.
    let m = earth::ned_to_ecef(0.0, 0.0);
    assert!((m.column(2) - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-15);
    assert!((m.column(0) - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-15);
    let m = earth::ned_to_ecef(-34.58, 20.3);
    assert!((m * m.transpose() - nalgebra::Matrix3::identity()).norm() < 1e-14);
    assert!((m.determinant() - 1.0).abs() < 1e-14);
    // A point fixed on the Earth has zero Earth-relative velocity and, in ECI, the velocity omega x r:
    // at the equator on the surface |v| = omega a = 465.10108 m/s (reference-values.md).
    let r_e = Vector3::new(6_378_137.0, 0.0, 0.0);
    let t = 3600.0;
    let (r_i, v_i) = earth::ecef_to_eci_state(t, 7.292115e-5, &r_e, &Vector3::zeros());
    assert!((v_i.norm() - 465.10108).abs() < 1e-5);
    assert!(((r_i.y / r_i.x).atan() - 7.292115e-5 * t).abs() < 1e-12);
    let (r_back, v_back) = earth::eci_to_ecef_state(t, 7.292115e-5, &r_i, &v_i);
    assert!((r_back - r_e).norm() < 1e-8 && v_back.norm() < 1e-9);
}

#[test]
fn wind_from_the_north_blows_toward_the_south() {
    let w = wind_from_direction_ned(10.0, 0.0);
    assert!((w.x + 10.0).abs() < 1e-12 && w.y.abs() < 1e-12, "{w:?}");
    // From the west (270 deg) blows toward the east (+east).
    let w = wind_from_direction_ned(6.096, 270.0);
    assert!((w.y - 6.096).abs() < 1e-12 && w.x.abs() < 1e-12);
    let (s, from) = speed_and_from_direction(&wind_from_direction_ned(7.0, 135.0));
    assert!((s - 7.0).abs() < 1e-12 && (from - 135.0).abs() < 1e-9);
}

#[test]
fn wind_profile_interpolates_components() {
    // 10 m/s from 350 deg at 0 m and from 10 deg at 1000 m: halfway the wind is from the north
    // at 10 cos(10 deg) m/s (component interpolation), not from 180 deg as a naive direction average would say.
    let p = WindProfile::from_speed_direction("profile", &[(0.0, 10.0, 350.0), (1000.0, 10.0, 10.0)]).unwrap();
    let (s, from) = speed_and_from_direction(&p.at(500.0));
    assert!(from.abs() < 1e-9 || (from - 360.0).abs() < 1e-9, "{from}");
    assert!((s - 10.0 * 10f64.to_radians().cos()).abs() < 1e-12);
    // Held constant beyond the ends.
    assert_eq!(p.at(-50.0), p.at(0.0));
    assert_eq!(p.at(5000.0), p.at(1000.0));
    let err = WindProfile::from_speed_direction("environment.wind.profile", &[(0.0, 1.0, 0.0), (0.0, 2.0, 0.0)])
        .unwrap_err()
        .to_string();
    assert!(err.contains("environment.wind.profile[1].altitude_m"), "{err}");
}

#[test]
fn power_law_wind_follows_hellmann() {
    let w = Wind::power_law(5.0, 10.0, 1.0 / 7.0, 90.0, 100.0).unwrap();
    // At 10 m above the 100 m ground: the reference speed; at 1280 m AGL: 5 * 128^(1/7) = 10 m/s.
    assert!((w.velocity_ned(110.0).norm() - 5.0).abs() < 1e-12);
    assert!((w.velocity_ned(1380.0).norm() - 10.0).abs() < 1e-12);
    // From the east blows toward the west.
    assert!(w.velocity_ned(500.0).y < 0.0);
    assert!(Wind::power_law(5.0, 0.0, 0.14, 0.0, 0.0)
        .unwrap_err()
        .to_string()
        .contains("reference_height_m"));
}

#[test]
fn sounding_file_replaces_wind_and_atmosphere() {
    let text = "# test sounding\naltitude_m,speed_m_s,from_deg,temperature_k,pressure_pa\n0,5,270,300,100000\n1000,10,270,290,88000\n";
    let s = Sounding::from_csv_str(Path::new("day.csv"), text).unwrap();
    let atm = s.atmosphere.unwrap();
    let mid = atm.at_unchecked(500.0);
    assert!((mid.temperature_k - 295.0).abs() < 1e-12);
    assert!(rel(mid.pressure_pa, (100_000.0f64 * 88_000.0).sqrt()) < 1e-12);
    assert!((s.wind.at(500.0).y - 7.5).abs() < 1e-12);
    // Joined continuously to the standard atmosphere above the top.
    let top = atm.at_unchecked(1000.0);
    let above = atm.at_unchecked(1000.001);
    assert!(rel(above.pressure_pa, top.pressure_pa) < 1e-6);

    let bad = "altitude_m,speed_m_s,from_deg\n0,5,270\n100,abc,270\n";
    let err = Sounding::from_csv_str(Path::new("bad.csv"), bad)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("bad.csv, line 3") && err.contains("speed_m_s") && err.contains("abc"),
        "{err}"
    );
    let err = Sounding::from_csv_str(Path::new("h.csv"), "alt,speed\n0,1\n")
        .unwrap_err()
        .to_string();
    assert!(err.contains("missing column 'altitude_m'"), "{err}");
    let err = Sounding::from_csv_str(Path::new("d.csv"), "altitude_m,speed_m_s,from_deg\n0,1,0\n0,1,0\n")
        .unwrap_err()
        .to_string();
    assert!(err.contains("line 3") && err.contains("does not increase"), "{err}");
}

/// Rows of Karney's geodesic test set GeodTest.dat (C. F. F. Karney,
/// "Test set for geodesics", doi:10.5281/zenodo.32156; the first rows as
/// geographiclib 2.1's own test suite carries them, MIT): lat1, lon1, azi1,
/// lat2, lon2, s12 on WGS 84.
const GEODTEST: [[f64; 6]; 8] = [
    [
        35.60777,
        -139.44815,
        111.098748429560326,
        -11.17491,
        -69.95921,
        8935244.5604818305,
    ],
    [
        55.52454,
        106.05087,
        22.020059880982801,
        77.03196,
        197.18234,
        4105086.1713924406,
    ],
    [
        -21.97856,
        142.59065,
        -32.44456876433189,
        41.84138,
        98.56635,
        8394328.894657671,
    ],
    [
        -66.99028,
        112.2363,
        173.73491240878403,
        -12.70631,
        285.90344,
        11150344.2312080241,
    ],
    [
        -17.42761,
        173.34268,
        -159.033557661192928,
        -15.84784,
        5.93557,
        16076603.1631180673,
    ],
    [
        32.84994,
        48.28919,
        150.492927788121982,
        -56.28556,
        202.29132,
        16727068.9438164461,
    ],
    [
        6.96833,
        52.74123,
        92.581585386317712,
        -7.39675,
        206.17291,
        17102477.2496958388,
    ],
    [
        -50.56724,
        -16.30485,
        -105.439679907590164,
        -33.56571,
        -94.97412,
        6455670.5118668696,
    ],
];

#[test]
fn impact_distance_is_the_wgs84_geodesic_of_karneys_test_set() {
    for [lat1, lon1, azi1, lat2, lon2, s12] in GEODTEST {
        let (d, bearing) = earth::distance_bearing(EarthShape::Wgs84, lat1, lon1, lat2, lon2);
        // The test set is exact to 0.1 nm; the inverse solution to ~15 nm.
        assert!((d - s12).abs() < 1e-6, "{lat1},{lon1} -> {lat2},{lon2}: {d} vs {s12}");
        assert!(((bearing - azi1).rem_euclid(360.0)).min((azi1 - bearing).rem_euclid(360.0)) < 1e-9);
    }
    // On a sphere the geodesic is the great circle: a quarter meridian is pi R / 2.
    let r = 6_371_008.8;
    let (d, bearing) = earth::distance_bearing(EarthShape::Sphere { radius_m: r }, 0.0, 20.0, 90.0, 20.0);
    assert!((d - std::f64::consts::FRAC_PI_2 * r).abs() < 1e-6 && bearing.abs() < 1e-9);
    // At sounding-rocket range the mean-radius sphere would be 0.2 % off in the south:
    // 7.8 km due south of the Overberg pad.
    let (lat1, lon1) = (-34.5833, 20.3167);
    let (d, _) = earth::distance_bearing(EarthShape::Wgs84, lat1, lon1, lat1 - 0.0703, lon1);
    let sphere = r * 0.0703f64.to_radians();
    assert!((d / sphere - 1.0).abs() > 1e-3, "{d} vs {sphere}");
}
