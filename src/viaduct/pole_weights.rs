//! Per-step cache of the pole → reduced-DOF weights of the rails.
//!
//! A pole at (side, s) loads, and reads, the rail through its carrier's shape functions
//! on the carrier's row DOFs, each row mapping to reduced DOFs (rigid ties make a row a
//! combination). Folding both maps gives, per pole, a short list (dof, w_y, w_z): the
//! consistent load is f[dof] += w_y F_y + w_z F_z and the rail displacement is
//! (Σ w_y x[dof], Σ w_z x[dof]). Pole positions are fixed within a step while the
//! coupling repeats the trial two or three times, so the lists are built once per step.
//! Poles at the same place share one list ([`SharedPlaces`]).

use super::shared_places::SharedPlaces;
use super::structure::{side_index, Viaduct};
use crate::track::Side;

/// One weight: reduced DOF and its (y, z) coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Weight {
    pub dof: usize,
    pub wy: f64,
    pub wz: f64,
}

/// Weights of every located pole, keyed on the positions they were built for: the front
/// and rear halves of the train in lists of their own (built in parallel, never copied
/// together).
#[derive(Debug, Clone, Default)]
pub(crate) struct PoleWeights {
    halves: [Half; 2],
    /// Poles `..mid` are in the first half.
    mid: usize,
    /// Poles at one place use the first one's list.
    places: SharedPlaces,
    /// Per pole (scratch): the summed (fy, fz) of the poles at its place.
    sums: Vec<[f64; 2]>,
}

/// The lists of one half of the poles.
#[derive(Debug, Clone, Default)]
struct Half {
    key: Vec<(Side, f64)>,
    /// Per pole: range into `weights` (empty off the modelled spans).
    ranges: Vec<(u32, u32)>,
    weights: Vec<Weight>,
    /// Static (self-weight) rail displacement at each pole, when one is given.
    static_disp: Vec<[f64; 2]>,
}

impl PoleWeights {
    /// Whether the cache was built for exactly these positions (bitwise).
    pub fn matches(&self, mut points: impl ExactSizeIterator<Item = (Side, f64)>) -> bool {
        points.len() == self.len()
            && self.halves.iter().flat_map(|h| &h.key).all(|&(side, s)| {
                points
                    .next()
                    .is_some_and(|(ps, pss)| ps == side && pss.to_bits() == s.to_bits())
            })
    }

    /// Rebuild for new pole positions; `static_u` is the self-weight displacement. The
    /// two halves of the train are built in parallel.
    pub fn rebuild(&mut self, via: &Viaduct, static_u: Option<&[f64]>, points: &[(Side, f64)]) {
        let at = |p: usize| (points[p].0, points[p].1.to_bits());
        self.places.update(points.len(), at);
        self.mid = points.len() / 2;
        let (lo, hi) = points.split_at(self.mid);
        let (flo, fhi) = self.places.firsts().split_at(self.mid);
        let mid = self.mid;
        let [first, second] = &mut self.halves;
        crate::two_way::both(
            || first.build(via, static_u, lo, flo, 0),
            || second.build(via, static_u, hi, fhi, mid),
        );
    }

    /// The half holding pole `p`, and its index there.
    #[inline]
    fn half(&self, p: usize) -> (&Half, usize) {
        if p < self.mid {
            (&self.halves[0], p)
        } else {
            (&self.halves[1], p - self.mid)
        }
    }

    /// Whether pole `p` is on the modelled spans.
    #[inline]
    pub fn located(&self, p: usize) -> bool {
        let (h, q) = self.half(self.places.first(p));
        let (a, b) = h.ranges[q];
        b > a
    }

    pub fn len(&self) -> usize {
        self.halves[0].ranges.len() + self.halves[1].ranges.len()
    }

    /// Add the consistent loads of every pole, `load(p)` = (fy, fz) of pole p, into `f`:
    /// the loads at a shared place are summed first and spread once.
    pub fn add_loads(&mut self, load: impl Fn(usize) -> [f64; 2], f: &mut [f64]) {
        let mut sums = std::mem::take(&mut self.sums);
        self.places.sum_loads(load, &mut sums);
        // Pole by pole in order, each half's lists read directly: the first pole at a
        // place spreads its place's sum, the others have empty lists of their own.
        let firsts = self.places.firsts();
        let mut p = 0;
        for h in &self.halves {
            for &(a, b) in &h.ranges {
                if firsts[p] as usize == p {
                    let [fy, fz] = sums[p];
                    for w in &h.weights[a as usize..b as usize] {
                        f[w.dof] += w.wy * fy + w.wz * fz;
                    }
                }
                p += 1;
            }
        }
        self.sums = sums;
    }

    /// Each pole's value into `out`: `own(p)` for the first pole at a place, shared by
    /// the others there ([`SharedPlaces::read`]).
    pub fn read_states<T: Copy>(&self, own: impl FnMut(usize) -> T, out: &mut Vec<T>) {
        self.places.read(own, out);
    }

    /// Pole `p`'s rail (y, z) for the displacement `u` and velocity `v` and its
    /// self-weight displacement, found with one lookup (`None` off the spans): the
    /// coupled step reads every pole this way once or twice per iteration.
    #[inline]
    pub fn read(&self, p: usize, u: &[f64], v: &[f64]) -> Option<([[f64; 2]; 2], [f64; 2])> {
        let (h, q) = self.half(self.places.first(p));
        let (a, b) = h.ranges[q];
        (b > a).then(|| {
            let weights = &h.weights[a as usize..b as usize];
            (sum_two(weights, u, v), h.static_disp[q])
        })
    }
}

/// Σ (w_y, w_z) x[dof] for x = u and x = v.
#[inline(always)]
fn sum_two(weights: &[Weight], u: &[f64], v: &[f64]) -> [[f64; 2]; 2] {
    // One length for both: one bound checked per weight, not two.
    let v = &v[..u.len()];
    let mut out = [[0.0; 2]; 2];
    for w in weights {
        let (a, b) = (u[w.dof], v[w.dof]);
        out[0][0] += w.wy * a;
        out[0][1] += w.wz * a;
        out[1][0] += w.wy * b;
        out[1][1] += w.wz * b;
    }
    out
}

impl Half {
    /// Lists of `points`, poles `offset..`; a pole whose `first` is another pole gets an
    /// empty list of its own (it reads the first one's).
    fn build(
        &mut self,
        via: &Viaduct,
        static_u: Option<&[f64]>,
        points: &[(Side, f64)],
        first: &[u32],
        offset: usize,
    ) {
        self.key.clear();
        self.ranges.clear();
        self.weights.clear();
        self.static_disp.clear();
        for (q, &(side, s)) in points.iter().enumerate() {
            self.key.push((side, s));
            let start = self.weights.len();
            let mut sd = [0.0; 2];
            let own = first[q] as usize == offset + q;
            if let Some(p) = own.then(|| via.locate(side, s)).flatten() {
                let c = &via.rails[side_index(side)].carriers[p.carrier];
                for w in c.weights.iter() {
                    let (wy, wz) = w.at(p.xi);
                    if wy != 0.0 || wz != 0.0 {
                        self.weights.push(Weight { dof: w.dof, wy, wz });
                    }
                }
                if let Some(su) = static_u {
                    // The weights are the rail displacement's coefficients too.
                    for w in &self.weights[start..] {
                        sd[0] += w.wy * su[w.dof];
                        sd[1] += w.wz * su[w.dof];
                    }
                }
            }
            self.ranges.push((start as u32, self.weights.len() as u32));
            self.static_disp.push(sd);
        }
    }
}
