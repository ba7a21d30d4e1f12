//! Dense block products of the Krylov mode solvers (global [`super::modal`] and the
//! span windows of [`super::substructure`]), through faer's gemm on column-major slices.

use nalgebra::DMatrix;

/// aᵀ b for column-major a (n × p) and b (n × q), through faer's gemm, or for a block
/// of 8 columns (the Krylov solvers' block) on AVX-512 through [`tn8_avx512`].
pub(crate) fn gemm_tn(a: &[f64], b: &[f64], n: usize) -> DMatrix<f64> {
    let (p, q) = (a.len() / n, b.len() / n);
    let mut c = DMatrix::zeros(p, q);
    #[cfg(target_arch = "x86_64")]
    if q == 8 && a.len() == n * p && b.len() == n * 8 && super::kernels::avx512_available() {
        // SAFETY: AVX-512F is present (checked above) and the slices hold n × p, n × 8
        // and p × 8 values.
        unsafe { tn8_avx512(a, b, n, c.as_mut_slice()) };
        return c;
    }
    let ar = faer::MatRef::from_column_major_slice(a, n, p);
    let br = faer::MatRef::from_column_major_slice(b, n, q);
    let cm = faer::MatMut::from_column_major_slice_mut(c.as_mut_slice(), p, q);
    faer::linalg::matmul::matmul(
        cm,
        faer::Accum::Replace,
        ar.transpose(),
        br,
        1.0,
        faer::Par::Seq,
    );
    c
}

/// a y for column-major a (n × d) and y (d × q) (8 columns on AVX-512: [`nn8_avx512`]).
pub(crate) fn gemm_nn(a: &[f64], y: &[f64], n: usize, q: usize) -> DMatrix<f64> {
    let d = a.len() / n;
    let mut c = DMatrix::zeros(n, q);
    #[cfg(target_arch = "x86_64")]
    if q == 8 && a.len() == n * d && y.len() == d * 8 && super::kernels::avx512_available() {
        // SAFETY: AVX-512F is present and the slices hold n × d, d × 8 and n × 8 values.
        unsafe { nn8_avx512(c.as_mut_slice(), a, y, n, 1.0) };
        return c;
    }
    let ar = faer::MatRef::from_column_major_slice(a, n, d);
    let yr = faer::MatRef::from_column_major_slice(y, d, q);
    let cm = faer::MatMut::from_column_major_slice_mut(c.as_mut_slice(), n, q);
    faer::linalg::matmul::matmul(cm, faer::Accum::Replace, ar, yr, 1.0, faer::Par::Seq);
    c
}

/// w −= a c for column-major w (n × q), a (n × p), c (p × q) (8 columns on AVX-512:
/// [`nn8_avx512`]).
pub(crate) fn gemm_sub(w: &mut [f64], a: &[f64], c: &[f64], n: usize) {
    let p = a.len() / n;
    let q = w.len() / n;
    #[cfg(target_arch = "x86_64")]
    if q == 8 && a.len() == n * p && c.len() == p * 8 && super::kernels::avx512_available() {
        // SAFETY: AVX-512F is present and the slices hold n × 8, n × p and p × 8 values.
        unsafe { nn8_avx512(w, a, c, n, -1.0) };
        return;
    }
    let ar = faer::MatRef::from_column_major_slice(a, n, p);
    let cr = faer::MatRef::from_column_major_slice(c, p, q);
    let wm = faer::MatMut::from_column_major_slice_mut(w, n, q);
    faer::linalg::matmul::matmul(wm, faer::Accum::Add, ar, cr, -1.0, faer::Par::Seq);
}

/// c = aᵀ b for b of 8 columns: each pair of columns of a is streamed once against b,
/// 16 accumulators in registers. The product is memory-bound (a is the whole Krylov
/// basis, b one block): gemm's packing of aᵀ reads a once more, and this direct stream
/// measured about a third faster on the SML shell span's basis (9784 × 200).
///
/// # Safety
/// AVX-512F must be available; `a` holds n × p values, `b` n × 8, `c` p × 8.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn tn8_avx512(a: &[f64], b: &[f64], n: usize, c: &mut [f64]) {
    use std::arch::x86_64::*;
    let p = a.len() / n;
    let nv = n / 8 * 8;
    let (ap, bp) = (a.as_ptr(), b.as_ptr());
    let mut i = 0;
    while i < p {
        // Columns i and i + 1 (the last column twice when p is odd, the copy discarded).
        let two = i + 1 < p;
        let a0 = ap.add(i * n);
        let a1 = if two { ap.add((i + 1) * n) } else { a0 };
        let mut s0 = [_mm512_setzero_pd(); 8];
        let mut s1 = [_mm512_setzero_pd(); 8];
        let mut r = 0;
        while r < nv {
            let x0 = _mm512_loadu_pd(a0.add(r));
            let x1 = _mm512_loadu_pd(a1.add(r));
            for j in 0..8 {
                let y = _mm512_loadu_pd(bp.add(j * n + r));
                s0[j] = _mm512_fmadd_pd(x0, y, s0[j]);
                s1[j] = _mm512_fmadd_pd(x1, y, s1[j]);
            }
            r += 8;
        }
        for j in 0..8 {
            let (mut t0, mut t1) = (_mm512_reduce_add_pd(s0[j]), _mm512_reduce_add_pd(s1[j]));
            for rr in nv..n {
                let y = *bp.add(j * n + rr);
                t0 += *a0.add(rr) * y;
                t1 += *a1.add(rr) * y;
            }
            c[j * p + i] = t0;
            if two {
                c[j * p + i + 1] = t1;
            }
        }
        i += 2;
    }
}

