//! The one mass model of a flight: the empty vehicle plus a list of propellant
//! parts, whatever the case gives (components with a grain and a tank, a given
//! `vehicle.mass` with a hybrid motor's tank and grain, or a point propellant
//! mass). It follows JSBSim's `FGMassBalance` (empty weight plus the tank
//! contributions propulsion declares) and RocketPy's sum over positioned tanks.
//!
//! # Where the propellant state comes from
//!
//! A motor that integrates its own tank and grain (the hybrid motor) reports
//! them in [`PropulsionSample::propellant`] as a [`PropellantState`]. A
//! thrust-curve or constant-thrust motor reports only the propellant left,
//! m_p = m_p0 (1 − I(t)/I_total); the model then drains oxidizer and fuel in
//! proportion to it (the ratio m_ox0 : m_f0 at ignition, i.e. a constant O/F):
//!
//! - fuel: m_f = m_f0 m_p/m_p0, from which the port radius of a uniformly
//!   regressing grain of outer radius R, length L and density ρ is
//!   r = √(R² − m_f/(ρπL)), ṙ = −ṁ_f/(2ρπL r);
//! - oxidizer: m_ox = m_ox0 m_p/m_p0 in a tank of volume V whose liquid and
//!   vapour keep the densities ρ_l, ρ_v they have at ignition (saturated N2O
//!   at the tank temperature, ESDU 91022 via [`crate::propulsion::n2o`]; the
//!   cooling of a real blowdown is the hybrid motor's business). While
//!   m_ox ≥ ρ_v V the tank holds liquid of volume V_l = (m_ox − ρ_v V)/(ρ_l − ρ_v),
//!   settled aft under thrust, and vapour in the rest; so ṁ_l = ρ_l ṁ_ox/(ρ_l − ρ_v)
//!   and the vapour grows by −ρ_v ṁ_ox/(ρ_l − ρ_v) (liquid evaporating into the
//!   ullage). Below that, the tank holds vapour only.
//!
//! At burnout (m_p = 0) every part is empty, so the mass and CG are the empty
//! vehicle's. Mass, CG, inertia about the CG and its rate follow analytically
//! from [`FuelGrain::state_unchecked`], [`OxidizerTank::state_unchecked`] and
//! the exact composition rule of [`MassState`].
//!
//! # A point propellant
//!
//! With the propellant lumped at one station on the axis a distance L from the
//! dry CG (both on the axis), the composite inertia about the composite CG is
//! I_dry + μ L² on the transverse axes, μ = m_d m_p / (m_d + m_p), and
//! dI/dt = (dμ/dm_p) L² dm_p/dt with dμ/dm_p = m_d² / (m_d + m_p)²: a closed
//! form, cheaper than composing parts.
//!
//! # Which way the CG moves
//!
//! The grain burns uniformly along its length, so its own CG stays put and
//! burning it moves the vehicle CG away from the grain (forward for an aft
//! grain). The liquid drains from its free surface, which moves aft: the
//! vehicle CG moves away from that surface, i.e. forward while the surface is
//! aft of the vehicle CG (always so for a tank aft of the CG).

use nalgebra::{Matrix3, Vector3};

use super::{FuelGrain, MassProperties, MassState, OxidizerTank, TankContents};
use crate::dynamics::models::{ClusterTerms, MassModel, MassSample, PropellantState, PropulsionSample};

/// A part of the vehicle whose mass the motor consumes.
#[derive(Debug, Clone, PartialEq)]
pub enum PropellantPart {
    /// All the propellant lumped at a station on the axis, m aft of the nose tip.
    Point { station_m: f64 },
    /// The fuel grain: `port_count` segments lumped on the axis through its
    /// density (a grain of N segments is N ρ π (R² − r²) L), with the port
    /// radius it has at ignition.
    Grain {
        grain: FuelGrain,
        initial_port_radius_m: f64,
    },
    /// The propellant of motor `motor_index` of a set of motors (a cluster),
    /// a point mass at its position (body axes from the nose tip, off the
    /// axis for a motor of a ring), drained as that motor reports in
    /// [`PropulsionSample::cluster`].
    MotorPoint {
        motor_index: usize,
        position_body_m: Vector3<f64>,
    },
    /// The oxidizer tank, with the densities its contents have at ignition
    /// (used when the motor reports no state of its own).
    Tank {
        tank: OxidizerTank,
        liquid_density_kg_m3: f64,
        vapour_density_kg_m3: f64,
    },
}

