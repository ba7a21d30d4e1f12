//! The flat shell element against independent answers: membrane and bending patch tests
//! on a distorted, tilted patch; simply supported plate frequencies vs the Kirchhoff
//! closed form (with mesh convergence); a cantilever plate and an in-plane cantilever vs
//! beam theory; a thin-walled square box beam's bending and torsion frequencies vs
//! Euler–Bernoulli/Timoshenko with the box's I and Bredt's J.

use guideway::viaduct::dofs::{DofMap, DofRule};
use guideway::viaduct::modal::{solve_modes, ModeTarget, Modes};
use guideway::viaduct::shell::assembly::add_shells;
use guideway::viaduct::shell::{ShellElement, ShellPart, ShellSection};
use guideway::viaduct::sparse::{SymCsc, TripletBuilder};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};
use std::f64::consts::PI;

fn steel(thickness: f64, nu: f64) -> ShellSection {
    ShellSection {
        thickness,
        e: 2.0e11,
        nu,
        rho: 7850.0,
    }
}

/// A mesh: the DOF map (to be finalised by the caller) and its elements.
struct Mesh {
    map: DofMap,
    shells: Vec<ShellElement>,
}

impl Mesh {
    fn assemble(&mut self) -> (SymCsc, SymCsc) {
        self.map.finalise();
        let (mut kb, mut mb) = (TripletBuilder::default(), TripletBuilder::default());
        let mut w = vec![0.0; self.map.n_free()];
        add_shells(
            &self.map,
            &self.shells,
            &mut kb,
            &mut mb,
            &mut w,
            Vector3::zeros(),
        );
        let n = self.map.n_free();
        (kb.build(n), mb.build(n))
    }

    fn fix(&mut self, node: usize, dofs: &[usize]) {
        for &d in dofs {
            self.map.set_rule(node, d, DofRule::Fixed);
        }
    }
}

/// Flat rectangular a × b plate in the global XY plane, nx × ny elements; node (i, j) has
/// index j (nx + 1) + i.
fn plate(a: f64, b: f64, nx: usize, ny: usize, sec: ShellSection) -> Mesh {
    let mut map = DofMap::default();
    for j in 0..=ny {
        for i in 0..=nx {
            let p = Vector3::new(a * i as f64 / nx as f64, b * j as f64 / ny as f64, 0.0);
            map.add_node(p, Matrix3::identity());
        }
    }
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut shells = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let n = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
            shells.push(ShellElement::new(&map, ShellPart::Other, n, sec).unwrap());
        }
    }
    Mesh { map, shells }
}

fn dense(a: &SymCsc) -> DMatrix<f64> {
    let mut d = DMatrix::zeros(a.n, a.n);
    for c in 0..a.n {
        for p in a.col_ptr[c]..a.col_ptr[c + 1] {
            d[(a.rows[p], c)] = a.vals[p];
        }
    }
    d
}

/// The MacNeal–Harder patch (0.24 × 0.12, four distorted interior nodes), rotated in space
/// by `rot`; exact linear membrane field plus constant-curvature bending field. Solving for
/// the interior nodes with the boundary nodes prescribed must reproduce the field.
fn patch_error(rot: Rotation3<f64>, membrane: bool, bending: bool) -> f64 {
    let pts = [
        [0.0, 0.0],
        [0.24, 0.0],
        [0.24, 0.12],
        [0.0, 0.12],
        [0.04, 0.02],
        [0.18, 0.03],
        [0.16, 0.08],
        [0.08, 0.08],
    ];
    let elems = [
        [0, 1, 5, 4],
        [1, 2, 6, 5],
        [2, 3, 7, 6],
        [3, 0, 4, 7],
        [4, 5, 6, 7],
    ];
    let mut map = DofMap::default();
    for p in pts {
        map.add_node(rot * Vector3::new(p[0], p[1], 0.0), Matrix3::identity());
    }
    let sec = steel(0.001, 0.25);
    let shells: Vec<ShellElement> = elems
        .iter()
        .map(|&n| ShellElement::new(&map, ShellPart::Other, n, sec).unwrap())
        .collect();
    let mut mesh = Mesh { map, shells };
    let (k, _) = mesh.assemble();
    let k = dense(&k);
    // Exact field in the patch plane, then rotated to global DOFs.
    let exact = |x: f64, y: f64| -> [f64; 6] {
        let (mut u, mut t) = (Vector3::zeros(), Vector3::zeros());
        if membrane {
            u.x = 1e-3 * (x + 0.5 * y) - 2e-3 * y;
            u.y = 1e-3 * (y + 0.5 * x) + 2e-3 * x;
            t.z = 2e-3;
        }
        if bending {
            u.z = 1e-3 * 0.5 * (x * x + x * y + y * y);
            t.x = 1e-3 * (0.5 * x + y); // θx = ∂w/∂y
            t.y = -1e-3 * (x + 0.5 * y); // θy = −∂w/∂x
        }
        let (u, t) = (rot * u, rot * t);
        [u.x, u.y, u.z, t.x, t.y, t.z]
    };
    let mut full = DVector::zeros(48);
    for (i, p) in pts.iter().enumerate() {
        let e = exact(p[0], p[1]);
        for d in 0..6 {
            full[6 * i + d] = e[d];
        }
    }
    let (nb, ni) = (24, 24);
    let kib = k.view((nb, 0), (ni, nb)).into_owned();
    let kii = k.view((nb, nb), (ni, ni)).into_owned();
    let ub = full.rows(0, nb).into_owned();
    let ui = kii
        .lu()
        .solve(&(-(kib * ub)))
        .expect("interior block regular");
    let ex = full.rows(nb, ni);
    (ui - ex).amax() / ex.amax()
}

