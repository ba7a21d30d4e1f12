//! Trajectory frames against finite differences of the geometry in time, and the
//! balanced-curve / curve-entry limit cases of physics.md §4.

use guideway::track::presets::*;
use guideway::track::*;
use nalgebra::{Matrix3, Vector3};

const G: f64 = 9.81;

fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    // Skew part of m as a vector.
    Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) * 0.5
}

/// Fourth-order central first derivative.
fn d1<T>(f: impl Fn(f64) -> T, h: f64) -> T
where
    T: std::ops::Sub<Output = T> + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>,
{
    (f(-2.0 * h) - f(2.0 * h) + (f(h) - f(-h)) * 8.0) * (1.0 / (12.0 * h))
}

/// Fourth-order central second derivative.
fn d2<T>(f: impl Fn(f64) -> T, h: f64) -> T
where
    T: std::ops::Sub<Output = T> + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>,
{
    ((f(h) + f(-h)) * 16.0 - f(0.0) * 30.0 - f(2.0 * h) - f(-2.0 * h)) * (1.0 / (12.0 * h * h))
}

/// Ω from Rᵀ·Ṙ with Ṙ by fourth-order central differences in time.
fn omega_numeric(
    route: &Route,
    o: FrameOrigin,
    s0: f64,
    v0: f64,
    a: f64,
    t: f64,
    h: f64,
) -> Vector3<f64> {
    let r = TrajectoryFrame::along(route, o, s0, v0, a, t).rotation;
    let rdot = d1(
        |dt| TrajectoryFrame::along(route, o, s0, v0, a, t + dt).rotation,
        h,
    );
    vee(&(r.transpose() * rdot))
}

/// Every frame quantity against fourth-order central differences along s(t) = s0 + v t + a t²/2 on
/// the SML transition at 300 km/h with a = 0.8 m/s², for all origins; h = 0.002 s.
/// Tolerances (truncation O(h⁴) + round-off): velocity 1e-6 m/s, acceleration 1e-5 m/s²,
/// Ω 1e-9 rad/s, Ω̇ 1e-8 rad/s².
#[test]
fn frame_matches_finite_differences() {
    let route = Route::build(&sml_transition(0.0)).unwrap();
    let (v0, a, h) = (300.0 / 3.6, 0.8, 0.002);
    let origins = [
        FrameOrigin::Centreline,
        FrameOrigin::InnerRail,
        FrameOrigin::Rail(Side::Right),
    ];
    for o in origins {
        for s0 in [30.0, 80.0, 160.0, 210.0, 300.0, 390.0] {
            let f = TrajectoryFrame::along(&route, o, s0, v0, a, 0.0);
            let pos = |t: f64| TrajectoryFrame::along(&route, o, s0, v0, a, t).position;
            let vel = d1(pos, h);
            let acc = d2(pos, h);
            assert!(
                (vel - f.velocity).norm() < 1e-6,
                "{o:?} s={s0}: v {vel:?} vs {:?}",
                f.velocity
            );
            assert!(
                (acc - f.acceleration).norm() < 1e-5,
                "{o:?} s={s0}: a {acc:?} vs {:?}",
                f.acceleration
            );
            let om = omega_numeric(&route, o, s0, v0, a, 0.0, h);
            assert!(
                (om - f.omega).norm() < 1e-9,
                "{o:?} s={s0}: Ω {om:?} vs {:?}",
                f.omega
            );
            let omd = d1(|t| omega_numeric(&route, o, s0, v0, a, t, h), h);
            assert!(
                (omd - f.omega_dot).norm() < 1e-8,
                "{o:?} s={s0}: Ω̇ {omd:?} vs {:?}",
                f.omega_dot
            );
            // Local acceleration is the global one in frame axes.
            assert!((f.rotation * f.acceleration_local() - f.acceleration).norm() < 1e-12);
        }
    }
    // The inner rail frame sits on the level rail, hg/2 left of the centreline.
    let f = TrajectoryFrame::at(&route, FrameOrigin::InnerRail, 200.0, v0, 0.0);
    assert!(f.position.z.abs() < 1e-12 && (f.offset.y - SML_GAUGE / 2.0).abs() < 1e-15);
}