/// The empty vehicle and its propellant parts (summed in list order).
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleMass {
    /// The empty (burnt-out) vehicle.
    pub dry: MassProperties,
    pub parts: Vec<PropellantPart>,
    /// Oxidizer and fuel at ignition, kg (the proportional drain of a grain and a tank).
    pub oxidizer_mass_kg: f64,
    pub fuel_mass_kg: f64,
}

impl VehicleMass {
    /// The empty vehicle alone (no motor, or a motor without propellant).
    pub fn dry_only(dry: MassProperties) -> Self {
        VehicleMass {
            dry,
            parts: Vec::new(),
            oxidizer_mass_kg: 0.0,
            fuel_mass_kg: 0.0,
        }
    }

    /// Oxidizer plus fuel at ignition in the grain and tank parts, kg.
    pub fn propellant_mass_kg(&self) -> f64 {
        self.oxidizer_mass_kg + self.fuel_mass_kg
    }

    fn grain(&self) -> Option<(&FuelGrain, f64)> {
        self.parts.iter().find_map(|p| match p {
            PropellantPart::Grain {
                grain,
                initial_port_radius_m,
            } => Some((grain, *initial_port_radius_m)),
            _ => None,
        })
    }

    fn tank(&self) -> Option<(&OxidizerTank, f64, f64)> {
        self.parts.iter().find_map(|p| match p {
            PropellantPart::Tank {
                tank,
                liquid_density_kg_m3,
                vapour_density_kg_m3,
            } => Some((tank, *liquid_density_kg_m3, *vapour_density_kg_m3)),
            _ => None,
        })
    }

    /// The densities a vapour-only tank falls back to, kg/m^3.
    fn tank_densities(&self) -> (f64, f64) {
        self.tank().map_or((1.0, 0.0), |t| (t.1, t.2))
    }

    /// Liquid and vapour masses and their rates for `oxidizer_kg` in the tank
    /// at the ignition densities (see the module docs).
    pub fn tank_split(&self, oxidizer_kg: f64, oxidizer_rate_kg_s: f64) -> (f64, f64, f64, f64) {
        let Some((tank, l, v)) = self.tank() else {
            return (0.0, 0.0, 0.0, 0.0);
        };
        let vapour_full = v * tank.volume_m3();
        if oxidizer_kg > vapour_full {
            let liquid = l * (oxidizer_kg - vapour_full) / (l - v);
            let liquid_rate = l / (l - v) * oxidizer_rate_kg_s;
            (
                liquid,
                oxidizer_kg - liquid,
                liquid_rate,
                oxidizer_rate_kg_s - liquid_rate,
            )
        } else {
            (0.0, oxidizer_kg.max(0.0), 0.0, oxidizer_rate_kg_s)
        }
    }

