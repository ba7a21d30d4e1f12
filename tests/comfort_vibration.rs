//! EN 12299 weightings and N_MV, Sperling's index and the deck acceleration check, each
//! against a pure sine whose weighted value is computed by hand from the transfer function.

use std::f64::consts::PI;

use guideway::analysis::filter::zero_phase_lowpass_gain;
use guideway::analysis::sperling::sperling_weighting;
use guideway::analysis::{
    deck_acceleration_check, en1990_cutoff, mean_comfort, sperling_index, ComfortRating, DeckTrack,
    MeanComfortOptions, SperlingDirection, Weighting,
};

fn sine(amplitude: f64, f: f64, dt: f64, duration: f64) -> Vec<f64> {
    let n = (duration / dt).round() as usize;
    (0..n)
        .map(|i| amplitude * (2.0 * PI * f * i as f64 * dt).sin())
        .collect()
}

/// |Hh|·|Hl| of the Butterworth band limits (0.4 Hz, 100 Hz) at f.
fn band_limits(f: f64) -> f64 {
    1.0 / (1.0 + (0.4 / f).powi(4)).sqrt() / (1.0 + (f / 100.0).powi(4)).sqrt()
}

/// Wd at 2 Hz = f3 = f4: |1 + j|/|j/Q4| = √2·Q4 for the transition.
fn wd_at_2hz() -> f64 {
    band_limits(2.0) * 2f64.sqrt() * 0.63
}

/// Wb at 4 Hz = f6: step |f5² − f6² + j f5 f6/Q5|·Q6/f6², transition at 4/16.
fn wb_at_4hz() -> f64 {
    let step =
        ((2.5f64.powi(2) - 16.0).powi(2) + (2.5 * 4.0 / 0.9f64).powi(2)).sqrt() * 0.95 / 16.0;
    let r: f64 = 4.0 / 16.0;
    let transition = (1.0 + r * r).sqrt() / ((1.0 - r * r).powi(2) + (r / 0.55).powi(2)).sqrt();
    1.024 * band_limits(4.0) * step * transition
}

#[test]
fn weighting_factors_match_hand_values() {
    assert!((Weighting::Wd.magnitude(2.0) - wd_at_2hz()).abs() < 1e-12);
    assert!(
        (Weighting::Wd.magnitude(2.0) - 0.890).abs() < 1e-3,
        "ISO 2631-1 table"
    );
    assert!((Weighting::Wb.magnitude(4.0) - wb_at_4hz()).abs() < 1e-12);
    // Asymptotes: Wd ≈ 1 near 1 Hz, Wb ≈ K·(f5/f6)² = 0.4 at low frequency.
    assert!((Weighting::Wd.magnitude(1.0) - 1.011).abs() < 2e-3);
    assert!((Weighting::Wb.magnitude(1.0) / (1.024 * 0.390625) - 1.0).abs() < 0.05);
}

#[test]
fn digital_weighting_reproduces_the_analog_gain() {
    let dt = 1e-3;
    for (w, f) in [
        (Weighting::Wd, 2.0),
        (Weighting::Wd, 7.3),
        (Weighting::Wb, 4.0),
        (Weighting::Wb, 12.0),
    ] {
        let y = w.apply(&sine(1.0, f, dt, 30.0), dt).unwrap();
        let tail = &y[20_000..];
        let peak = tail.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            (peak / w.magnitude(f) - 1.0).abs() < 2e-3,
            "{w:?} {f} Hz: {peak}"
        );
    }
    assert!(
        Weighting::Wb.apply(&[0.0; 10], 0.05).is_err(),
        "16 Hz section above Nyquist"
    );
}

#[test]
fn n_mv_of_pure_sines() {
    // x: 0.3 m/s² at 2 Hz, y: 0.2 m/s² at 2 Hz, z: 0.5 m/s² at 4 Hz; 5 s blocks hold whole
    // periods, so each block r.m.s. is amplitude·|W|/√2 once the filters have settled.
    let dt = 1e-3;
    let (ax, ay, az) = (
        sine(0.3, 2.0, dt, 60.0),
        sine(0.2, 2.0, dt, 60.0),
        sine(0.5, 4.0, dt, 60.0),
    );
    let opts = MeanComfortOptions {
        discard_start: 10.0,
        ..Default::default()
    };
    let r = mean_comfort(&ax, &ay, &az, dt, &opts).unwrap();
    assert_eq!(r.x.block_rms.len(), 10);
    let s = 0.5f64.sqrt();
    let (x, y, z) = (
        0.3 * wd_at_2hz() * s,
        0.2 * wd_at_2hz() * s,
        0.5 * wb_at_4hz() * s,
    );
    let expected = 6.0 * (x * x + y * y + z * z).sqrt();
    assert!(
        (r.n_mv / expected - 1.0).abs() < 2e-3,
        "{} vs {expected}",
        r.n_mv
    );
    assert_eq!(r.rating, ComfortRating::of(expected));
    assert_eq!(r.rating, ComfortRating::Medium);
    // Errors: length mismatch and too short a record.
    assert!(mean_comfort(&ax, &ay[..100], &az, dt, &opts).is_err());
    assert!(mean_comfort(
        &ax[..3000],
        &ay[..3000],
        &az[..3000],
        dt,
        &MeanComfortOptions::default()
    )
    .is_err());
}

