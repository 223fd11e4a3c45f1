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
//! * [`Solver::Scalable`]: see [`super::pou`] — a partition of unity of local dense r³ fits
//!   over an octree cover (ours; interpolation at every constraint kept). The default
//!   beyond [`DENSE_LIMIT`].
//! * [`Solver::Fmm`]: see [`super::scalable`] (the `ferreus_rbf` crate: domain-
//!   decomposition-preconditioned FGMRES with a black-box fast multipole method for r³, the
//!   global interpolant), only with the cargo feature `ferreus`; kept for comparison
//!   (`benches/README.md`: slower than [`Solver::Scalable`] at every n measured).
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
/// The dense path refuses more constraints than this (memory: 16·n² bytes for the matrix and
/// as much for its factor, ≈ 13 GB at 20k).
pub const DENSE_MAX: usize = 20_000;

/// Which linear solver fits the weights.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Solver {
    /// Dense up to [`DENSE_LIMIT`] constraints, scalable beyond.
    #[default]
    Auto,
    Dense,
    /// Partition of unity of local dense fits ([`super::pou`]).
    Scalable,
    /// `ferreus_rbf`'s FMM-accelerated global solve (cargo feature `ferreus`).
    Fmm,
}

impl Solver {
    pub fn name(self) -> &'static str {
        match self {
            Solver::Auto => "auto",
            Solver::Dense => "dense-lblt",
            Solver::Scalable => "scalable-pou",
            Solver::Fmm => "fmm-ferreus",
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
    ///
    /// The sum Σ w_j |q − c_j|³ is accumulated with compensated (TwoSum, Neumaier) summation
    /// in four independent lanes: the weights of (8.4) are large and of both signs, so a plain
    /// f64 sum loses digits to cancellation — enough to put the residual at the constraints
    /// above 1e-8 for a few thousand contour points (the bunny). The compensation costs a few
    /// additions per term next to the square root.
    #[inline]
    pub fn eval_local(&self, q: [f64; 3]) -> f64 {
        const L: usize = 4;
        let n = self.weights.len();
        let (xs, ys, zs, ws) = (
            &self.xs[..n],
            &self.ys[..n],
            &self.zs[..n],
            &self.weights[..n],
        );
        let mut sum = [0.0f64; L];
        let mut comp = [0.0f64; L];
        let full = n - n % L;
        let mut j = 0;
        while j < full {
            for l in 0..L {
                let k = j + l;
                let dx = q[0] - xs[k];
                let dy = q[1] - ys[k];
                let dz = q[2] - zs[k];
                let r2 = dx * dx + dy * dy + dz * dz;
                let t = ws[k] * (r2 * r2.sqrt());
                let u = sum[l] + t;
                let bp = u - sum[l];
                comp[l] += (sum[l] - (u - bp)) + (t - bp);
                sum[l] = u;
            }
            j += L;
        }
        for k in full..n {
            let dx = q[0] - xs[k];
            let dy = q[1] - ys[k];
            let dz = q[2] - zs[k];
            let r2 = dx * dx + dy * dy + dz * dz;
            let t = ws[k] * (r2 * r2.sqrt());
            let u = sum[0] + t;
            let bp = u - sum[0];
            comp[0] += (sum[0] - (u - bp)) + (t - bp);
            sum[0] = u;
        }
        let poly = [
            self.poly[0],
            self.poly[1] * q[0],
            self.poly[2] * q[1],
            self.poly[3] * q[2],
        ];
        // Final exact-ish combination of the lanes and the polynomial terms.
        let mut s = 0.0f64;
        let mut c = 0.0f64;
        for t in sum.into_iter().chain(poly) {
            let u = s + t;
            let bp = u - s;
            c += (s - (u - bp)) + (t - bp);
            s = u;
        }
        s + (c + comp.iter().sum::<f64>())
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
    Pou(super::pou::PouRbf),
    Fmm(super::scalable::FmmRbf),
}

impl std::fmt::Debug for Implicit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Implicit::Dense(d) => write!(f, "Implicit::Dense({} centres)", d.len()),
            Implicit::Pou(s) => write!(
                f,
                "Implicit::Pou({} centres, {} pieces)",
                s.len(),
                s.pieces()
            ),
            Implicit::Fmm(s) => write!(f, "Implicit::Fmm({} centres)", s.len()),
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
            Implicit::Pou(s) => s.eval_many(pts),
            Implicit::Fmm(s) => s.eval_many(pts),
        }
    }
    /// Prepares the fast evaluator for targets inside `[lo, hi]` (no-op for the dense path).
    pub fn prepare(&mut self, lo: Point3, hi: Point3) {
        if let Implicit::Fmm(s) = self {
            s.prepare(lo, hi);
        }
    }
    pub fn solver(&self) -> Solver {
        match self {
            Implicit::Dense(_) => Solver::Dense,
            Implicit::Pou(_) => Solver::Scalable,
            Implicit::Fmm(_) => Solver::Fmm,
        }
    }
}

