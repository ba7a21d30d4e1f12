//! One random profile by spectral representation, precomputed on a uniform grid.
//!
//! `r(x) = Σ_k A_k cos(Ω_k x + φ_k)`, `A_k = √(2 S(Ω_k) ΔΩ)`, `Ω_k = Ω1 + (k − ½)ΔΩ`,
//! `ΔΩ = (Ω2 − Ω1)/N`, phases uniform in [0, 2π). With `Ω_k = ω0 + kΔΩ` the sum is
//! `Re[e^{iω0 x} z(x)]` where `z` is periodic with period 2π/ΔΩ; on the grid
//! `dx = 2π/(M ΔΩ)` z is an inverse DFT of length M, so the grid values (and slopes) are
//! the exact sums at FFT cost. Between grid points a cubic Hermite interpolant of exact
//! values and slopes is used (relative error ≈ (Ω dx)⁴/384).

use super::error::IrregularityError;
use super::psd::Psd;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use realfft::num_complex::Complex;
use realfft::RealFftPlanner;
use std::f64::consts::PI;

/// Largest FFT length accepted (memory guard).
const MAX_FFT: usize = 1 << 24;
/// Largest number of grid points of one profile (memory guard, 2²³ points = 128 MB).
const MAX_GRID: i64 = 1 << 23;

/// The terms of a spectral-representation sample: frequency Ω_k (rad/m), amplitude A_k
/// (m) and phase φ_k (rad).
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralTerms {
    pub omega0: f64,
    pub d_omega: f64,
    pub amplitudes: Vec<f64>,
    pub phases: Vec<f64>,
}

impl SpectralTerms {
    /// Terms for `psd` over `band` with `n` terms, phases from `seed`.
    pub fn new(psd: &Psd, band: [f64; 2], n: usize, seed: u64) -> SpectralTerms {
        let d_omega = (band[1] - band[0]) / n as f64;
        let omega0 = band[0] - 0.5 * d_omega;
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut amplitudes = Vec::with_capacity(n);
        let mut phases = Vec::with_capacity(n);
        for k in 1..=n {
            let omega = omega0 + k as f64 * d_omega;
            amplitudes.push((2.0 * psd.density_si(omega) * d_omega).sqrt());
            phases.push(2.0 * PI * rng.random::<f64>());
        }
        SpectralTerms {
            omega0,
            d_omega,
            amplitudes,
            phases,
        }
    }

    /// Frequency of term `k` (0-based), rad/m.
    pub fn omega(&self, k: usize) -> f64 {
        self.omega0 + (k + 1) as f64 * self.d_omega
    }

    /// The sum evaluated directly at `x` (slow; for checks), m.
    pub fn direct(&self, x: f64) -> f64 {
        (0..self.amplitudes.len())
            .map(|k| self.amplitudes[k] * (self.omega(k) * x + self.phases[k]).cos())
            .sum()
    }
}

/// A profile on the grid `x_j = j·dx`, `j = j0 … j0 + len − 1`, with exact slopes.
#[derive(Debug, Clone)]
pub struct GridProfile {
    pub dx: f64,
    inv_dx: f64,
    j0: i64,
    /// (value, slope·dx) per grid point, interleaved for locality.
    nodes: Vec<[f64; 2]>,
}

impl GridProfile {
    /// Evaluate `terms` on a grid of step ≤ `max_step` covering [start, end].
    pub fn build(
        terms: &SpectralTerms,
        start: f64,
        end: f64,
        max_step: f64,
    ) -> Result<GridProfile, IrregularityError> {
        let n = terms.amplitudes.len();
        let needed = (2.0 * PI / (terms.d_omega * max_step)).ceil();
        if !(needed.is_finite() && needed <= MAX_FFT as f64) {
            return Err(IrregularityError::BadParameter {
                what: "grid step",
                value: max_step,
                requirement:
                    "large enough that one spectral period 2π/ΔΩ needs at most 2²⁴ grid points",
            });
        }
        let m = (needed as usize).max(2 * n + 4).next_power_of_two();
        let dx = 2.0 * PI / (m as f64 * terms.d_omega);
        let j0 = (start / dx).floor() as i64 - 1;
        let j1 = (end / dx).ceil() as i64 + 1;
        if j1 - j0 + 1 > MAX_GRID {
            return Err(IrregularityError::BadParameter {
                what: "field length",
                value: end - start,
                requirement: "short enough for at most 2²³ grid points (about 130 km at 0.016 m); use a coarser grid step",
            });
        }
        let len = (j1 - j0 + 1) as usize;
        // Value: amplitudes A_k, phases φ_k; slope: amplitudes A_k Ω_k, phases φ_k + π/2.
        let slope_amp: Vec<f64> = (0..n)
            .map(|k| terms.amplitudes[k] * terms.omega(k))
            .collect();
        let slope_phase: Vec<f64> = terms.phases.iter().map(|p| p + 0.5 * PI).collect();
        let values = line_sum(terms, &terms.amplitudes, &terms.phases, m, dx, j0, len);
        let slopes = line_sum(terms, &slope_amp, &slope_phase, m, dx, j0, len);
        let nodes = values
            .iter()
            .zip(&slopes)
            .map(|(v, d)| [*v, d * dx])
            .collect();
        Ok(GridProfile {
            dx,
            inv_dx: 1.0 / dx,
            j0,
            nodes,
        })
    }