#[test]
fn patch_tests_constant_membrane_strain_and_curvature() {
    let tilted = Rotation3::from_euler_angles(0.3, -0.5, 0.8);
    for rot in [Rotation3::identity(), tilted] {
        let m = patch_error(rot, true, false);
        let b = patch_error(rot, false, true);
        let both = patch_error(rot, true, true);
        assert!(m < 1e-8, "membrane patch error {m:e}");
        assert!(b < 1e-8, "bending patch error {b:e}");
        assert!(both < 1e-8, "combined patch error {both:e}");
    }
}

fn plate_modes(mesh: &mut Mesh, count: usize) -> Modes {
    let (k, m) = mesh.assemble();
    solve_modes(&k, &m, ModeTarget::Count(count), 8).unwrap()
}

/// Hard simply supported square plate: frequencies of modes (1,1), (1,2), (2,1), (2,2).
fn ss_plate_errors(n: usize) -> Vec<f64> {
    let (a, h) = (1.0, 0.01);
    let sec = steel(h, 0.3);
    let mut mesh = plate(a, a, n, n, sec);
    for j in 0..=n {
        for i in 0..=n {
            let node = j * (n + 1) + i;
            mesh.fix(node, &[0, 1, 5]); // membrane decoupled in a flat plate
            if i == 0 || i == n {
                mesh.fix(node, &[2, 3]);
            }
            if j == 0 || j == n {
                mesh.fix(node, &[2, 4]);
            }
        }
    }
    let modes = plate_modes(&mut mesh, 4);
    println!("ss plate {n}x{n}: {:?} rad/s", &modes.omega[..4]);
    let base = PI * PI / (a * a) * (sec.flexural_rigidity() / sec.mass_per_area()).sqrt();
    let exact = [2.0, 5.0, 5.0, 8.0].map(|s| s * base);
    (0..4)
        .map(|i| (modes.omega[i] - exact[i]).abs() / exact[i])
        .collect()
}

#[test]
fn simply_supported_plate_matches_kirchhoff_and_converges() {
    let coarse = ss_plate_errors(8);
    let fine = ss_plate_errors(16);
    println!("ss plate errors 8x8 {coarse:?}, 16x16 {fine:?}");
    for i in 0..4 {
        assert!(fine[i] < 0.02, "mode {i}: error {:.4} at 16×16", fine[i]);
        assert!(
            fine[i] < coarse[i],
            "mode {i} does not converge: {:.4} → {:.4}",
            coarse[i],
            fine[i]
        );
    }
    // First mode is better than 0.5 % on the fine mesh.
    assert!(fine[0] < 0.005, "ω11 error {:.4}", fine[0]);
}

