//! Centred moving averages of uniformly sampled signals.
//!
//! The signal is taken as the piecewise-linear interpolant of its samples, and the average
//! over [t − T/2, t + T/2] is its exact integral divided by T. This works for any window,
//! not only whole numbers of samples, and is exact for signals that are linear between
//! samples (which the tests use to compare against closed forms).

use serde::{Deserialize, Serialize};

/// A series on its own time grid (the averaged series are shorter than the input).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Series {
    /// Sample times, s.
    pub time: Vec<f64>,
    /// Values at those times.
    pub values: Vec<f64>,
}

/// A peak of |x|: the signed value where |x| is largest and when.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Peak {
    /// Value with its sign, in the unit of the series.
    pub value: f64,
    /// Time of the peak, s.
    pub time: f64,
}

impl Series {
    /// The sample with the largest absolute value (None if empty).
    pub fn peak_abs(&self) -> Option<Peak> {
        let (i, _) = self
            .values
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
        Some(Peak {
            value: self.values[i],
            time: self.time[i],
        })
    }
}

/// Running integral of the linear interpolant of `x`, evaluable at any time.
pub(crate) struct RunningIntegral<'a> {
    x: &'a [f64],
    cumulative: Vec<f64>,
    dt: f64,
}

impl<'a> RunningIntegral<'a> {
    /// Cumulative trapezoidal integral from the first sample (time 0).
    pub(crate) fn new(x: &'a [f64], dt: f64) -> Self {
        let mut cumulative = Vec::with_capacity(x.len());
        let mut sum = 0.0;
        cumulative.push(0.0);
        for w in x.windows(2) {
            sum += 0.5 * dt * (w[0] + w[1]);
            cumulative.push(sum);
        }
        Self { x, cumulative, dt }
    }

    /// ∫₀ᵗ x dt for t in [0, (n − 1)·dt] (clamped).
    pub(crate) fn at(&self, t: f64) -> f64 {
        let n = self.x.len();
        if n < 2 {
            return 0.0;
        }
        let u = (t / self.dt).clamp(0.0, (n - 1) as f64);
        let i = (u.floor() as usize).min(n - 2);
        let theta = u - i as f64;
        let (x0, x1) = (self.x[i], self.x[i + 1]);
        self.cumulative[i] + self.dt * (theta * x0 + 0.5 * theta * theta * (x1 - x0))
    }
}

/// Centred moving average of window `window` (s) at every sample time where the window
/// fits inside the record. Times are relative to the first sample.
pub fn centred_moving_average(x: &[f64], dt: f64, window: f64) -> Series {
    let integral = RunningIntegral::new(x, dt);
    let duration = dt * (x.len().saturating_sub(1)) as f64;
    let half = 0.5 * window;
    let mut out = Series::default();
    // Tolerance so that a window ending exactly on the last sample is kept.
    let eps = 1e-9 * dt;
    for i in 0..x.len() {
        let t = i as f64 * dt;
        if t - half < -eps || t + half > duration + eps {
            continue;
        }
        out.time.push(t);
        out.values
            .push((integral.at(t + half) - integral.at(t - half)) / window);
    }
    out
}