/// w += sign · a c for w of 8 columns: a is streamed four columns at a time (four
/// sequential streams, which the prefetcher follows) into w, which stays in cache (n × 8
/// values, 0.6 MB for the SML shell span). Measured about a third faster than gemm on that
/// span's basis, for the same reason as [`tn8_avx512`].
///
/// # Safety
/// AVX-512F must be available; `w` holds n × 8 values, `a` n × p, `c` p × 8.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn nn8_avx512(w: &mut [f64], a: &[f64], c: &[f64], n: usize, sign: f64) {
    let p = a.len() / n;
    let mut i = 0;
    while i + 4 <= p {
        nn8_columns::<4>(w, a, c, n, sign, i);
        i += 4;
    }
    while i < p {
        nn8_columns::<1>(w, a, c, n, sign, i);
        i += 1;
    }
}

/// w += sign · a[:, i..i + G] c[i..i + G, :] (the body of [`nn8_avx512`]).
///
/// # Safety
/// As [`nn8_avx512`], with i + G ≤ p.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn nn8_columns<const G: usize>(
    w: &mut [f64],
    a: &[f64],
    c: &[f64],
    n: usize,
    sign: f64,
    i: usize,
) {
    use std::arch::x86_64::*;
    let p = a.len() / n;
    let nv = n / 8 * 8;
    let (ap, wp) = (a.as_ptr(), w.as_mut_ptr());
    let mut cc = [[0.0; 8]; G];
    for (k, ck) in cc.iter_mut().enumerate() {
        for (j, v) in ck.iter_mut().enumerate() {
            *v = sign * c[j * p + i + k];
        }
    }
    let mut r = 0;
    while r < nv {
        let mut x = [_mm512_setzero_pd(); G];
        for (k, xk) in x.iter_mut().enumerate() {
            *xk = _mm512_loadu_pd(ap.add((i + k) * n + r));
        }
        for j in 0..8 {
            let yp = wp.add(j * n + r);
            let mut y = _mm512_loadu_pd(yp);
            for k in 0..G {
                y = _mm512_fmadd_pd(x[k], _mm512_set1_pd(cc[k][j]), y);
            }
            _mm512_storeu_pd(yp, y);
        }
        r += 8;
    }
    for rr in nv..n {
        for j in 0..8 {
            for (k, ck) in cc.iter().enumerate() {
                w[j * n + rr] += a[(i + k) * n + rr] * ck[j];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_products_match_the_triple_loop() {
        // Sizes that leave a row tail (n not a multiple of 8) and an odd column count,
        // for the 8-column block and another width.
        let n = 103;
        let val = |i: usize, s: usize| ((i * 7919 + s * 104_729) % 1000) as f64 * 1e-3 - 0.5;
        for (p, q) in [(5, 8), (6, 8), (9, 8), (5, 3)] {
            let a: Vec<f64> = (0..n * p).map(|i| val(i, 1)).collect();
            let b: Vec<f64> = (0..n * q).map(|i| val(i, 2)).collect();
            let c = gemm_tn(&a, &b, n);
            for i in 0..p {
                for j in 0..q {
                    let want: f64 = (0..n).map(|r| a[i * n + r] * b[j * n + r]).sum();
                    assert!((c[(i, j)] - want).abs() <= 1e-12 * n as f64, "({i}, {j})");
                }
            }
            // a y and w − a y with y = (p × q).
            let y: Vec<f64> = (0..p * q).map(|i| val(i, 3)).collect();
            let ay = gemm_nn(&a, &y, n, q);
            let mut w = b.clone();
            gemm_sub(&mut w, &a, &y, n);
            for r in 0..n {
                for j in 0..q {
                    let want: f64 = (0..p).map(|i| a[i * n + r] * y[j * p + i]).sum();
                    assert!((ay[(r, j)] - want).abs() <= 1e-12 * p as f64, "({r}, {j})");
                    let left = b[j * n + r] - want;
                    assert!(
                        (w[j * n + r] - left).abs() <= 1e-12 * p as f64,
                        "({r}, {j})"
                    );
                }
            }
        }
    }
}