#[test]
fn cantilever_plate_matches_beam_theory() {
    // Long narrow plate with ν = 0 (so plate and beam stiffness agree): ω = β² √(EI/(ρA L⁴)).
    let (l, b, h) = (1.0, 0.1, 0.01);
    let sec = steel(h, 0.0);
    let (nx, ny) = (20, 2);
    let mut mesh = plate(l, b, nx, ny, sec);
    for j in 0..=ny {
        for i in 0..=nx {
            let node = j * (nx + 1) + i;
            mesh.fix(node, &[0, 1, 5]);
            if i == 0 {
                mesh.fix(node, &[2, 3, 4]);
            }
        }
    }
    let modes = plate_modes(&mut mesh, 4);
    let ei = sec.e * b * h.powi(3) / 12.0;
    let rho_a = sec.rho * b * h;
    let unit = (ei / (rho_a * l.powi(4))).sqrt();
    // The bending modes are the ones with no twist of the tip (compare the two tip corners).
    let tip = |x: &[f64]| {
        let w = |j: usize| mesh.map.node_value(x, j * (nx + 1) + nx, 2);
        (w(0), w(ny))
    };
    let bending: Vec<f64> = (0..modes.len())
        .filter(|&i| {
            let (a, c) = tip(modes.shape(i));
            (a - c).abs() < 1e-3 * a.abs()
        })
        .map(|i| modes.omega[i])
        .collect();
    for (k, beta) in [1.875_104_07, 4.694_091_13].iter().enumerate() {
        let exact = beta * beta * unit;
        let err = (bending[k] - exact).abs() / exact;
        println!(
            "cantilever plate mode {k}: {} vs {exact} rad/s ({err:.4})",
            bending[k]
        );
        assert!(
            err < 0.01,
            "bending mode {k}: {} vs {exact}, error {err:.4}",
            bending[k]
        );
    }
}

#[test]
fn in_plane_cantilever_matches_timoshenko_beam() {
    // Membrane bending (incompatible modes + drilling): 10 m × 1 m web, 10 × 2 elements of
    // aspect ratio 2, tip shear P. δ = P L³/(3EI) + P L/(κ G A), κ = 5/6; the clamped edge
    // also restrains the Poisson contraction, so allow 3 %.
    let (l, d, t) = (10.0, 1.0, 0.1);
    let sec = steel(t, 0.3);
    let (nx, ny) = (10, 2);
    let mut mesh = plate(l, d, nx, ny, sec);
    for j in 0..=ny {
        for i in 0..=nx {
            let node = j * (nx + 1) + i;
            mesh.fix(node, &[2, 3, 4]); // bending decoupled
            if i == 0 {
                mesh.fix(node, &[0, 1, 5]);
            }
        }
    }
    let (k, _) = mesh.assemble();
    let p = 1.0e5;
    let mut f = vec![0.0; k.n];
    // Consistent nodal loads of a uniform end shear: 1/4, 1/2, 1/4 of P.
    for (j, share) in [0.25, 0.5, 0.25].iter().enumerate() {
        let node = j * (nx + 1) + nx;
        for &(i, w) in mesh.map.expansion(node, 1) {
            f[i] += w * share * p;
        }
    }
    k.cholesky("K").unwrap().solve_in_place(&mut f);
    let tip = mesh.map.node_value(&f, (nx + 1) + nx, 1);
    let i = t * d.powi(3) / 12.0;
    let exact = p * l.powi(3) / (3.0 * sec.e * i) + p * l / (5.0 / 6.0 * sec.g() * t * d);
    let err = (tip - exact).abs() / exact;
    println!("in-plane cantilever tip {tip:e} vs {exact:e} ({err:.4})");
    assert!(err < 0.03, "tip {tip:e} vs {exact:e}: error {err:.4}");
}

/// Square thin-walled box (centreline b × b, wall t), length L, `ns` elements per side and
/// `nl` along; node (k, i): k around the section (0..4 ns), i along.
struct BoxBeam {
    mesh: Mesh,
    around: usize,
    nl: usize,
    coords: Vec<[f64; 2]>,
}

fn box_beam(b: f64, t: f64, l: f64, ns: usize, nl: usize) -> BoxBeam {
    let sec = steel(t, 0.3);
    let mut coords = Vec::new();
    let corners = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]];
    for c in 0..4 {
        let (p, q) = (corners[c], corners[(c + 1) % 4]);
        for k in 0..ns {
            let s = k as f64 / ns as f64;
            coords.push([
                b * (p[0] + s * (q[0] - p[0])),
                b * (p[1] + s * (q[1] - p[1])),
            ]);
        }
    }
    let around = coords.len();
    let mut map = DofMap::default();
    for i in 0..=nl {
        for c in &coords {
            map.add_node(
                Vector3::new(l * i as f64 / nl as f64, c[0], c[1]),
                Matrix3::identity(),
            );
        }
    }
    let id = |k: usize, i: usize| i * around + k % around;
    let mut shells = Vec::new();
    for i in 0..nl {
        for k in 0..around {
            // Counter-clockwise seen from outside the box: normal points outward.
            let n = [id(k, i), id(k, i + 1), id(k + 1, i + 1), id(k + 1, i)];
            shells.push(ShellElement::new(&map, ShellPart::Other, n, sec).unwrap());
        }
    }
    BoxBeam {
        mesh: Mesh { map, shells },
        around,
        nl,
        coords,
    }
}

