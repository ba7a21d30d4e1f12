//! Power spectral density of a uniformly sampled channel (Welch's method: Hann
//! windows, 50 % overlap, one-sided, density scaling so that ∫PSD df = variance).

use realfft::RealFftPlanner;

#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    pub freq: Vec<f64>,
    /// One-sided PSD in unit²/Hz.
    pub psd: Vec<f64>,
    pub segment: usize,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpectrumError {
    #[error("too few samples ({0}) for a spectrum: need at least 16")]
    TooShort(usize),
    #[error("the time step must be positive and uniform")]
    BadStep,
}

/// Welch PSD with segments of `segment` samples (a power of two is fastest); `None`
/// picks the largest power of two not above half the record (≥ 3 averaged segments
/// with the overlap): resolution matters more than smoothness for finding lines.
pub fn welch(values: &[f64], dt: f64, segment: Option<usize>) -> Result<Spectrum, SpectrumError> {
    let n = values.len();
    if n < 16 {
        return Err(SpectrumError::TooShort(n));
    }
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(SpectrumError::BadStep);
    }
    let seg = segment
        .unwrap_or_else(|| {
            let mut s = 16usize;
            while s * 2 * 2 <= n {
                s *= 2;
            }
            s
        })
        .min(n)
        .max(8);
    let mean = values.iter().sum::<f64>() / n as f64;
    let window: Vec<f64> = (0..seg)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / seg as f64).cos())
        .collect();
    let wpow: f64 = window.iter().map(|w| w * w).sum();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(seg);
    let mut input = fft.make_input_vec();
    let mut output = fft.make_output_vec();
    let mut acc = vec![0.0; seg / 2 + 1];
    let step = (seg / 2).max(1);
    let mut count = 0;
    let mut start = 0;
    while start + seg <= n {
        for i in 0..seg {
            input[i] = (values[start + i] - mean) * window[i];
        }
        fft.process(&mut input, &mut output)
            .expect("buffers sized by the planner");
        for (a, c) in acc.iter_mut().zip(&output) {
            *a += c.norm_sqr();
        }
        count += 1;
        start += step;
    }
    let scale = dt / (wpow * count as f64);
    let psd: Vec<f64> = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let one_sided = if k == 0 || (seg % 2 == 0 && k == seg / 2) {
                1.0
            } else {
                2.0
            };
            a * scale * one_sided
        })
        .collect();
    let df = 1.0 / (seg as f64 * dt);
    Ok(Spectrum {
        freq: (0..psd.len()).map(|k| k as f64 * df).collect(),
        psd,
        segment: seg,
    })
}

/// Peaks more than this far below the highest one are numerical noise, not lines.
const PEAK_FLOOR: f64 = 1e-10;

/// The `count` highest local maxima up to `fmax`, highest first, as (frequency, PSD).
pub fn peaks(s: &Spectrum, count: usize, fmax: f64) -> Vec<(f64, f64)> {
    let top = s.psd.iter().skip(1).cloned().fold(0.0, f64::max);
    let mut p: Vec<(f64, f64)> = (1..s.psd.len().saturating_sub(1))
        .filter(|&k| s.freq[k] <= fmax && s.psd[k] > PEAK_FLOOR * top)
        .filter(|&k| s.psd[k] > s.psd[k - 1] && s.psd[k] >= s.psd[k + 1])
        .map(|k| (s.freq[k], s.psd[k]))
        .collect();
    p.sort_by(|a, b| b.1.total_cmp(&a.1));
    p.truncate(count);
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_peak_at_its_frequency_with_its_variance() {
        let dt = 1e-3;
        let (f0, amp) = (37.0, 2.0);
        let x: Vec<f64> = (0..16384)
            .map(|i| amp * (2.0 * std::f64::consts::PI * f0 * i as f64 * dt).sin())
            .collect();
        let s = welch(&x, dt, None).unwrap();
        let top = peaks(&s, 1, f64::INFINITY)[0];
        let df = s.freq[1];
        assert!(
            (top.0 - f0).abs() <= df,
            "peak {} Hz, expected {f0} ± {df}",
            top.0
        );
        // Parseval: ∫ PSD df equals the variance amp²/2 (Hann leakage is inside the sum).
        let var: f64 = s.psd.iter().sum::<f64>() * df;
        assert!(
            (var - amp * amp / 2.0).abs() < 0.02 * amp * amp / 2.0,
            "variance {var}"
        );
    }
}