    /// The propellant state when `propellant_kg` is left and `mass_flow_kg_s`
    /// leaves the nozzle, oxidizer and fuel draining in proportion.
    pub fn drained(&self, propellant_kg: f64, mass_flow_kg_s: f64) -> PropellantState {
        let total = self.propellant_mass_kg();
        let (fraction, rate) = if total > 0.0 {
            ((propellant_kg / total).clamp(0.0, 1.0), -mass_flow_kg_s / total)
        } else {
            (0.0, 0.0)
        };
        let (liquid, vapour, liquid_rate, vapour_rate) =
            self.tank_split(fraction * self.oxidizer_mass_kg, rate * self.oxidizer_mass_kg);
        let (port, port_rate) = match self.grain() {
            Some((g, _)) => {
                let k = g.density_kg_m3 * std::f64::consts::PI * g.length_m;
                let fuel = fraction * self.fuel_mass_kg;
                let r = (g.outer_radius_m.powi(2) - fuel / k).max(0.0).sqrt();
                let r_rate = if r > 0.0 && r < g.outer_radius_m {
                    -rate * self.fuel_mass_kg / (2.0 * k * r)
                } else {
                    0.0
                };
                (r, r_rate)
            }
            None => (0.0, 0.0),
        };
        PropellantState {
            oxidizer_liquid_kg: liquid,
            oxidizer_vapour_kg: vapour,
            liquid_density_kg_m3: self.tank_densities().0,
            port_radius_m: port,
            oxidizer_liquid_rate_kg_s: liquid_rate,
            oxidizer_vapour_rate_kg_s: vapour_rate,
            liquid_density_rate_kg_m3_s: 0.0,
            port_radius_rate_m_s: port_rate,
        }
    }

    /// The propellant state at ignition, drained from the ignition masses.
    pub fn ignition_state(&self) -> PropellantState {
        self.drained(self.propellant_mass_kg(), 0.0)
    }

    /// The propellant state at burnout (nothing left).
    pub fn burnout_state(&self) -> PropellantState {
        self.drained(0.0, 0.0)
    }

    /// The grain's mass properties and rates, if there is a grain.
    pub fn grain_state(&self, p: &PropellantState) -> Option<MassState> {
        self.grain().map(|(g, _)| grain_state(g, p))
    }

    /// The tank contents' mass properties and rates, if there is a tank.
    pub fn tank_state(&self, p: &PropellantState) -> Option<MassState> {
        self.tank().map(|(t, rho_l, _)| tank_state(t, rho_l, p))
    }

    /// The whole vehicle for a propellant state: the empty vehicle plus every
    /// grain and tank part, in list order (a point part is the closed form of
    /// [`VehicleMass::point_sample`], not a state).
    pub fn state(&self, p: &PropellantState) -> MassState {
        let mut s = MassState::constant(self.dry);
        for part in &self.parts {
            match part {
                PropellantPart::Grain { grain, .. } => s = s + grain_state(grain, p),
                PropellantPart::Tank {
                    tank,
                    liquid_density_kg_m3,
                    ..
                } => s = s + tank_state(tank, *liquid_density_kg_m3, p),
                PropellantPart::Point { .. } | PropellantPart::MotorPoint { .. } => {}
            }
        }
        s
    }

    /// The whole vehicle with the propellant of a set of motors: the empty
    /// vehicle plus each motor's propellant as a point mass draining at its
    /// own rate (the exact composition of [`MassState`]; a point has no
    /// inertia of its own, as the single-motor [`PropellantPart::Point`]).
    pub fn motor_set_state(&self, cluster: &ClusterTerms) -> MassState {
        let mut s = MassState::constant(self.dry);
        for part in &self.parts {
            if let PropellantPart::MotorPoint {
                motor_index,
                position_body_m,
            } = part
            {
                let m = cluster.propellant_kg.get(*motor_index).copied().unwrap_or(0.0);
                if m > 0.0 {
                    s = s + MassState {
                        props: MassProperties::point(m, *position_body_m),
                        mass_rate_kg_s: -cluster.mass_flow_kg_s[*motor_index],
                        cg_rate_m_s: Vector3::zeros(),
                        inertia_rate_kg_m2_s: Matrix3::zeros(),
                    };
                }
            }
        }
        s
    }

    /// The empty vehicle as a sample.
    fn dry_sample(&self) -> MassSample {
        MassSample {
            mass_kg: self.dry.mass_kg,
            cg_body_m: self.dry.cg_m,
            inertia_kg_m2: self.dry.inertia_cg_kg_m2,
            inertia_rate_kg_m2_s: Matrix3::zeros(),
        }
    }

