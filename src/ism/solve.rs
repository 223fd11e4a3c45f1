//! The implicit function (thesis §8.3, §9.2, Algorithm 14; SPEC.md §5.2).
//!
//! f(x) = Σ_j w_j φ(|x − c_j|) + p0 + p1 x + p2 y + p3 z with the triharmonic radial basis
//! function φ(r) = r³ (Duchon's minimiser of the 3D thin-plate energy) and a degree-one
//! polynomial, fitted to the constraints (c_i, h_i) through the (n+4)×(n+4) symmetric saddle
//! system (8.4):
//!
//! ```text
//! [ Φ  P ] [w]   [h]
//! [ Pᵀ 0 ] [p] = [0]      Φ_ij = |c_i − c_j|³,  P_i = (1, x_i, y_i, z_i)
//! ```
//!
//! Coordinates are centred on the constraints' bounding-box centre and divided by its largest
//! half side before anything is computed (so |x| ≤ 1: the entries of Φ and P are of like size,
//! which keeps the system well scaled); the polynomial is expressed in those coordinates.
//!
//! Two paths:
//! * [`Solver::Dense`]: the symmetric indefinite Bunch–Kaufman factorisation LBLᵀ of `faer`
//!   (multithreaded through faer's global `Par`), followed by iterative refinement steps
//!   while they reduce the residual. O(n²) memory, O(n³) time: the default up to
//!   [`DENSE_LIMIT`] constraints (n = 10k: ~0.8 GB for the matrix and as much for the factor).
//! * [`Solver::Scalable`]: see [`super::scalable`] (the `ferreus_rbf` crate: domain-
//!   decomposition-preconditioned FGMRES with a black-box fast multipole method for r³).
//!
//! Both report the achieved residual max_i |f(c_i) − h_i| evaluated with the same evaluator the
//! polygoniser uses.
//!
//! The system is singular when all constraints are coplanar (the polynomial's normal
//! coefficient is then undetermined): that is refused up front with an exact `orient3d` test.

use super::IsmError;
use super::constraints::Constraint;
use crate::predicates::{Point3, Sign, orient2d, orient3d};
use faer::{Mat, Side, linalg::solvers::Solve};
use rayon::prelude::*;

/// Above this many constraints [`Solver::Auto`] uses the scalable path.
pub const DENSE_LIMIT: usize = 10_000;

/// Which linear solver fits the weights.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Solver {
    /// Dense up to [`DENSE_LIMIT`] constraints, scalable beyond.
    #[default]
    Auto,
    Dense,
    Scalable,
}

impl Solver {
    pub fn name(self) -> &'static str {
        match self {
            Solver::Auto => "auto",
            Solver::Dense => "dense-lblt",
            Solver::Scalable => "scalable-ferreus-fmm",
        }
    }
}

/// Maps data coordinates to the solver's centred, scaled frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub center: [f64; 3],
    /// Data units per solver unit.
    pub scale: f64,
}

impl Frame {
    pub fn of(points: &[Point3]) -> Frame {
        let (lo, hi) = super::constraints::bbox(points.iter().copied()).unwrap_or_default();
        let center = [
            0.5 * (lo.x + hi.x),
            0.5 * (lo.y + hi.y),
            0.5 * (lo.z + hi.z),
        ];
        let half = 0.5 * (hi.x - lo.x).max(hi.y - lo.y).max(hi.z - lo.z);
        Frame {
            center,
            scale: if half > 0.0 { half } else { 1.0 },
        }
    }
    #[inline]
    pub fn to_local(&self, p: Point3) -> [f64; 3] {
        [
            (p.x - self.center[0]) / self.scale,
            (p.y - self.center[1]) / self.scale,
            (p.z - self.center[2]) / self.scale,
        ]
    }
}

/// A fitted dense interpolant (centres stored as structure of arrays for vectorised
/// evaluation).
#[derive(Clone, Debug, PartialEq)]
pub struct DenseRbf {
    pub frame: Frame,
    xs: Vec<f64>,
    ys: Vec<f64>,
    zs: Vec<f64>,
    weights: Vec<f64>,
    /// p0 + p1 x + p2 y + p3 z in the local frame.
    pub poly: [f64; 4],
}

