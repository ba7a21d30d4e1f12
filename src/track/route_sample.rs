//! Tables of route geometry over a range of arc length (for plots and CSV).

use super::route::Route;
use serde::Serialize;

/// One row of a route table. Angles in rad, lengths in m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RouteSample {
    pub s: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub yaw: f64,
    pub curvature: f64,
    /// Signed radius, m (infinite on straight track).
    pub radius: f64,
    pub cant: f64,
    pub hd: f64,
    /// RHD at the sampling speed, m/s.
    pub rhd: f64,
    pub balanced_cant: f64,
    pub cant_deficiency: f64,
    pub inner: [f64; 3],
    pub outer: [f64; 3],
}

impl RouteSample {
    /// Column names with units, in the order of [`RouteSample::values`].
    pub const COLUMNS: [&'static str; 18] = [
        "s [m]",
        "x [m]",
        "y [m]",
        "z [m]",
        "yaw [rad]",
        "curvature [1/m]",
        "radius [m]",
        "cant [rad]",
        "hd [m]",
        "rhd [m/s]",
        "balanced_cant [rad]",
        "cant_deficiency [rad]",
        "inner_x [m]",
        "inner_y [m]",
        "inner_z [m]",
        "outer_x [m]",
        "outer_y [m]",
        "outer_z [m]",
    ];

    /// The row as numbers, in the order of [`RouteSample::COLUMNS`].
    pub fn values(&self) -> [f64; 18] {
        [
            self.s,
            self.x,
            self.y,
            self.z,
            self.yaw,
            self.curvature,
            self.radius,
            self.cant,
            self.hd,
            self.rhd,
            self.balanced_cant,
            self.cant_deficiency,
            self.inner[0],
            self.inner[1],
            self.inner[2],
            self.outer[0],
            self.outer[1],
            self.outer[2],
        ]
    }
}

impl Route {
    /// Rows at `from, from + step, …` up to and including `to` (within step/1e6), at speed
    /// `v` (m/s) and gravity `g` (m/s²). Empty if `step ≤ 0` or the range is empty.
    pub fn sample(&self, from: f64, to: f64, step: f64, v: f64, g: f64) -> Vec<RouteSample> {
        if !(step > 0.0 && step.is_finite() && to >= from) {
            return Vec::new();
        }
        let n = ((to - from) / step + 1e-6).floor() as usize;
        (0..=n)
            .map(|i| {
                let p = self.point(from + i as f64 * step);
                let (inner, outer) = (p.inner_rail(), p.outer_rail());
                RouteSample {
                    s: p.s,
                    x: p.centreline.x,
                    y: p.centreline.y,
                    z: p.centreline.z,
                    yaw: p.yaw,
                    curvature: p.curvature,
                    radius: p.radius(),
                    cant: p.cant,
                    hd: p.hd,
                    rhd: p.rhd(v),
                    balanced_cant: p.balanced_cant(v, g),
                    cant_deficiency: p.cant_deficiency(v, g),
                    inner: [inner.x, inner.y, inner.z],
                    outer: [outer.x, outer.y, outer.z],
                }
            })
            .collect()
    }
}