#[test]
fn percentile_interpolates_between_order_statistics() {
    use guideway::analysis::mean_comfort::percentile;
    let v: Vec<f64> = (1..=21).rev().map(|i| i as f64).collect();
    assert_eq!(percentile(&v, 95.0), 20.0);
    assert_eq!(percentile(&v, 50.0), 11.0);
    assert!((percentile(&[0.0, 1.0], 95.0) - 0.95).abs() < 1e-15);
}

#[test]
fn sperling_index_of_a_pure_sine_and_of_two_lines() {
    // 0.5 m/s² at 5 Hz on a spectral line (20 s record, 0.05 Hz lines).
    let dt = 1e-3;
    let a = sine(0.5, 5.0, dt, 20.0);
    let f2 = 25.0f64;
    let fv = 0.588
        * ((1.911 * f2 + (0.25 * f2).powi(2))
            / ((1.0 - 0.277 * f2).powi(2) + (1.563f64 * 5.0 - 0.0368 * 125.0).powi(2)))
        .sqrt();
    assert!((sperling_weighting(5.0, SperlingDirection::Vertical) - fv).abs() < 1e-14);
    let expected = 0.896 * (50f64.powi(3) * fv / 5.0).powf(0.1);
    let r = sperling_index(&a, dt, SperlingDirection::Vertical, (0.5, 30.0)).unwrap();
    assert!((r.wz - expected).abs() < 1e-6, "{} vs {expected}", r.wz);
    let lat = sperling_index(&a, dt, SperlingDirection::Lateral, (0.5, 30.0)).unwrap();
    assert!((lat.wz - expected * 1.25f64.powf(0.1)).abs() < 1e-6);
    // Tenth powers add over lines.
    let b = sine(0.3, 2.0, dt, 20.0);
    let both: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + y).collect();
    let wb = sperling_index(&b, dt, SperlingDirection::Vertical, (0.5, 30.0))
        .unwrap()
        .wz;
    let w = sperling_index(&both, dt, SperlingDirection::Vertical, (0.5, 30.0))
        .unwrap()
        .wz;
    assert!((w - (expected.powi(10) + wb.powi(10)).powf(0.1)).abs() < 1e-6);
}

#[test]
fn zero_phase_lowpass_halves_at_the_cutoff_without_delay() {
    // Forward-backward Butterworth: |H|² = 1/2 at fc exactly (pre-warped), zero phase.
    use guideway::analysis::filter::zero_phase_lowpass;
    let dt = 1e-4;
    let x = sine(2.0, 30.0, dt, 2.0);
    let y = zero_phase_lowpass(&x, dt, 30.0);
    assert!((zero_phase_lowpass_gain(30.0, dt, 30.0) - 0.5).abs() < 1e-12);
    for i in 3000..17000 {
        assert!(
            (y[i] - 0.5 * x[i]).abs() < 1e-3,
            "sample {i}: {} vs {}",
            y[i],
            0.5 * x[i]
        );
    }
}

#[test]
fn deck_check_filters_the_pole_passing_line() {
    // 3 m/s² at 6 Hz plus 4 m/s² at 463 Hz: 7 m/s² raw (fails 5 m/s²); low-passed at 30 Hz
    // the 463 Hz line is gone (gain (30/463)⁴ ≈ 2e-5) and the check passes.
    let dt = 1e-4;
    let n = 20_000;
    let a: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            3.0 * (2.0 * PI * 6.0 * t).sin() + 4.0 * (2.0 * PI * 463.0 * t).sin()
        })
        .collect();
    let cutoff = en1990_cutoff(6.0, Some(25.0));
    assert_eq!(cutoff, 30.0);
    assert_eq!(en1990_cutoff(24.0, Some(30.0)), 36.0);
    let r = deck_acceleration_check(&a, dt, cutoff, DeckTrack::DirectFastening.limit()).unwrap();
    let g6 = zero_phase_lowpass_gain(6.0, dt, cutoff);
    let g463 = zero_phase_lowpass_gain(463.0, dt, cutoff);
    // Odd-reflection padding leaves ≈ 0.1 % at the record ends, where this peak happens to be.
    assert!(
        (r.peak.value.abs() - 3.0 * g6).abs() < 4.0 * g463 + 6e-3,
        "{:?}",
        r.peak
    );
    // The peak sits on a crest of the 6 Hz sine: t = (1/4 + k/2)/6.
    let phase = (r.peak.time * 6.0 * 2.0 - 0.5).rem_euclid(1.0);
    assert!(phase.min(1.0 - phase) < 0.01, "{}", r.peak.time);
    assert!(r.passes);
    let unfiltered = deck_acceleration_check(&a, dt, 4000.0, 5.0).unwrap();
    assert!(!unfiltered.passes && unfiltered.peak.value.abs() > 6.5);
    assert!(
        deck_acceleration_check(&a, dt, cutoff, 3.5)
            .unwrap()
            .utilisation
            < 0.9
    );
}
