//! The inner loops of the modal and substructured steppers (y += a·x, and one, two or
//! three dot products with one vector), with an AVX2/FMA version chosen at run time when
//! the CPU has it (the crate is built for the x86-64 baseline, which only has SSE2).

/// The instruction sets the viaduct's kernels are written for, narrowest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum SimdLevel {
    /// The x86-64 baseline (SSE2, no FMA): portable loops.
    Baseline,
    /// AVX2 with FMA.
    Avx2,
    /// AVX-512F (with AVX2 and FMA).
    Avx512,
}

impl SimdLevel {
    /// The name `GUIDEWAY_SIMD` takes: `baseline`, `avx2` or `avx512`.
    pub fn name(self) -> &'static str {
        match self {
            SimdLevel::Baseline => "baseline",
            SimdLevel::Avx2 => "avx2",
            SimdLevel::Avx512 => "avx512",
        }
    }

    /// The level of that name, if it is one.
    pub fn from_name(s: &str) -> Option<Self> {
        [SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512]
            .into_iter()
            .find(|l| l.name() == s.trim().to_ascii_lowercase())
    }

    /// The widest level this CPU has.
    pub fn detected() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            let avx2 =
                std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
            match (avx2, std::is_x86_feature_detected!("avx512f")) {
                (true, true) => SimdLevel::Avx512,
                (true, false) => SimdLevel::Avx2,
                _ => SimdLevel::Baseline,
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            SimdLevel::Baseline
        }
    }
}

/// The widest level the kernels may use (set once, before the first kernel runs).
static CAP: std::sync::OnceLock<SimdLevel> = std::sync::OnceLock::new();

/// Caps guideway's own kernels at `level` for this process, so that a machine runs (and
/// times) the kernels another kind of CPU would; each level sums in its own order, so the
/// levels agree to rounding. The linear-algebra library's dense and sparse kernels (faer)
/// choose their own width and are not capped. Returns the level now in force: the first
/// cap, or the detected level if a kernel already ran (the level cannot change mid-run).
pub fn cap_simd(level: SimdLevel) -> SimdLevel {
    *CAP.get_or_init(|| SimdLevel::detected().min(level))
}

/// The level the kernels run at: the detected one, or lower if [`cap_simd`] asked.
pub fn simd_level() -> SimdLevel {
    *CAP.get_or_init(SimdLevel::detected)
}

/// Whether the AVX2 + FMA kernels can run here.
pub fn simd_available() -> bool {
    simd_level() >= SimdLevel::Avx2
}

/// Whether the AVX-512 kernels can run here.
pub fn avx512_available() -> bool {
    simd_level() >= SimdLevel::Avx512
}

/// y += a x.
#[inline]
pub fn axpy(simd: bool, y: &mut [f64], a: f64, x: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    if simd {
        // SAFETY: `simd` is only true when `simd_available()` found AVX2 and FMA.
        unsafe { axpy_avx2(y, a, x) };
        return;
    }
    let _ = simd;
    for (v, w) in y.iter_mut().zip(x) {
        *v += a * w;
    }
}

/// r·a, with four independent partial sums (one chain would wait on each FMA's latency).
#[inline]
pub fn dot(simd: bool, r: &[f64], a: &[f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if simd {
        // SAFETY: as in `axpy`.
        return unsafe { dot_avx2(r, a) };
    }
    let _ = simd;
    let mut s = [0.0; 8];
    let n8 = r.len().min(a.len()) / 8 * 8;
    for j in (0..n8).step_by(8) {
        for l in 0..8 {
            s[l] += r[j + l] * a[j + l];
        }
    }
    let mut u = s.iter().sum::<f64>();
    for j in n8..r.len().min(a.len()) {
        u += r[j] * a[j];
    }
    u
}

/// (r·a, r·b, r·c), one pass over r.
#[inline]
pub fn dot3(simd: bool, r: &[f64], a: &[f64], b: &[f64], c: &[f64]) -> (f64, f64, f64) {
    #[cfg(target_arch = "x86_64")]
    if simd {
        // SAFETY: as in `axpy`.
        return unsafe { dot3_avx2(r, a, b, c) };
    }
    let _ = simd;
    let (u, v) = dot2_portable(r, a, b);
    (u, v, dot(false, r, c))
}

/// (r·a, r·b).
#[inline]
pub fn dot2(simd: bool, r: &[f64], a: &[f64], b: &[f64]) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    if simd {
        // SAFETY: as in `axpy`.
        return unsafe { dot2_avx2(r, a, b) };
    }
    let _ = simd;
    dot2_portable(r, a, b)
}