/// Cosine similarity of a mode's (uy, uz) at the midspan section with a rigid field.
fn similarity(bb: &BoxBeam, x: &[f64], field: &dyn Fn([f64; 2]) -> [f64; 2]) -> f64 {
    let i = bb.nl / 2;
    let (mut dot, mut nx, mut nf) = (0.0, 0.0, 0.0);
    for (k, c) in bb.coords.iter().enumerate() {
        let node = i * bb.around + k;
        let u = [
            bb.mesh.map.node_value(x, node, 1),
            bb.mesh.map.node_value(x, node, 2),
        ];
        let f = field(*c);
        dot += u[0] * f[0] + u[1] * f[1];
        nx += u[0] * u[0] + u[1] * u[1];
        nf += f[0] * f[0] + f[1] * f[1];
    }
    dot.abs() / (nx * nf).sqrt().max(1e-300)
}

#[test]
fn box_beam_bending_and_torsion_match_beam_theory() {
    let (b, t, l) = (1.0, 0.05, 20.0);
    let (ns, nl) = (4, 40);
    let mut bb = box_beam(b, t, l, ns, nl);
    // End diaphragms: the end sections keep their shape in their plane (uy = uz = 0), free
    // to rotate and warp; one node holds the beam axially.
    for i in [0, nl] {
        for k in 0..bb.around {
            bb.mesh.fix(i * bb.around + k, &[1, 2]);
        }
    }
    bb.mesh.fix(0, &[0]);
    let sec = steel(t, 0.3);
    let area = 4.0 * b * t;
    let iy = 2.0 * b * t * (b / 2.0).powi(2) + 2.0 * t * b.powi(3) / 12.0;
    let polar = 4.0 * t * b * (b * b / 12.0 + b * b / 4.0);
    let j = 4.0 * (b * b).powi(2) * t / (4.0 * b) + 4.0 * b * t.powi(3) / 3.0;
    // Timoshenko first mode: shear area of the webs (2 b t), rotary inertia I/A.
    let k1 = PI / l;
    let omega_eb = k1 * k1 * (sec.e * iy / (sec.rho * area)).sqrt();
    let shear = k1 * k1 * sec.e * iy / (sec.g() * 2.0 * b * t);
    let rotary = k1 * k1 * iy / area;
    let omega_b = omega_eb / (1.0 + shear + rotary).sqrt();
    let omega_t = PI / l * (sec.g() * j / (sec.rho * polar)).sqrt();
    let (k, m) = bb.mesh.assemble();
    let modes = solve_modes(&k, &m, ModeTarget::Below(1.2 * omega_t / (2.0 * PI)), 12).unwrap();
    // The lowest mode whose midspan section moves like the rigid field (a square box has
    // equal vertical and lateral frequencies, so bending may come out in any direction:
    // measure the rigid-translation content in the plane).
    let first = |score: &dyn Fn(&[f64]) -> f64| {
        (0..modes.len())
            .map(|i| (score(modes.shape(i)), modes.omega[i]))
            .find(|p| p.0 > 0.95)
            .expect("a mode of that shape below the limit")
    };
    let (_, w_b) = first(&|x| {
        let sy = similarity(&bb, x, &|_| [1.0, 0.0]);
        let sz = similarity(&bb, x, &|_| [0.0, 1.0]);
        (sy * sy + sz * sz).sqrt()
    });
    let (_, w_t) = first(&|x| similarity(&bb, x, &|c| [-c[1], c[0]]));
    let eb = (w_b - omega_b).abs() / omega_b;
    let et = (w_t - omega_t).abs() / omega_t;
    println!("box: bending {w_b:.3} vs {omega_b:.3} ({eb:.4}), torsion {w_t:.3} vs {omega_t:.3} ({et:.4})");
    assert!(eb < 0.02, "bending {w_b:.2} vs {omega_b:.2} rad/s: {eb:.4}");
    assert!(et < 0.02, "torsion {w_t:.2} vs {omega_t:.2} rad/s: {et:.4}");
}
