//! The recorded time history: the derived quantities of each output time,
//! stored in columns (one `Vec<f64>` per named column), so that a column is
//! contiguous and the whole history is handed over (to numpy, to a file
//! writer) one column at a time without regrouping rows.

use crate::dynamics::eom::Evaluation;
use crate::env::earth::{self, EarthShape, Geodetic};
use nalgebra::{Matrix3, Vector3};

/// Phases of a flight, as recorded in the `phase` column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    Rail = 0,
    Powered = 1,
    Coast = 2,
    UnderCanopy = 3,
}

impl Phase {
    pub fn name(self) -> &'static str {
        match self {
            Phase::Rail => "rail",
            Phase::Powered => "powered",
            Phase::Coast => "coast",
            Phase::UnderCanopy => "under_canopy",
        }
    }
}

/// Column names of a history row, in order.
pub const COLUMNS: [&str; 52] = [
    "time_s",
    "phase",
    "latitude_deg",
    "longitude_deg",
    "altitude_msl_m",
    "altitude_agl_m",
    "north_m",
    "east_m",
    "down_m",
    "v_north_m_s",
    "v_east_m_s",
    "v_down_m_s",
    "u_m_s",
    "v_m_s",
    "w_m_s",
    "speed_m_s",
    "airspeed_m_s",
    "mach",
    "dynamic_pressure_pa",
    "alpha_deg",
    "beta_deg",
    "yaw_deg",
    "pitch_deg",
    "roll_deg",
    "p_deg_s",
    "q_deg_s",
    "r_deg_s",
    "aero_force_x_n",
    "aero_force_y_n",
    "aero_force_z_n",
    "aero_moment_l_n_m",
    "aero_moment_m_n_m",
    "aero_moment_n_n_m",
    "cd",
    "thrust_n",
    "mass_kg",
    "cg_station_m",
    "ixx_kg_m2",
    "iyy_kg_m2",
    "izz_kg_m2",
    "cp_station_m",
    "static_margin_cal",
    "acceleration_m_s2",
    "specific_force_x_m_s2",
    "wind_north_m_s",
    "wind_east_m_s",
    "density_kg_m3",
    "pressure_pa",
    "temperature_k",
    // The gravitation's magnitude (inertial, without the centrifugal term of
    // the rotating Earth: 9.815 m/s² at 33 deg N where a plumb line feels 9.796).
    "gravity_m_s2",
    "ecef_x_m",
    "ecef_y_m",
];

/// Number of columns.
pub const WIDTH: usize = COLUMNS.len();

/// Index of a column by name.
pub fn column(name: &str) -> usize {
    COLUMNS.iter().position(|c| *c == name).expect("known column")
}

/// Where the pad is, for positions relative to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PadFrame {
    pub geo: Geodetic,
    /// Pad position in ECEF (or flat-Earth origin), m.
    pub ecef_m: Vector3<f64>,
    /// ECEF -> pad NED.
    pub ned_from_ecef: Matrix3<f64>,
    pub flat: bool,
    /// The Earth's shape (distances along its surface).
    pub shape: EarthShape,
    /// Reference diameter for the static margin, m.
    pub reference_diameter_m: f64,
}

impl PadFrame {
    pub fn new(geo: Geodetic, shape: EarthShape, flat: bool, reference_diameter_m: f64) -> Self {
        PadFrame {
            geo,
            ecef_m: if flat { Vector3::zeros() } else { shape.to_ecef(&geo) },
            ned_from_ecef: if flat {
                Matrix3::identity()
            } else {
                earth::ecef_to_ned(geo.latitude_deg, geo.longitude_deg)
            },
            flat,
            shape,
            reference_diameter_m,
        }
    }

    /// Position relative to the pad in the pad's NED axes.
    pub fn ned_m(&self, r_ecef_m: &Vector3<f64>) -> Vector3<f64> {
        self.ned_from_ecef * (r_ecef_m - self.ecef_m)
    }
}

