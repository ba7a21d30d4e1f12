//! The generic linear multibody assembler: DOF maps, point kinematics, M, C, K and the
//! gravity load of a [`VehicleSpec`].
//!
//! Every body has a 6-component motion of its reference point q_b = (x, y, z, roll,
//! pitch, yaw) written as sparse rows over the global DOF vector u: q_b = T_b u. An
//! independent body maps its own DOFs to unit rows and keeps the others at zero; a body
//! that follows a master takes the master's rigid motion at its reference point
//! (u_p = u + θ × r) for the DOFs it does not own (the master–slave transformation).
//! M = Σ T_bᵀ diag(m, m, m, Jx, Jy, Jz) T_b; each spring adds k g gᵀ and c g gᵀ with
//! g the row of its elongation.

use super::dof::{Dof, COMPONENTS};
use super::sparse_row::SparseRow;
use super::spec::{PointRef, SpringKind, VehicleSpec, GROUND};
use crate::train::error::{TrainError, TrainResult};
use nalgebra::{DMatrix, DVector};
use std::collections::HashMap;

/// A body after assembly: its data and its 6 motion rows.
#[derive(Debug, Clone)]
pub struct Body {
    pub name: String,
    pub group: String,
    pub mass: f64,
    pub inertia: [f64; 3],
    pub position: [f64; 3],
    /// Rows of (x, y, z, roll, pitch, yaw) of the reference point over the global DOFs.
    pub rows: [SparseRow; COMPONENTS],
    /// The body's own DOFs and their global indices.
    pub own: Vec<(Dof, usize)>,
}

/// What a global DOF is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DofInfo {
    pub body: usize,
    pub dof: Dof,
}

/// A spring-damper after assembly: the row of its elongation and its constants.
#[derive(Debug, Clone)]
pub struct SpringElement {
    pub name: String,
    pub row: SparseRow,
    pub stiffness: f64,
    pub damping: f64,
}

/// Assembled linear multibody system M ü + C u̇ + K u = f.
#[derive(Debug, Clone)]
pub struct MultibodyModel {
    pub bodies: Vec<Body>,
    pub dofs: Vec<DofInfo>,
    pub springs: Vec<SpringElement>,
    pub mass: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    /// Generalised gravity load (weights −m g on every body's z row), N or N·m.
    pub gravity_load: DVector<f64>,
    pub gravity: f64,
    index: HashMap<String, usize>,
}