/// Balanced cant tan φ = v²/(gR): the specific force in the frame has no lateral
/// component (1e-12 m/s²) and its normal component is √((v²/R)² + g²); with the SML 12°
/// the lateral one is the unbalanced acceleration v²/R·cos φ − g sin φ.
#[test]
fn balanced_curve_has_no_lateral_specific_force() {
    let v = 300.0 / 3.6;
    let r = 3300.0;
    let phi = (v * v / (G * r)).atan();
    for radius in [r, -r] {
        let route = Route::build(&sml_circular_case(200.0, radius, Cant::Angle(phi))).unwrap();
        for o in [FrameOrigin::Centreline, FrameOrigin::InnerRail] {
            let f = TrajectoryFrame::at(&route, o, 100.0, v, 0.0);
            let rho = -f.offset; // the point on the centreline
            let sf = f.specific_force_local(rho, G);
            assert!(
                sf.y.abs() < 1e-12 && sf.x.abs() < 1e-12,
                "{o:?} R={radius}: {sf:?}"
            );
            assert!((sf.z - ((v * v / r).powi(2) + G * G).sqrt()).abs() < 1e-12);
        }
    }
    let route = Route::build(&sml_circular_default()).unwrap();
    let f = TrajectoryFrame::at(&route, FrameOrigin::Centreline, 50.0, v, 0.0);
    let sf = f.specific_force_local(Vector3::zeros(), G);
    let p12 = 12f64.to_radians();
    assert!((sf.y - (v * v / r * p12.cos() - G * p12.sin())).abs() < 1e-12);
    assert!((sf.y - f.track.unbalanced_lateral_acceleration(v, G)).abs() < 1e-12);
}

/// Entering an uncanted circle without transition: the lateral frame acceleration steps
/// from 0 to v²/R (towards the centre); yaw rate v/R.
#[test]
fn curve_entry_without_transition_steps_by_v2_over_r() {
    let v = 300.0 / 3.6;
    let route = Route::build(&RouteSpec::new(SML_GAUGE).straight(100.0).circular(
        100.0,
        3300.0,
        Cant::ZERO,
    ))
    .unwrap();
    let before = TrajectoryFrame::at(&route, FrameOrigin::Centreline, 99.999, v, 0.0);
    let after = TrajectoryFrame::at(&route, FrameOrigin::Centreline, 100.001, v, 0.0);
    assert!(before.acceleration_local().norm() < 1e-12);
    assert!((after.acceleration_local().y - v * v / 3300.0).abs() < 1e-9);
    assert!((after.omega.z - v / 3300.0).abs() < 1e-15);
}

/// Orders of magnitude on the SML transition at 300 km/h (physics.md §4): v²k = 2.10 m/s²
/// on the circle, peak roll acceleration ≈ 0.066 rad/s² (v²·Δφ·2π/L0², 1 %), which is
/// v²·φ″ at ξ = 1/4 and 3/4.
#[test]
fn sml_transition_orders_of_magnitude() {
    let v = 300.0 / 3.6;
    let route = Route::build(&sml_transition(0.0)).unwrap();
    let circ = TrajectoryFrame::at(&route, FrameOrigin::InnerRail, route.length() - 1.0, v, 0.0);
    let horiz = circ.acceleration.xy().norm();
    assert!((horiz - v * v / 3300.0).abs() / horiz < 1e-3 + 1.12 / 3300.0);
    assert!((v * v / 3300.0 - 2.104).abs() < 1e-3);
    let peak = (0..=3715)
        .map(|i| SML_SPAN + 0.1 * i as f64)
        .map(|s| {
            TrajectoryFrame::at(&route, FrameOrigin::InnerRail, s, v, 0.0)
                .omega_dot
                .x
                .abs()
        })
        .fold(0.0, f64::max);
    let dphi = (SML_GAUGE * 12f64.to_radians().sin() / SML_GAUGE).asin();
    let expected = v * v * dphi * 2.0 * std::f64::consts::PI / SML_TRANSITION_LENGTH.powi(2);
    assert!(
        (peak - expected).abs() / expected < 0.01,
        "peak {peak} vs {expected}"
    );
    assert!((peak - 0.066).abs() < 0.001);
}