/// A history row from an evaluation.
pub fn row(e: &Evaluation, phase: Phase, pad: &PadFrame, omega_earth_rad_s: f64) -> [f64; WIDTH] {
    let ned = pad.ned_m(&e.local.r_ecef_m);
    let v = e.local.v_rel_ned_m_s;
    let body_from_ned = e.ned_from_body().transpose();
    let v_body = body_from_ned * v;
    let euler = e.euler_angles_rad();
    let a_rel = relative_acceleration(e, omega_earth_rad_s);
    let cg = e.mass.cg_station_m();
    let cp = e.aero.cp_station_m.unwrap_or(f64::NAN);
    let geo = e.local.geo();
    [
        e.t_s,
        phase as u8 as f64,
        geo.latitude_deg,
        geo.longitude_deg,
        e.local.altitude_m,
        e.local.altitude_m - pad.geo.altitude_m,
        ned.x,
        ned.y,
        ned.z,
        v.x,
        v.y,
        v.z,
        v_body.x,
        v_body.y,
        v_body.z,
        v.norm(),
        e.airspeed_m_s,
        e.mach,
        e.dynamic_pressure_pa,
        e.alpha_rad().to_degrees(),
        e.beta_rad().to_degrees(),
        euler.x.to_degrees(),
        euler.y.to_degrees(),
        euler.z.to_degrees(),
        e.omega_body_rad_s.x.to_degrees(),
        e.omega_body_rad_s.y.to_degrees(),
        e.omega_body_rad_s.z.to_degrees(),
        e.aero.force_body_n.x,
        e.aero.force_body_n.y,
        e.aero.force_body_n.z,
        e.aero.moment_body_n_m.x,
        e.aero.moment_body_n_m.y,
        e.aero.moment_body_n_m.z,
        e.aero.cd,
        e.propulsion.thrust_body_n.norm(),
        e.mass.mass_kg,
        cg,
        e.mass.inertia_kg_m2[(0, 0)],
        e.mass.inertia_kg_m2[(1, 1)],
        e.mass.inertia_kg_m2[(2, 2)],
        cp,
        (cp - cg) / pad.reference_diameter_m,
        a_rel.norm(),
        e.specific_force_body_m_s2.x,
        e.wind_ned_m_s.x,
        e.wind_ned_m_s.y,
        e.air.density_kg_m3,
        e.air.pressure_pa,
        e.air.temperature_k,
        e.gravitation_inertial_m_s2.norm(),
        e.local.r_ecef_m.x,
        e.local.r_ecef_m.y,
    ]
}

/// Acceleration relative to the Earth, inertial axes: the inertial acceleration
/// minus the Coriolis term 2 w x v_rel and the centripetal term w x (w x r) of
/// the rotating frame (zero for a flat or non-rotating Earth).
#[inline]
pub fn relative_acceleration(e: &Evaluation, omega_earth_rad_s: f64) -> Vector3<f64> {
    if omega_earth_rad_s == 0.0 {
        return e.acceleration_inertial_m_s2;
    }
    let w = earth::earth_rotation_vector(omega_earth_rad_s);
    let v_rel_i = e.local.ned_from_inertial.transpose() * e.local.v_rel_ned_m_s;
    let r_i = e.local.inertial_from_ecef * e.local.r_ecef_m;
    e.acceleration_inertial_m_s2 - 2.0 * w.cross(&v_rel_i) - w.cross(&w.cross(&r_i))
}

/// The recorded history: [`WIDTH`] columns of equal length, in [`COLUMNS`] order.
///
/// Each column is its own `Vec<f64>`: a row appends one value to each (a
/// `Vec`'s amortised growth, which for large buffers the allocator does by
/// remapping pages rather than copying). [`History::into_buffer`] lays the
/// finished columns end to end in one buffer, a single copy of each column,
/// which becomes a numpy array and a DataFrame block without further copies.
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    columns: Vec<Vec<f64>>,
}