/// A fitted function and how well it fits.
#[derive(Debug)]
pub struct Fit {
    pub implicit: Implicit,
    /// max_i |f(c_i) − h_i|.
    pub residual: f64,
    /// Refinement steps (dense; 0 for the other paths).
    pub iterations: usize,
    /// The partition of unity's pieces (scalable path only).
    pub pou: Option<super::pou::PouStats>,
}

impl Fit {
    /// A fitted function with its residual max_i |f(c_i) − h_i| measured by its own
    /// evaluator; a non-finite residual means the solve failed ([`IsmError::Singular`]).
    pub(super) fn measured(
        mut implicit: Implicit,
        cs: &[Constraint],
        iterations: usize,
        pou: Option<super::pou::PouStats>,
    ) -> Result<Fit, IsmError> {
        let residual = residual_of(&mut implicit, cs);
        if !residual.is_finite() {
            return Err(IsmError::Singular);
        }
        Ok(Fit {
            implicit,
            residual,
            iterations,
            pou,
        })
    }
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
    // The factor holds its own copy: the matrix is not needed again (the residuals below are
    // computed from the weights, with the compensated evaluator).
    drop(a);
    let x = fact.solve(&rhs);
    if !(0..m).all(|i| x[(i, 0)].is_finite()) {
        return Err(IsmError::Singular);
    }
    let mut rbf = DenseRbf {
        frame,
        xs: local.iter().map(|p| p[0]).collect(),
        ys: local.iter().map(|p| p[1]).collect(),
        zs: local.iter().map(|p| p[2]).collect(),
        weights: (0..n).map(|i| x[(i, 0)]).collect(),
        poly: [x[(n, 0)], x[(n + 1, 0)], x[(n + 2, 0)], x[(n + 3, 0)]],
    };
    // Iterative refinement with residuals computed by compensated sums (so more accurately
    // than the solution), while it reduces max |r| (at most 4 steps).
    let mut steps = 0;
    let (mut res, mut rmax) = system_residual(&rbf, &local, cs);
    while steps < 4 && rmax > 0.0 {
        let dx = fact.solve(&res);
        let mut next = rbf.clone();
        for (k, w) in next.weights.iter_mut().enumerate() {
            *w += dx[(k, 0)];
        }
        for (k, p) in next.poly.iter_mut().enumerate() {
            *p += dx[(n + k, 0)];
        }
        let (res2, r2) = system_residual(&next, &local, cs);
        if !(r2 < rmax) {
            break;
        }
        rbf = next;
        res = res2;
        rmax = r2;
        steps += 1;
    }
    Fit::measured(Implicit::Dense(rbf), cs, steps, None)
}

/// The residual of (8.4), `b − A·x`, from the fitted function: `h_i − f(c_i)` for the
/// constraint rows and `−Σ_j w_j P_j` for the polynomial rows (compensated sums), with its
/// largest magnitude.
fn system_residual(rbf: &DenseRbf, local: &[[f64; 3]], cs: &[Constraint]) -> (Mat<f64>, f64) {
    let n = cs.len();
    let top: Vec<f64> = local
        .par_iter()
        .with_min_len(64)
        .zip(cs.par_iter())
        .map(|(&p, c)| c.value - rbf.eval_local(p))
        .collect();
    let mut bottom = [0.0f64; 4];
    for (k, b) in bottom.iter_mut().enumerate() {
        let (mut s, mut c) = (0.0f64, 0.0f64);
        for (w, p) in rbf.weights.iter().zip(local) {
            let t = -w * if k == 0 { 1.0 } else { p[k - 1] };
            let u = s + t;
            let bp = u - s;
            c += (s - (u - bp)) + (t - bp);
            s = u;
        }
        *b = s + c;
    }
    let r = Mat::<f64>::from_fn(n + 4, 1, |i, _| if i < n { top[i] } else { bottom[i - n] });
    let rmax = top
        .iter()
        .chain(&bottom)
        .map(|v| v.abs())
        .fold(0.0, |m, v| if v.is_nan() || v > m { v } else { m });
    (r, rmax)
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
