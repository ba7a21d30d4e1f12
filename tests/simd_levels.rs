//! `GUIDEWAY_SIMD` caps the viaduct's vector kernels (AVX-512, AVX2 + FMA, the portable
//! loops), so one machine runs what a machine of another kind would. Each level sums the
//! dense rail-DOF products in its own order, so the levels agree to rounding, not bit for
//! bit: here one SML car over two coarse shell spans (the substructured stepper, whose
//! per-step products are the hand-written kernels), every level the CPU has against the
//! widest, channel by channel within 1e-7 of the channel's peak (seen: 5e-9), and the
//! levels below the widest differ from it somewhere (else the cap did not take).

use std::path::Path;
use std::process::Command;

const SCRIPT: &str = "preset sml\nset T cars=1\nset V spans=2 girder=shell mesh=coarse\n\
solver dt=2e-4 s duration=0.2 s\nprobe girder[1].mid.az girder[1].mid.uz deck[1].bracket.az\n\
run\nexport csv \"out.csv\"\n";

/// The exported channels (one row per step, the time column dropped) at `level`.
fn run_at(dir: &Path, level: &str) -> Vec<Vec<f64>> {
    std::fs::write(dir.join("t.gw"), SCRIPT).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_guideway"))
        .args(["-q", "run", "t.gw"])
        .current_dir(dir)
        .env("GUIDEWAY_SIMD", level)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{level}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.join("out.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| l.split(',').skip(1).map(|v| v.parse().unwrap()).collect())
        .collect()
}

/// The levels this CPU has, narrowest first.
fn levels() -> Vec<&'static str> {
    use guideway::viaduct::kernels::SimdLevel;
    let top = SimdLevel::detected();
    [SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512]
        .into_iter()
        .filter(|l| *l <= top)
        .map(SimdLevel::name)
        .collect()
}

#[test]
fn every_kernel_level_gives_the_widest_levels_result_to_rounding() {
    let dir = std::env::temp_dir().join(format!("guideway-simd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let levels = levels();
    let widest = run_at(&dir, levels.last().unwrap());
    let channels = widest[0].len();
    let peak: Vec<f64> = (0..channels)
        .map(|j| widest.iter().map(|r| r[j].abs()).fold(0.0, f64::max))
        .collect();
    assert!(peak.iter().all(|&p| p > 0.0), "a silent channel: {peak:?}");
    for level in &levels[..levels.len() - 1] {
        let got = run_at(&dir, level);
        assert_eq!(got.len(), widest.len());
        let mut differs = false;
        for (g, w) in got.iter().zip(&widest) {
            for j in 0..channels {
                let d = (g[j] - w[j]).abs();
                assert!(
                    d <= 1e-7 * peak[j],
                    "{level}, channel {j}: {} vs {}",
                    g[j],
                    w[j]
                );
                differs |= g[j].to_bits() != w[j].to_bits();
            }
        }
        assert!(differs, "{level}: bit for bit the widest level's result");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_unknown_level_is_a_usage_error_with_the_choices() {
    let out = Command::new(env!("CARGO_BIN_EXE_guideway"))
        .args(["check", "-"])
        .env("GUIDEWAY_SIMD", "avx3")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("GUIDEWAY_SIMD=\"avx3\"") && err.contains("baseline, avx2 or avx512"));
}
