//! Plan-geometry integration: x = ∫cos ψ ds, y = ∫sin ψ ds.
//!
//! Constant-curvature pieces use the exact arc formula; transitions use 6-point
//! Gauss–Legendre on cells of at most [`MAX_CELL`] m with cumulative sums at the cell
//! nodes, so a point costs one partial cell (the yaw is known in closed form, the error
//! is at round-off level and the result is smooth in `s`, fit for finite differences).

/// Longest Gauss–Legendre cell in a transition, m.
pub const MAX_CELL: f64 = 5.0;

#[allow(clippy::excessive_precision)]
const GL_X: [f64; 6] = [
    -0.932_469_514_203_152_1,
    -0.661_209_386_466_264_5,
    -0.238_619_186_083_196_9,
    0.238_619_186_083_196_9,
    0.661_209_386_466_264_5,
    0.932_469_514_203_152_1,
];
#[allow(clippy::excessive_precision)]
const GL_W: [f64; 6] = [
    0.171_324_492_379_170_4,
    0.360_761_573_048_138_6,
    0.467_913_934_572_691_0,
    0.467_913_934_572_691_0,
    0.360_761_573_048_138_6,
    0.171_324_492_379_170_4,
];

/// ∫_a^b (cos ψ, sin ψ) du by 6-point Gauss–Legendre.
pub fn gauss_legendre_step(yaw: impl Fn(f64) -> f64, a: f64, b: f64) -> [f64; 2] {
    let half = 0.5 * (b - a);
    let mid = 0.5 * (a + b);
    let mut out = [0.0; 2];
    for (x, w) in GL_X.iter().zip(GL_W) {
        let (s, c) = yaw(mid + half * x).sin_cos();
        out[0] += w * c;
        out[1] += w * s;
    }
    [out[0] * half, out[1] * half]
}

/// Plan displacement along a circular arc of curvature `k` from heading `psi0` over
/// length `u` (any sign, k may be 0): stable chord form `u·sinc(ku/2)·(cos, sin)(ψ0 + ku/2)`.
pub fn arc_displacement(psi0: f64, k: f64, u: f64) -> [f64; 2] {
    let half = 0.5 * k * u;
    let sinc = if half.abs() < 1e-8 {
        1.0 - half * half / 6.0
    } else {
        half.sin() / half
    };
    let (s, c) = (psi0 + half).sin_cos();
    [u * sinc * c, u * sinc * s]
}

/// Cumulative plan positions at the nodes of a transition of length `length`, relative
/// to its start; returns (cell length, node positions).
pub fn cumulative_nodes(yaw: impl Fn(f64) -> f64 + Copy, length: f64) -> (f64, Vec<[f64; 2]>) {
    let n = ((length / MAX_CELL).ceil() as usize).max(1);
    let cell = length / n as f64;
    let mut nodes = Vec::with_capacity(n + 1);
    let mut p = [0.0, 0.0];
    nodes.push(p);
    for i in 0..n {
        let d = gauss_legendre_step(yaw, i as f64 * cell, (i + 1) as f64 * cell);
        p = [p[0] + d[0], p[1] + d[1]];
        nodes.push(p);
    }
    (cell, nodes)
}