    /// The empty vehicle plus `propellant_kg` at `station_m` on the axis,
    /// draining at `mass_flow_kg_s` (the closed form of the module docs).
    pub fn point_sample(&self, station_m: f64, propellant_kg: f64, mass_flow_kg_s: f64) -> MassSample {
        let dry = self.dry_sample();
        let md = dry.mass_kg;
        let mp = propellant_kg.max(0.0);
        if mp == 0.0 {
            return dry;
        }
        let m = md + mp;
        let d = Vector3::new(-station_m, 0.0, 0.0) - dry.cg_body_m;
        let cg = (md * dry.cg_body_m + mp * Vector3::new(-station_m, 0.0, 0.0)) / m;
        let mu = md * mp / m;
        // Parallel-axis term of the two-body system about its CG: mu (|d|^2 E - d d^T).
        let shape = Matrix3::identity() * d.norm_squared() - d * d.transpose();
        let dmu_dmp = md * md / (m * m);
        MassSample {
            mass_kg: m,
            cg_body_m: cg,
            inertia_kg_m2: dry.inertia_kg_m2 + mu * shape,
            inertia_rate_kg_m2_s: -mass_flow_kg_s * dmu_dmp * shape,
        }
    }
}

fn grain_state(g: &FuelGrain, p: &PropellantState) -> MassState {
    let r = p.port_radius_m.clamp(0.0, g.outer_radius_m);
    let rate = if r < g.outer_radius_m {
        p.port_radius_rate_m_s
    } else {
        0.0
    };
    g.state_unchecked(r, rate)
}

fn tank_state(t: &OxidizerTank, fallback_liquid_density_kg_m3: f64, p: &PropellantState) -> MassState {
    // A vapour-only tank may report no liquid density; the column is empty then.
    let (rho, rho_rate) = if p.liquid_density_kg_m3.is_finite() && p.liquid_density_kg_m3 > 0.0 {
        (p.liquid_density_kg_m3, p.liquid_density_rate_kg_m3_s)
    } else {
        (fallback_liquid_density_kg_m3, 0.0)
    };
    t.state_unchecked(&TankContents {
        liquid_mass_kg: p.oxidizer_liquid_kg.max(0.0),
        vapour_mass_kg: p.oxidizer_vapour_kg.max(0.0),
        liquid_density_kg_m3: rho,
        liquid_mass_rate_kg_s: p.oxidizer_liquid_rate_kg_s,
        vapour_mass_rate_kg_s: p.oxidizer_vapour_rate_kg_s,
        liquid_density_rate_kg_m3_s: rho_rate,
    })
}

impl MassModel for VehicleMass {
    #[inline]
    fn mass_at(&self, _t_s: f64, _states: &[f64], propulsion: &PropulsionSample) -> MassSample {
        match self.parts.as_slice() {
            [] => self.dry_sample(),
            [PropellantPart::Point { station_m }] => {
                self.point_sample(*station_m, propulsion.propellant_mass_kg, propulsion.mass_flow_kg_s)
            }
            [PropellantPart::MotorPoint { .. }, ..] => {
                let s = self.motor_set_state(&propulsion.cluster.unwrap_or_default());
                MassSample {
                    mass_kg: s.props.mass_kg,
                    cg_body_m: s.props.cg_m,
                    inertia_kg_m2: s.props.inertia_cg_kg_m2,
                    inertia_rate_kg_m2_s: s.inertia_rate_kg_m2_s,
                }
            }
            _ => {
                let p = match propulsion.propellant {
                    Some(p) => p,
                    // Burnt out: every part is empty (see the module docs), so the
                    // composition is the empty vehicle's; most of a flight is here.
                    None if propulsion.propellant_mass_kg <= 0.0 && propulsion.mass_flow_kg_s == 0.0 => {
                        return self.dry_sample();
                    }
                    None => self.drained(propulsion.propellant_mass_kg, propulsion.mass_flow_kg_s),
                };
                let s = self.state(&p);
                MassSample {
                    mass_kg: s.props.mass_kg,
                    cg_body_m: s.props.cg_m,
                    inertia_kg_m2: s.props.inertia_cg_kg_m2,
                    inertia_rate_kg_m2_s: s.inertia_rate_kg_m2_s,
                }
            }
        }
    }
}
