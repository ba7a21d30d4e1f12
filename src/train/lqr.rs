//! Continuous algebraic Riccati equation AᵀP + PA − PBR⁻¹BᵀP + Q = 0 by Kleinman's
//! Newton iteration, started from Bass's stabilising gain (no initial guess needed).

use crate::train::error::{TrainError, TrainResult};
use nalgebra::{DMatrix, DVector};

/// Solve A X + X Aᵀ = Q for X (dense Kronecker form; meant for small n).
pub fn lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> TrainResult<DMatrix<f64>> {
    let n = a.nrows();
    let eye = DMatrix::<f64>::identity(n, n);
    // vec(A X) = (I ⊗ A) vec X, vec(X Aᵀ) = (A ⊗ I) vec X (column-major vec).
    let big = eye.kronecker(a) + a.kronecker(&eye);
    let rhs = DVector::from_column_slice(q.as_slice());
    let x = big.lu().solve(&rhs).ok_or_else(|| {
        TrainError::Numerical("Lyapunov equation is singular (A and −A share an eigenvalue)".into())
    })?;
    let x = DMatrix::from_column_slice(n, n, x.as_slice());
    Ok((&x + x.transpose()) * 0.5)
}

/// A stabilising state-feedback gain for a controllable (A, B) (Bass's method).
pub fn bass_gain(a: &DMatrix<f64>, b: &DMatrix<f64>) -> TrainResult<DMatrix<f64>> {
    let n = a.nrows();
    let beta = a.norm() + 1.0;
    let ab = a + DMatrix::<f64>::identity(n, n) * beta;
    // (A+βI) Z + Z (A+βI)ᵀ = 2 B Bᵀ, then K = Bᵀ Z⁻¹ makes A − BK stable.
    let z = lyapunov(&ab, &(b * b.transpose() * 2.0))?;
    let zi = z
        .try_inverse()
        .ok_or_else(|| TrainError::InvalidSpec("LQR: the pole model is not controllable".into()))?;
    Ok(b.transpose() * zi)
}

/// Solution of the CARE and the optimal gain K = R⁻¹BᵀP (u = −K x).
#[derive(Debug, Clone)]
pub struct LqrSolution {
    pub p: DMatrix<f64>,
    pub k: DMatrix<f64>,
    /// ‖AᵀP + PA − PBR⁻¹BᵀP + Q‖ relative to the size of its terms.
    pub residual: f64,
}

pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> TrainResult<LqrSolution> {
    let ri = r
        .clone()
        .try_inverse()
        .ok_or_else(|| TrainError::InvalidSpec("LQR: R must be invertible (positive)".into()))?;
    let mut k = bass_gain(a, b)?;
    let mut p = DMatrix::zeros(a.nrows(), a.nrows());
    for _ in 0..200 {
        let acl = a - b * &k;
        let rhs = -(q + k.transpose() * r * &k);
        // (A−BK)ᵀ P + P (A−BK) = −(Q + KᵀRK)
        p = lyapunov(&acl.transpose(), &rhs)?;
        let k_new = &ri * b.transpose() * &p;
        let change = (&k_new - &k).norm() / k_new.norm().max(1e-300);
        k = k_new;
        if change < 1e-13 {
            break;
        }
    }
    let atp = a.transpose() * &p;
    let quad = &p * b * &ri * b.transpose() * &p;
    let res = &atp + atp.transpose() - &quad + q;
    let scale = 2.0 * atp.norm() + quad.norm() + q.norm();
    let residual = res.norm() / scale.max(1e-300);
    if !residual.is_finite() || residual > 1e-6 {
        return Err(TrainError::Numerical(format!(
            "LQR: Riccati iteration did not converge (residual {residual:e})"
        )));
    }
    Ok(LqrSolution { p, k, residual })
}