impl Default for History {
    fn default() -> Self {
        History::with_capacity(0)
    }
}

impl History {
    /// An empty history with room for `rows` rows in every column.
    pub fn with_capacity(rows: usize) -> Self {
        History {
            columns: (0..WIDTH).map(|_| Vec::with_capacity(rows)).collect(),
        }
    }

    /// Appends a row (one value per column).
    pub fn push(&mut self, r: [f64; WIDTH]) {
        for (col, v) in self.columns.iter_mut().zip(r) {
            col.push(v);
        }
    }

    /// Replaces the last row (an event row at an output time); pushes when empty.
    pub fn replace_last(&mut self, r: [f64; WIDTH]) {
        if self.is_empty() {
            return self.push(r);
        }
        for (col, v) in self.columns.iter_mut().zip(r) {
            *col.last_mut().expect("a row") = v;
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns[0].len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// One column by name.
    pub fn column(&self, name: &str) -> &[f64] {
        &self.columns[column(name)]
    }

    /// One column by index (see [`column`]).
    pub fn column_at(&self, index: usize) -> &[f64] {
        &self.columns[index]
    }

    /// One column by index, to change in place (a dropped stage's stations).
    pub fn column_at_mut(&mut self, index: usize) -> &mut [f64] {
        &mut self.columns[index]
    }

    /// The columns, in [`COLUMNS`] order.
    pub fn columns(&self) -> impl Iterator<Item = &[f64]> {
        self.columns.iter().map(Vec::as_slice)
    }

    /// The columns end to end in one buffer, and the number of rows: column
    /// `c` is `buffer[c * rows..(c + 1) * rows]` (a [`WIDTH`] x rows array,
    /// each column contiguous).
    pub fn into_buffer(self) -> (Vec<f64>, usize) {
        let rows = self.len();
        let mut buffer = Vec::with_capacity(WIDTH * rows);
        for col in &self.columns {
            buffer.extend_from_slice(col);
        }
        (buffer, rows)
    }

    /// Row `i`, gathered from the columns.
    pub fn row(&self, i: usize) -> [f64; WIDTH] {
        std::array::from_fn(|c| self.columns[c][i])
    }

    /// Every row, gathered from the columns (a copy: for tests and row-wise reading).
    pub fn rows(&self) -> Vec<[f64; WIDTH]> {
        (0..self.len()).map(|i| self.row(i)).collect()
    }

    /// The last row.
    pub fn last(&self) -> Option<[f64; WIDTH]> {
        (!self.is_empty()).then(|| self.row(self.len() - 1))
    }

    /// Time of the last row, s.
    pub fn last_time_s(&self) -> Option<f64> {
        self.columns[0].last().copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row whose every value names its row and column.
    fn numbered(i: usize) -> [f64; WIDTH] {
        std::array::from_fn(|c| (1000 * i + c) as f64)
    }

    #[test]
    fn the_buffer_holds_each_column_whole_and_in_order() {
        let mut h = History::default();
        let n = 1000;
        for i in 0..n {
            h.push(numbered(i));
        }
        assert_eq!(h.len(), n);
        assert_eq!(h.row(17), numbered(17));
        h.replace_last(numbered(5));
        assert_eq!(h.last(), Some(numbered(5)));
        assert_eq!((h.len(), h.last_time_s()), (n, Some(5000.0)));
        let columns: Vec<Vec<f64>> = h.columns().map(<[f64]>::to_vec).collect();
        let (buffer, rows) = h.into_buffer();
        assert_eq!((buffer.len(), rows), (WIDTH * n, n));
        for (c, col) in columns.iter().enumerate() {
            assert_eq!(&buffer[c * n..(c + 1) * n], col.as_slice(), "column {c}");
            assert_eq!(col[3], (3000 + c) as f64);
        }
    }
}