impl DenseRbf {
    /// f at a point given in local coordinates.
    #[inline]
    pub fn eval_local(&self, q: [f64; 3]) -> f64 {
        let mut acc = 0.0;
        // Plain indexed loop over equal-length slices: auto-vectorised.
        let n = self.weights.len();
        let (xs, ys, zs, ws) = (
            &self.xs[..n],
            &self.ys[..n],
            &self.zs[..n],
            &self.weights[..n],
        );
        for j in 0..n {
            let dx = q[0] - xs[j];
            let dy = q[1] - ys[j];
            let dz = q[2] - zs[j];
            let r2 = dx * dx + dy * dy + dz * dz;
            acc += ws[j] * r2 * r2.sqrt();
        }
        acc + self.poly[0] + self.poly[1] * q[0] + self.poly[2] * q[1] + self.poly[3] * q[2]
    }
    pub fn len(&self) -> usize {
        self.weights.len()
    }
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }
}

/// The implicit function, whichever path fitted it. (One value per run: the size difference
/// between the variants does not matter.)
#[allow(clippy::large_enum_variant)]
pub enum Implicit {
    Dense(DenseRbf),
    Scalable(super::scalable::FmmRbf),
}

impl std::fmt::Debug for Implicit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Implicit::Dense(d) => write!(f, "Implicit::Dense({} centres)", d.len()),
            Implicit::Scalable(s) => write!(f, "Implicit::Scalable({} centres)", s.len()),
        }
    }
}

impl Implicit {
    /// f at many points (data coordinates), in parallel.
    pub fn eval_many(&mut self, pts: &[Point3]) -> Vec<f64> {
        match self {
            Implicit::Dense(d) => pts
                .par_iter()
                .with_min_len(64)
                .map(|&p| d.eval_local(d.frame.to_local(p)))
                .collect(),
            Implicit::Scalable(s) => s.eval_many(pts),
        }
    }
    /// Prepares the fast evaluator for targets inside `[lo, hi]` (no-op for the dense path).
    pub fn prepare(&mut self, lo: Point3, hi: Point3) {
        if let Implicit::Scalable(s) = self {
            s.prepare(lo, hi);
        }
    }
    pub fn solver(&self) -> Solver {
        match self {
            Implicit::Dense(_) => Solver::Dense,
            Implicit::Scalable(_) => Solver::Scalable,
        }
    }
}

/// A fitted function and how well it fits.
#[derive(Debug)]
pub struct Fit {
    pub implicit: Implicit,
    /// max_i |f(c_i) − h_i|.
    pub residual: f64,
    /// Refinement steps (dense) or solver iterations (scalable) reported.
    pub iterations: usize,
}

/// Refuses constraint sets that make (8.4) singular: all locations coplanar, or a single value.
pub fn check_solvable(cs: &[Constraint]) -> Result<(), IsmError> {
    let Some(first) = cs.first() else {
        return Err(IsmError::NoContours);
    };
    if cs.iter().all(|c| c.value == first.value) {
        return Err(IsmError::SingleValue);
    }
    let a = first.location;
    let Some(b) = cs.iter().map(|c| c.location).find(|&p| p != a) else {
        return Err(IsmError::Coplanar);
    };
    let collinear = |c: Point3| {
        orient2d(a.xy(), b.xy(), c.xy()) == Sign::Zero
            && orient2d(
                crate::predicates::Point2::new(a.y, a.z),
                crate::predicates::Point2::new(b.y, b.z),
                crate::predicates::Point2::new(c.y, c.z),
            ) == Sign::Zero
            && orient2d(
                crate::predicates::Point2::new(a.z, a.x),
                crate::predicates::Point2::new(b.z, b.x),
                crate::predicates::Point2::new(c.z, c.x),
            ) == Sign::Zero
    };
    let Some(c) = cs.iter().map(|c| c.location).find(|&p| !collinear(p)) else {
        return Err(IsmError::Coplanar);
    };
    if cs
        .iter()
        .all(|d| orient3d(a, b, c, d.location) == Sign::Zero)
    {
        return Err(IsmError::Coplanar);
    }
    Ok(())
}