fn finite3(v: [f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl MultibodyModel {
    /// Assemble bodies and springs (magnets and contacts are added by the train builder
    /// through [`MultibodyModel::point_row`]).
    pub fn build(spec: &VehicleSpec) -> TrainResult<Self> {
        if !(spec.gravity.is_finite() && spec.gravity >= 0.0) {
            return Err(TrainError::InvalidSpec(format!(
                "gravity must be a finite non-negative acceleration, got {}",
                spec.gravity
            )));
        }
        let mut model = MultibodyModel {
            bodies: Vec::new(),
            dofs: Vec::new(),
            springs: Vec::new(),
            mass: DMatrix::zeros(0, 0),
            damping: DMatrix::zeros(0, 0),
            stiffness: DMatrix::zeros(0, 0),
            gravity_load: DVector::zeros(0),
            gravity: spec.gravity,
            index: HashMap::new(),
        };
        for b in &spec.bodies {
            model.add_body(b)?;
        }
        if model.dofs.is_empty() {
            return Err(TrainError::InvalidSpec(format!(
                "vehicle '{}' has no degrees of freedom: give at least one body a DOF",
                spec.name
            )));
        }
        for s in &spec.springs {
            let el = model.spring_element(s)?;
            model.springs.push(el);
        }
        model.assemble()?;
        Ok(model)
    }

    fn add_body(&mut self, b: &super::spec::BodySpec) -> TrainResult<()> {
        let bad = |what: &str| TrainError::InvalidSpec(format!("body '{}': {}", b.name, what));
        if b.name.is_empty() || b.name == GROUND {
            return Err(bad("a body needs a name other than '' or 'ground'"));
        }
        if self.index.contains_key(&b.name) {
            return Err(bad("the name is used twice"));
        }
        let valid = b.mass.is_finite()
            && b.mass >= 0.0
            && finite3(b.inertia)
            && b.inertia.iter().all(|&j| j >= 0.0);
        if !valid {
            return Err(bad("mass and inertia must be finite and non-negative"));
        }
        if !finite3(b.position) {
            return Err(bad("position must be finite"));
        }
        let mut seen = Vec::new();
        for d in &b.dofs {
            if seen.contains(d) {
                return Err(bad(&format!("DOF {} listed twice", d.name())));
            }
            seen.push(*d);
        }
        let me = self.bodies.len();
        let mut rows: [SparseRow; COMPONENTS] = Default::default();
        if let Some(master) = &b.follows {
            let m = *self.index.get(master).ok_or_else(|| {
                bad(&format!(
                    "follows '{master}', which is not a body defined before it"
                ))
            })?;
            let r = sub(b.position, self.bodies[m].position);
            let mrows = &self.bodies[m].rows;
            // Translations: the master's point motion at the slave's reference point.
            rows[0] = translation_row(mrows, r, 0);
            rows[1] = translation_row(mrows, r, 1);
            rows[2] = translation_row(mrows, r, 2);
            rows[3..COMPONENTS].clone_from_slice(&mrows[3..COMPONENTS]);
        }
        let mut own = Vec::new();
        for d in &b.dofs {
            let g = self.dofs.len();
            self.dofs.push(DofInfo { body: me, dof: *d });
            rows[d.component()] = SparseRow::unit(g);
            own.push((*d, g));
        }
        self.index.insert(b.name.clone(), me);
        self.bodies.push(Body {
            name: b.name.clone(),
            group: b.group.clone(),
            mass: b.mass,
            inertia: b.inertia,
            position: b.position,
            rows,
            own,
        });
        Ok(())
    }

    fn spring_element(&self, s: &super::spec::SpringSpec) -> TrainResult<SpringElement> {
        let bad = |what: String| TrainError::InvalidSpec(format!("spring '{}': {}", s.name, what));
        if !(s.stiffness.is_finite()
            && s.stiffness >= 0.0
            && s.damping.is_finite()
            && s.damping >= 0.0)
        {
            return Err(bad(
                "stiffness and damping must be finite and non-negative".into()
            ));
        }
        let row = match &s.kind {
            SpringKind::Translational { direction } => {
                let d = unit(*direction)
                    .ok_or_else(|| bad("direction must be a non-zero finite vector".into()))?;
                let mut g = self.ref_point_row(&s.b, d).map_err(bad)?;
                g.add_scaled(&self.ref_point_row(&s.a, d).map_err(bad)?, -1.0);
                g
            }
            SpringKind::Rotational { axis } => {
                if !axis.is_rotation() {
                    return Err(bad(
                        "a rotational spring needs axis roll, pitch or yaw".into()
                    ));
                }
                let mut g = self.ref_rotation_row(&s.b, *axis).map_err(bad)?;
                g.add_scaled(&self.ref_rotation_row(&s.a, *axis).map_err(bad)?, -1.0);
                g
            }
        };
        let mut row = row;
        row.prune();
        Ok(SpringElement {
            name: s.name.clone(),
            row,
            stiffness: s.stiffness,
            damping: s.damping,
        })
    }

    fn ref_point_row(&self, p: &PointRef, d: [f64; 3]) -> Result<SparseRow, String> {
        if p.body == GROUND {
            return Ok(SparseRow::new());
        }
        if !finite3(p.at) {
            return Err("point coordinates must be finite".into());
        }
        let b = self
            .body_index(&p.body)
            .ok_or_else(|| format!("unknown body '{}'", p.body))?;
        Ok(self.point_row(b, p.at, d))
    }

    fn ref_rotation_row(&self, p: &PointRef, axis: Dof) -> Result<SparseRow, String> {
        if p.body == GROUND {
            return Ok(SparseRow::new());
        }
        let b = self
            .body_index(&p.body)
            .ok_or_else(|| format!("unknown body '{}'", p.body))?;
        Ok(self.bodies[b].rows[axis.component()].clone())
    }

    fn assemble(&mut self) -> TrainResult<()> {
        let n = self.dofs.len();
        let mut m = DMatrix::zeros(n, n);
        let mut k = DMatrix::zeros(n, n);
        let mut c = DMatrix::zeros(n, n);
        let mut grav = DVector::zeros(n);
        for b in &self.bodies {
            let w = [
                b.mass,
                b.mass,
                b.mass,
                b.inertia[0],
                b.inertia[1],
                b.inertia[2],
            ];
            for (comp, row) in b.rows.iter().enumerate() {
                add_outer(&mut m, row, w[comp]);
            }
            for &(i, coef) in &b.rows[2].entries {
                grav[i] -= b.mass * self.gravity * coef;
            }
        }
        for s in &self.springs {
            add_outer(&mut k, &s.row, s.stiffness);
            add_outer(&mut c, &s.row, s.damping);
        }
        for (i, d) in self.dofs.iter().enumerate() {
            if !(m[(i, i)] > 0.0) {
                return Err(TrainError::MasslessDof {
                    body: self.bodies[d.body].name.clone(),
                    dof: d.dof.name().to_string(),
                });
            }
        }
        if m.clone().cholesky().is_none() {
            return Err(TrainError::Numerical(
                "the mass matrix is not positive definite".into(),
            ));
        }
        self.mass = m;
        self.stiffness = k;
        self.damping = c;
        self.gravity_load = grav;
        Ok(())
    }

    pub fn n_dofs(&self) -> usize {
        self.dofs.len()
    }

    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// Global index of a body's own DOF.
    pub fn dof_index(&self, body: usize, dof: Dof) -> Option<usize> {
        self.bodies[body]
            .own
            .iter()
            .find(|o| o.0 == dof)
            .map(|o| o.1)
    }

    /// Row of the displacement of a point of body `body` (nominal position `at`) along
    /// the unit direction `d`: d · (u + θ × r).
    pub fn point_row(&self, body: usize, at: [f64; 3], d: [f64; 3]) -> SparseRow {
        let b = &self.bodies[body];
        let r = sub(at, b.position);
        let mut row = SparseRow::new();
        for (axis, &dk) in d.iter().enumerate() {
            if dk != 0.0 {
                row.add_scaled(&translation_row(&b.rows, r, axis), dk);
            }
        }
        row.prune();
        row
    }

    /// Row of a body's rotation about one axis.
    pub fn rotation_row(&self, body: usize, axis: Dof) -> SparseRow {
        self.bodies[body].rows[axis.component()].clone()
    }

    /// Displacement (x, y, z) of a point of a body for the DOF vector `u` (works for
    /// velocities and accelerations too, the map being linear).
    pub fn point_motion(&self, body: usize, at: [f64; 3], u: &[f64]) -> [f64; 3] {
        let b = &self.bodies[body];
        let r = sub(at, b.position);
        [0, 1, 2].map(|axis| translation_row(&b.rows, r, axis).dot(u))
    }

    /// Add a force `f` (x, y, z) and moment `m` (about x, y, z) acting at a body's
    /// reference point to the generalised load vector `out` (Tᵀ [f; m]): the building
    /// block for trajectory-frame inertial loads (−m a_frame, −J Ω̇ …).
    pub fn add_body_load(&self, body: usize, f: [f64; 3], m: [f64; 3], out: &mut [f64]) {
        let rows = &self.bodies[body].rows;
        let w = [f[0], f[1], f[2], m[0], m[1], m[2]];
        for (c, row) in rows.iter().enumerate() {
            if w[c] != 0.0 {
                for &(i, a) in &row.entries {
                    out[i] += a * w[c];
                }
            }
        }
    }

    /// DOF vector of a small rigid motion of the whole model: translation `tr` and
    /// rotation `rot` about the origin; each body's own DOFs take the matching component
    /// of the rigid motion at its reference point (M·rigid_motion(a) is the inertial load
    /// of a uniform frame acceleration a).
    pub fn rigid_motion(&self, tr: [f64; 3], rot: [f64; 3]) -> Vec<f64> {
        let mut u = vec![0.0; self.n_dofs()];
        for b in &self.bodies {
            let r = b.position;
            let disp = [
                tr[1] + rot[2] * r[0] - rot[0] * r[2],
                tr[2] + rot[0] * r[1] - rot[1] * r[0],
            ];
            for &(d, g) in &b.own {
                u[g] = match d {
                    Dof::Y => disp[0],
                    Dof::Z => disp[1],
                    Dof::Roll => rot[0],
                    Dof::Pitch => rot[1],
                    Dof::Yaw => rot[2],
                };
            }
        }
        u
    }

    /// The 6-component motion (x, y, z, roll, pitch, yaw) of a body's reference point.
    pub fn body_motion(&self, body: usize, u: &[f64]) -> [f64; 6] {
        let rows = &self.bodies[body].rows;
        [0, 1, 2, 3, 4, 5].map(|c| rows[c].dot(u))
    }
}

/// Row of translation component `axis` (0 x, 1 y, 2 z) of the point at offset r from a
/// body whose reference-point rows are `rows`: u_p = u + θ × r.
fn translation_row(rows: &[SparseRow; COMPONENTS], r: [f64; 3], axis: usize) -> SparseRow {
    let (phi, theta, psi) = (&rows[3], &rows[4], &rows[5]);
    let mut out = rows[axis].clone();
    match axis {
        0 => {
            out.add_scaled(theta, r[2]);
            out.add_scaled(psi, -r[1]);
        }
        1 => {
            out.add_scaled(psi, r[0]);
            out.add_scaled(phi, -r[2]);
        }
        _ => {
            out.add_scaled(phi, r[1]);
            out.add_scaled(theta, -r[0]);
        }
    }
    out
}

fn add_outer(m: &mut DMatrix<f64>, row: &SparseRow, w: f64) {
    if w == 0.0 {
        return;
    }
    for &(i, a) in &row.entries {
        for &(j, b) in &row.entries {
            m[(i, j)] += w * (a * b); // a·b first: exactly symmetric
        }
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn unit(d: [f64; 3]) -> Option<[f64; 3]> {
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    (n.is_finite() && n > 0.0).then(|| [d[0] / n, d[1] / n, d[2] / n])
}