/// Independent partial sums so the adds do not wait on each other.
#[inline(always)]
fn dot2_portable(r: &[f64], a: &[f64], b: &[f64]) -> (f64, f64) {
    let mut su = [0.0; 8];
    let mut sv = [0.0; 8];
    let n8 = r.len().min(a.len()).min(b.len()) / 8 * 8;
    for j in (0..n8).step_by(8) {
        for l in 0..8 {
            su[l] += r[j + l] * a[j + l];
            sv[l] += r[j + l] * b[j + l];
        }
    }
    let (mut u, mut v) = (su.iter().sum::<f64>(), sv.iter().sum::<f64>());
    for j in n8..r.len().min(a.len()).min(b.len()) {
        u += r[j] * a[j];
        v += r[j] * b[j];
    }
    (u, v)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn axpy_avx2(y: &mut [f64], a: f64, x: &[f64]) {
    use std::arch::x86_64::*;
    let n = y.len().min(x.len());
    let n4 = n / 4 * 4;
    let va = _mm256_set1_pd(a);
    let (py, px) = (y.as_mut_ptr(), x.as_ptr());
    let mut j = 0;
    while j < n4 {
        // SAFETY: j + 4 ≤ n4 ≤ both lengths.
        let v = _mm256_fmadd_pd(va, _mm256_loadu_pd(px.add(j)), _mm256_loadu_pd(py.add(j)));
        _mm256_storeu_pd(py.add(j), v);
        j += 4;
    }
    for k in n4..n {
        y[k] = x[k].mul_add(a, y[k]);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn dot2_avx2(r: &[f64], a: &[f64], b: &[f64]) -> (f64, f64) {
    use std::arch::x86_64::*;
    let n = r.len().min(a.len()).min(b.len());
    let n8 = n / 8 * 8;
    let (pr, pa, pb) = (r.as_ptr(), a.as_ptr(), b.as_ptr());
    let (mut u0, mut u1, mut v0, mut v1) = (
        _mm256_setzero_pd(),
        _mm256_setzero_pd(),
        _mm256_setzero_pd(),
        _mm256_setzero_pd(),
    );
    let mut j = 0;
    while j < n8 {
        // SAFETY: j + 8 ≤ n8 ≤ all three lengths.
        let r0 = _mm256_loadu_pd(pr.add(j));
        let r1 = _mm256_loadu_pd(pr.add(j + 4));
        u0 = _mm256_fmadd_pd(r0, _mm256_loadu_pd(pa.add(j)), u0);
        u1 = _mm256_fmadd_pd(r1, _mm256_loadu_pd(pa.add(j + 4)), u1);
        v0 = _mm256_fmadd_pd(r0, _mm256_loadu_pd(pb.add(j)), v0);
        v1 = _mm256_fmadd_pd(r1, _mm256_loadu_pd(pb.add(j + 4)), v1);
        j += 8;
    }
    let mut lanes = [0.0; 4];
    _mm256_storeu_pd(lanes.as_mut_ptr(), _mm256_add_pd(u0, u1));
    let mut u = lanes.iter().sum::<f64>();
    _mm256_storeu_pd(lanes.as_mut_ptr(), _mm256_add_pd(v0, v1));
    let mut v = lanes.iter().sum::<f64>();
    for k in n8..n {
        u += r[k] * a[k];
        v += r[k] * b[k];
    }
    (u, v)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn hsum(v: std::arch::x86_64::__m256d) -> f64 {
    let mut lanes = [0.0; 4];
    std::arch::x86_64::_mm256_storeu_pd(lanes.as_mut_ptr(), v);
    lanes.iter().sum()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn dot_avx2(r: &[f64], a: &[f64]) -> f64 {
    use std::arch::x86_64::*;
    let n = r.len().min(a.len());
    let n16 = n / 16 * 16;
    let (pr, pa) = (r.as_ptr(), a.as_ptr());
    let mut acc = [_mm256_setzero_pd(); 4];
    let mut j = 0;
    while j < n16 {
        // SAFETY: j + 16 ≤ n16 ≤ both lengths.
        for (l, s) in acc.iter_mut().enumerate() {
            let o = j + 4 * l;
            *s = _mm256_fmadd_pd(_mm256_loadu_pd(pr.add(o)), _mm256_loadu_pd(pa.add(o)), *s);
        }
        j += 16;
    }
    let sum = _mm256_add_pd(_mm256_add_pd(acc[0], acc[1]), _mm256_add_pd(acc[2], acc[3]));
    let mut u = hsum(sum);
    for k in n16..n {
        u += r[k] * a[k];
    }
    u
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn dot3_avx2(r: &[f64], a: &[f64], b: &[f64], c: &[f64]) -> (f64, f64, f64) {
    use std::arch::x86_64::*;
    let n = r.len().min(a.len()).min(b.len()).min(c.len());
    let n8 = n / 8 * 8;
    let p = [a.as_ptr(), b.as_ptr(), c.as_ptr()];
    let pr = r.as_ptr();
    let mut acc = [[_mm256_setzero_pd(); 2]; 3];
    let mut j = 0;
    while j < n8 {
        // SAFETY: j + 8 ≤ n8 ≤ all four lengths.
        let r0 = _mm256_loadu_pd(pr.add(j));
        let r1 = _mm256_loadu_pd(pr.add(j + 4));
        for (s, q) in acc.iter_mut().zip(p) {
            s[0] = _mm256_fmadd_pd(r0, _mm256_loadu_pd(q.add(j)), s[0]);
            s[1] = _mm256_fmadd_pd(r1, _mm256_loadu_pd(q.add(j + 4)), s[1]);
        }
        j += 8;
    }
    let mut out = acc.map(|s| hsum(_mm256_add_pd(s[0], s[1])));
    for k in n8..n {
        out[0] += r[k] * a[k];
        out[1] += r[k] * b[k];
        out[2] += r[k] * c[k];
    }
    (out[0], out[1], out[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernels_agree_with_plain_loops() {
        let x: Vec<f64> = (0..103).map(|i| (i as f64 * 0.37).sin()).collect();
        let a: Vec<f64> = (0..103).map(|i| (i as f64 * 0.11).cos()).collect();
        let b: Vec<f64> = (0..103).map(|i| 1.0 / (1.0 + i as f64)).collect();
        let exact_u: f64 = x.iter().zip(&a).map(|(p, q)| p * q).sum();
        let exact_v: f64 = x.iter().zip(&b).map(|(p, q)| p * q).sum();
        for simd in [false, simd_available()] {
            let (u, v) = dot2(simd, &x, &a, &b);
            assert!((u - exact_u).abs() < 1e-12 && (v - exact_v).abs() < 1e-12);
            assert!((dot(simd, &x, &a) - exact_u).abs() < 1e-12);
            let (p, q, r) = dot3(simd, &x, &a, &b, &x);
            let exact_xx: f64 = x.iter().map(|p| p * p).sum();
            assert!((p - exact_u).abs() < 1e-12 && (q - exact_v).abs() < 1e-12);
            assert!((r - exact_xx).abs() < 1e-12);
            let mut y = b.clone();
            axpy(simd, &mut y, 2.5, &x);
            for i in 0..103 {
                assert!((y[i] - (b[i] + 2.5 * x[i])).abs() < 1e-14);
            }
        }
    }
}