    /// Interval index, local coordinate t ∈ [0, 1] and its end nodes at `x` (clamped).
    #[inline]
    fn interval(&self, x: f64) -> (f64, [f64; 2], [f64; 2]) {
        let u = x * self.inv_dx - self.j0 as f64;
        let last = self.nodes.len() - 2;
        // `u as usize` is ⌊u⌋ clamped at 0 (it truncates and saturates, NaN → 0), without
        // the libm call `floor` is on the x86-64 baseline (1 % of a run).
        let i = (u as usize).min(last);
        let t = (u - i as f64).clamp(0.0, 1.0);
        (t, self.nodes[i], self.nodes[i + 1])
    }

    /// Value and slope at `x` by cubic Hermite interpolation (clamped to the grid).
    #[inline]
    pub fn value_and_slope(&self, x: f64) -> (f64, f64) {
        let (t, [y0, m0], [y1, m1]) = self.interval(x);
        let t2 = t * t;
        let dv = (6.0 * t2 - 6.0 * t) * y0
            + (3.0 * t2 - 4.0 * t + 1.0) * m0
            + (-6.0 * t2 + 6.0 * t) * y1
            + (3.0 * t2 - 2.0 * t) * m1;
        (self.value(x), dv * self.inv_dx)
    }

    /// Value at `x` (the Hermite value alone: the per-pole query needs no slope).
    #[inline]
    pub fn value(&self, x: f64) -> f64 {
        let (t, [y0, m0], [y1, m1]) = self.interval(x);
        let t2 = t * t;
        let t3 = t2 * t;
        (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * m1
    }
}

/// Σ_k amp_k cos(Ω_k x_j + ph_k) on `x_j = j·dx`, j = j0 … j0 + len − 1, via two inverse
/// real FFTs of length `m` (Re z and Im z of the periodic envelope).
fn line_sum(
    terms: &SpectralTerms,
    amp: &[f64],
    phase: &[f64],
    m: usize,
    dx: f64,
    j0: i64,
    len: usize,
) -> Vec<f64> {
    let mut planner = RealFftPlanner::<f64>::new();
    let c2r = planner.plan_fft_inverse(m);
    let envelope = |shift: f64| {
        let mut spec = c2r.make_input_vec();
        for k in 0..amp.len() {
            spec[k + 1] = Complex::from_polar(0.5 * amp[k], phase[k] + shift);
        }
        let mut out = c2r.make_output_vec();
        c2r.process(&mut spec, &mut out)
            .expect("spectrum sized by the planner, zero imaginary DC and Nyquist");
        out
    };
    let re = envelope(0.0);
    let im = envelope(-0.5 * PI);
    (0..len)
        .map(|i| {
            let j = j0 + i as i64;
            let jm = j.rem_euclid(m as i64) as usize;
            let (s, c) = (terms.omega0 * j as f64 * dx).sin_cos();
            c * re[jm] - s * im[jm]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    /// The interval index `u as usize` is the ⌊u⌋ clamped at 0 it replaces.
    #[test]
    fn truncation_is_the_clamped_floor() {
        let mut us = vec![0.0, -0.0, -0.5, -1.5, 0.5, 1.0, 1e300, -1e300, f64::NAN];
        us.extend([f64::INFINITY, f64::NEG_INFINITY, 1.0 - f64::EPSILON / 2.0]);
        us.extend((-500..3000).map(|k| k as f64 * 0.731 - 0.003 * (k % 5) as f64));
        for u in us {
            assert_eq!(u as usize, u.floor().max(0.0) as usize, "{u}");
        }
    }
}
