//! Force-plate outputs at the analog rate, from the analog channels and the `FORCE_PLATFORM`
//! parameters as the C3D format defines them, in the lab frame.
//!
//! The plate frame: x̂ from corner 2 to corner 1, ŷ from corner 4 to corner 1 (made orthogonal),
//! ẑ = x̂ × ŷ (down into the plate for the usual corner order). Channels give the ground reaction
//! on the subject, f, and its moment about the plate's origin O, m (plate frame; type 4
//! through the calibration matrix, type 3 from its eight sensors). `ORIGIN` is the vector between O
//! and the geometric centre C of the plate's surface, in the plate frame; manufacturers differ on
//! its sense, so it is taken in the sense that puts O below the surface (as ezc3d does).
//! With m_C = m + (O − C) × f and the surface the plane z = 0 of a frame at C, the centre of
//! pressure is d = (−m_C,y / f_z, m_C,x / f_z) and the free moment m_C,z − d_x f_y + d_y f_x.

use super::c3d::{Plate, PlateKind, Trial};

/// Below this vertical force the centre of pressure is not defined (`None`), N.
pub const COP_MIN_FORCE_N: f64 = 10.0;

/// One plate's outputs, one entry per analog sample (sample `k` at `k / analog_rate_hz` s).
#[derive(Debug, Clone)]
pub struct PlateSeries {
    /// The plate's index in [`Trial::plates`].
    pub plate: usize,
    /// The ground reaction force on the subject, lab frame, N; vertical (z) positive while
    /// loaded.
    pub force_n: Vec<[f64; 3]>,
    /// The moment of the ground reaction on the subject about the centre of the plate's surface,
    /// lab frame, N·m.
    pub moment_n_m: Vec<[f64; 3]>,
    /// The centre of pressure on the plate's surface, lab frame, m; `None` while the vertical
    /// force is below [`COP_MIN_FORCE_N`].
    pub cop_m: Vec<Option<[f64; 3]>>,
    /// The free moment of the reaction about the surface normal at the centre of pressure, N·m
    /// (0 where the centre of pressure is not defined).
    pub free_moment_n_m: Vec<f64>,
}

impl PlateSeries {
    /// Contacts: maximal runs of samples `[start, end)` whose vertical force exceeds
    /// `threshold_n`.
    pub fn contacts(&self, threshold_n: f64) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        let mut start = None;
        for (k, f) in self.force_n.iter().enumerate() {
            match (f[2] > threshold_n, start) {
                (true, None) => start = Some(k),
                (false, Some(s)) => {
                    out.push((s, k));
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(s) = start {
            out.push((s, self.force_n.len()));
        }
        out
    }

    /// The largest vertical force and its sample, N.
    pub fn peak_vertical(&self) -> (f64, usize) {
        self.force_n
            .iter()
            .enumerate()
            .map(|(k, f)| (f[2], k))
            .fold((f64::NEG_INFINITY, 0), |a, b| if b.0 > a.0 { b } else { a })
    }
}

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn unit(a: V3) -> V3 {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// The plate frame's axes in the lab (columns of the rotation plate → lab) and the surface
/// centre C, m.
pub fn plate_frame(plate: &Plate) -> ([V3; 3], V3) {
    let c = plate.corners_m;
    let x = unit(sub(c[0], c[1]));
    let y0 = sub(c[0], c[3]);
    let z = unit(cross(x, y0));
    let y = cross(z, x);
    let mut centre = [0.0; 3];
    for corner in c {
        for i in 0..3 {
            centre[i] += corner[i] / 4.0;
        }
    }
    ([x, y, z], centre)
}

/// Force f and moment m about the plate's origin O (plate frame, on the plate) at sample `k`,
/// and the vector from C to O before its sense is fixed, plate frame.
fn plate_wrench(trial: &Trial, plate: &Plate, k: usize) -> (V3, V3, V3) {
    let v: Vec<f64> = plate.channels.iter().map(|&c| trial.analog[c][k]).collect();
    match plate.kind {
        PlateKind::Type2 => ([v[0], v[1], v[2]], [v[3], v[4], v[5]], plate.origin_m),
        PlateKind::Type4 => {
            let cal = plate
                .cal_matrix
                .expect("type 4 plates are read with a matrix");
            let mut w = [0.0; 6];
            for (r, out) in w.iter_mut().enumerate() {
                *out = (0..6).map(|c| cal[r][c] * v[c]).sum();
            }
            ([w[0], w[1], w[2]], [w[3], w[4], w[5]], plate.origin_m)
        }
        PlateKind::Type3 => {
            // Kistler: sensors at (±a, ±b) in the sensor plane, az0 below the surface.
            let [a, b, az0] = plate.origin_m;
            let (fx12, fx34, fy14, fy23) = (v[0], v[1], v[2], v[3]);
            let (fz1, fz2, fz3, fz4) = (v[4], v[5], v[6], v[7]);
            let f = [fx12 + fx34, fy14 + fy23, fz1 + fz2 + fz3 + fz4];
            let m = [
                b * (fz1 + fz2 - fz3 - fz4),
                a * (-fz1 + fz2 + fz3 - fz4),
                b * (-fx12 + fx34) + a * (fy14 - fy23),
            ];
            (f, m, [0.0, 0.0, az0])
        }
    }
}

/// The plate's series at every analog sample (see the module's doc for the equations).
pub fn plate_series(trial: &Trial, index: usize) -> PlateSeries {
    let plate = &trial.plates[index];
    let (axes, _) = plate_frame(plate);
    let to_lab = |p: V3| -> V3 {
        let mut out = [0.0; 3];
        for (axis, s) in axes.iter().zip(p) {
            for i in 0..3 {
                out[i] += axis[i] * s;
            }
        }
        out
    };
    // Lab vertical is +z; the plate's origin lies below the surface.
    let down_in_plate = dot(axes[2], [0.0, 0.0, -1.0]).signum();
    let samples = trial.analog_samples();
    let mut series = PlateSeries {
        plate: index,
        force_n: Vec::with_capacity(samples),
        moment_n_m: Vec::with_capacity(samples),
        cop_m: Vec::with_capacity(samples),
        free_moment_n_m: Vec::with_capacity(samples),
    };
    let (_, centre) = plate_frame(plate);
    for k in 0..samples {
        let (f, m, v) = plate_wrench(trial, plate, k);
        // O − C in the plate frame, in the sense that points below the surface.
        let o_minus_c = if v[2] * down_in_plate >= 0.0 {
            v
        } else {
            [-v[0], -v[1], -v[2]]
        };
        // m is in N·(length unit of the moment channels); O − C in m, so scale before adding.
        let m = m.map(|x| x * plate.moment_scale);
        let m_c = {
            let t = cross(o_minus_c, f);
            [m[0] + t[0], m[1] + t[1], m[2] + t[2]]
        };
        let f_lab = to_lab(f);
        let m_lab = to_lab(m_c);
        series.force_n.push(f_lab);
        series.moment_n_m.push(m_lab);
        if f_lab[2] >= COP_MIN_FORCE_N {
            let dx = -m_c[1] / f[2];
            let dy = m_c[0] / f[2];
            let d = to_lab([dx, dy, 0.0]);
            series
                .cop_m
                .push(Some([centre[0] + d[0], centre[1] + d[1], centre[2] + d[2]]));
            series
                .free_moment_n_m
                .push(-down_in_plate * (m_c[2] - dx * f[1] + dy * f[0]));
        } else {
            series.cop_m.push(None);
            series.free_moment_n_m.push(0.0);
        }
    }
    series
}