/// Dense fit of (8.4) with faer's LBLᵀ (Bunch–Kaufman) and iterative refinement.
pub fn solve_dense(cs: &[Constraint]) -> Result<Fit, IsmError> {
    check_solvable(cs)?;
    let n = cs.len();
    let locs: Vec<Point3> = cs.iter().map(|c| c.location).collect();
    let frame = Frame::of(&locs);
    let local: Vec<[f64; 3]> = locs.iter().map(|&p| frame.to_local(p)).collect();
    let m = n + 4;
    let mut a = Mat::<f64>::zeros(m, m);
    // Column-major fill, columns in parallel.
    a.par_col_chunks_mut(1).enumerate().for_each(|(j, col)| {
        let mut col = col.col_mut(0);
        if j < n {
            let cj = local[j];
            for i in 0..n {
                let ci = local[i];
                let dx = ci[0] - cj[0];
                let dy = ci[1] - cj[1];
                let dz = ci[2] - cj[2];
                let r2 = dx * dx + dy * dy + dz * dz;
                col[i] = r2 * r2.sqrt();
            }
            col[n] = 1.0;
            col[n + 1] = cj[0];
            col[n + 2] = cj[1];
            col[n + 3] = cj[2];
        } else {
            let k = j - n;
            for i in 0..n {
                col[i] = if k == 0 { 1.0 } else { local[i][k - 1] };
            }
        }
    });
    let mut rhs = Mat::<f64>::zeros(m, 1);
    for (i, c) in cs.iter().enumerate() {
        rhs[(i, 0)] = c.value;
    }
    let fact = a.lblt(Side::Lower);
    let mut x = fact.solve(&rhs);
    if !(0..m).all(|i| x[(i, 0)].is_finite()) {
        return Err(IsmError::Singular);
    }
    let mut steps = 0;
    let mut res = residual_vec(&a, &x, &rhs);
    let mut rmax = max_abs(&res);
    // Iterative refinement while it helps (at most 3 steps).
    while steps < 3 && rmax > 1e-14 {
        let dx = fact.solve(&res);
        let x2 = &x + &dx;
        let res2 = residual_vec(&a, &x2, &rhs);
        let r2 = max_abs(&res2);
        if !(r2 < rmax) {
            break;
        }
        x = x2;
        res = res2;
        rmax = r2;
        steps += 1;
    }
    drop(a);
    let rbf = DenseRbf {
        frame,
        xs: local.iter().map(|p| p[0]).collect(),
        ys: local.iter().map(|p| p[1]).collect(),
        zs: local.iter().map(|p| p[2]).collect(),
        weights: (0..n).map(|i| x[(i, 0)]).collect(),
        poly: [x[(n, 0)], x[(n + 1, 0)], x[(n + 2, 0)], x[(n + 3, 0)]],
    };
    let mut implicit = Implicit::Dense(rbf);
    let residual = residual_of(&mut implicit, cs);
    if !residual.is_finite() {
        return Err(IsmError::Singular);
    }
    Ok(Fit {
        implicit,
        residual,
        iterations: steps,
    })
}

fn residual_vec(a: &Mat<f64>, x: &Mat<f64>, b: &Mat<f64>) -> Mat<f64> {
    b - a * x
}

fn max_abs(v: &Mat<f64>) -> f64 {
    (0..v.nrows()).map(|i| v[(i, 0)].abs()).fold(0.0, f64::max)
}

/// max_i |f(c_i) − h_i| with the function's own evaluator.
pub fn residual_of(f: &mut Implicit, cs: &[Constraint]) -> f64 {
    let pts: Vec<Point3> = cs.iter().map(|c| c.location).collect();
    if let Some((lo, hi)) = super::constraints::bbox(pts.iter().copied()) {
        f.prepare(lo, hi);
    }
    let v = f.eval_many(&pts);
    v.iter()
        .zip(cs)
        .map(|(v, c)| (v - c.value).abs())
        .fold(0.0, |m, r| if r.is_nan() || r > m { r } else { m })
}
