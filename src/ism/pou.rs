//! The scalable path: a partition of unity of local r³ interpolants (SPEC.md §5.2, "push this
//! limit"; thesis §12.3).
//!
//! The dense system (8.4) costs O(n³) time and O(n²) memory, hours and ~160 GB at n = 1e5.
//! This path keeps the thesis's basis — r³ with a degree-one polynomial, fitted by the dense
//! LBLᵀ solver of [`super::solve`] — but only on pieces of the constraint set, and blends the
//! pieces with smooth weights:
//!
//! ```text
//! f(x) = Σ_i ψ(|x − o_i| / R_i) f_i(x)  /  Σ_i ψ(|x − o_i| / R_i),   ψ(t) = (1 − t)⁴ (4t + 1)
//! ```
//!
//! where ψ is Wendland's C² function (zero for t ≥ 1), and f_i interpolates exactly the
//! constraints inside the ball B(o_i, R_i).
//!
//! * **Cover.** The constraints' bounding cube is split as an octree until the ball around
//!   each leaf — centred on the leaf, radius [`OVERLAP`] × its half diagonal, so neighbouring
//!   balls overlap and every point of the cube has a positive weight — holds at most
//!   [`LEAF_MAX`] constraints. A ball whose constraints all have one value gets that constant
//!   (deep inside or outside the object; exact at its constraints). A ball with too few
//!   constraints for a well-posed local system (none, fewer than [`LEAF_MIN`] of two values,
//!   or all coplanar: a piece of one contour plane)
//!   is grown to its k nearest constraints, k = [`LEAF_MIN`], doubled until it is well posed
//!   or of one value (at most 4 × [`LEAF_MAX`]: else a typed error naming the place). Growing
//!   by radius would not do: a ball in the empty inside of a closed shell would take the whole
//!   shell at once.
//! * **Interpolation is kept.** A constraint c lies strictly inside every ball whose weight is
//!   positive at c (the same squared distance decides both), so every local fit with a
//!   non-zero weight at c interpolates c, and f(c) = h(c) up to the local solves' residuals —
//!   the global residual reported is measured on the blended function, at every constraint.
//! * **What changes.** Away from the constraints f is a blend of minimum-energy interpolants of
//!   overlapping neighbourhoods, not the global minimum-energy interpolant: the zero set is as
//!   smooth (C²) and lies between the same margins, but it is not the dense path's surface.
//!   The polygoniser needs nothing else (f is defined and of the right sign everywhere; §12.3's
//!   concern is bases of compact support, whose sum vanishes away from the data, not this).
//! * **Cost.** For surface data each constraint falls in a few balls, so the fit is a few
//!   hundred dense solves of ≤ [`LEAF_MAX`] unknowns (in parallel), and an evaluation sums over
//!   the few balls that contain the point, O(LEAF_MAX) each.

use super::IsmError;
use super::constraints::Constraint;
use super::solve::{DenseRbf, Fit, Implicit, check_solvable, solve_dense};
use crate::predicates::Point3;
use rayon::prelude::*;

/// Most constraints in one leaf's ball before the leaf is split.
pub const LEAF_MAX: usize = 1_000;
/// Fewest constraints in a leaf's ball (grown until it has them).
pub const LEAF_MIN: usize = 64;
/// Ball radius over the leaf's half diagonal (> 1, so the balls cover the cube with overlap).
pub const OVERLAP: f64 = 1.5;
/// Octree depth limit (the constraints are de-duplicated and spaced, so it is not reached in
/// practice; a leaf at this depth keeps all its constraints).
const MAX_DEPTH: u32 = 16;

/// A local interpolant: the dense r³ fit of a ball's constraints, or the constant value of a
/// ball whose constraints all have one value (deep inside or outside the object).
#[derive(Clone, Debug)]
enum Local {
    Rbf(DenseRbf),
    Constant(f64),
}

impl Local {
    #[inline]
    fn eval(&self, p: Point3) -> f64 {
        match self {
            Local::Rbf(f) => f.eval_local(f.frame.to_local(p)),
            Local::Constant(v) => *v,
        }
    }
}

/// One local interpolant and its ball of influence.
#[derive(Clone, Debug)]
struct Piece {
    center: [f64; 3],
    radius2: f64,
    radius: f64,
    f: Local,
}

/// The blended function (see the module doc).
#[derive(Clone, Debug)]
pub struct PouRbf {
    pieces: Vec<Piece>,
    /// Uniform bins over the cube (grown by the largest radius): the pieces whose ball meets
    /// each bin.
    lo: [f64; 3],
    bin: f64,
    dims: usize,
    bins: Vec<Vec<u32>>,
    n: usize,
}

/// What [`solve_pou`] did, for the stats.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct PouStats {
    pub pieces: usize,
    /// Largest and mean number of constraints in one piece.
    pub largest_piece: usize,
    pub mean_piece: f64,
    /// Pieces whose ball had to grow to be well posed.
    pub grown: usize,
    /// Pieces whose constraints all have one value (a constant, deep inside or outside).
    pub constant: usize,
    /// Largest residual of a local dense solve at its own constraints.
    pub worst_local_residual: f64,
}

fn dist2(a: [f64; 3], b: Point3) -> f64 {
    let (dx, dy, dz) = (b.x - a[0], b.y - a[1], b.z - a[2]);
    dx * dx + dy * dy + dz * dz
}

/// Wendland's C² function of t = d / R (d² < R² assumed).
#[inline]
fn wendland(d2: f64, radius: f64) -> f64 {
    let t = d2.sqrt() / radius;
    let u = 1.0 - t;
    let u2 = u * u;
    u2 * u2 * (4.0 * t + 1.0)
}

impl PouRbf {
    pub fn len(&self) -> usize {
        self.n
    }
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
    pub fn pieces(&self) -> usize {
        self.pieces.len()
    }

    fn bin_of(&self, p: Point3) -> usize {
        let d = self.dims;
        let idx = |v: f64, lo: f64| (((v - lo) / self.bin).floor().max(0.0) as usize).min(d - 1);
        let (i, j, k) = (
            idx(p.x, self.lo[0]),
            idx(p.y, self.lo[1]),
            idx(p.z, self.lo[2]),
        );
        (k * d + j) * d + i
    }

    /// f at a point (data coordinates).
    pub fn eval(&self, p: Point3) -> f64 {
        let (mut acc, mut wsum) = (0.0, 0.0);
        for &i in &self.bins[self.bin_of(p)] {
            let piece = &self.pieces[i as usize];
            let d2 = dist2(piece.center, p);
            if d2 < piece.radius2 {
                let w = wendland(d2, piece.radius);
                acc += w * piece.f.eval(p);
                wsum += w;
            }
        }
        if wsum > 0.0 {
            return acc / wsum;
        }
        // Outside every ball (only outside the constraints' cube): the piece whose ball is
        // nearest, relative to its radius.
        let nearest = self
            .pieces
            .iter()
            .min_by(|a, b| {
                (dist2(a.center, p) / a.radius2).total_cmp(&(dist2(b.center, p) / b.radius2))
            })
            .expect("a fitted PouRbf has pieces");
        nearest.f.eval(p)
    }

    pub fn eval_many(&self, pts: &[Point3]) -> Vec<f64> {
        pts.par_iter()
            .with_min_len(64)
            .map(|&p| self.eval(p))
            .collect()
    }
}

/// A leaf of the cover before its local fit: its ball and the constraints inside.
struct Ball {
    center: [f64; 3],
    /// Squared radius: a constraint is a member iff its squared distance is below it (the
    /// same test gives the weight its support).
    radius2: f64,
    members: Vec<u32>,
    grown: bool,
}

fn inside(cs: &[Constraint], from: &[u32], center: [f64; 3], radius2: f64) -> Vec<u32> {
    from.iter()
        .copied()
        .filter(|&i| dist2(center, cs[i as usize].location) < radius2)
        .collect()
}

/// Whether a ball's constraints make a local fit: all of one value (a constant piece, exact),
/// or at least [`LEAF_MIN`] (all, if there are fewer) of two values and not coplanar (a dense
/// r³ fit). An empty ball, a coplanar one or a small one is not.
fn well_posed(cs: &[Constraint], members: &[u32]) -> bool {
    let Some(&first) = members.first() else {
        return false;
    };
    let v = cs[first as usize].value;
    if members.iter().all(|&i| cs[i as usize].value == v) {
        return true;
    }
    if members.len() < LEAF_MIN.min(cs.len()) {
        return false;
    }
    let local: Vec<Constraint> = members.iter().map(|&i| cs[i as usize]).collect();
    check_solvable(&local).is_ok()
}

/// Most constraints a grown ball may take (its dense solve is then ≈ 16× a leaf's).
const GROWN_MAX: usize = 4 * LEAF_MAX;

/// Grows an ill-posed ball to its k nearest constraints, k = LEAF_MIN, 2·LEAF_MIN, … (all
/// of them within the new radius, ties included), until it is well posed; `false` if that
/// takes more than [`GROWN_MAX`] (and fewer than all) constraints.
fn grow(cs: &[Constraint], b: &mut Ball) -> bool {
    if well_posed(cs, &b.members) {
        return true;
    }
    let mut d2: Vec<f64> = cs.iter().map(|c| dist2(b.center, c.location)).collect();
    d2.sort_unstable_by(f64::total_cmp);
    let n = cs.len();
    let mut k = LEAF_MIN.max(b.members.len() + 1);
    let all: Vec<u32> = (0..n as u32).collect();
    loop {
        let everything = k >= n;
        if everything {
            // Every constraint, with room to spare.
            b.radius2 = b.radius2.max(2.0 * d2[n - 1]);
        } else if k > GROWN_MAX {
            return false;
        } else {
            // Just beyond the k-th smallest squared distance (a relative step: the distances
            // of distinct constraints differ by far more).
            b.radius2 = b.radius2.max(d2[k - 1] * (1.0 + 1e-9));
        }
        b.members = inside(cs, &all, b.center, b.radius2);
        b.grown = true;
        if everything || well_posed(cs, &b.members) {
            return true;
        }
        k *= 2;
    }
}

/// The octree cover of the module doc; `Err(centre)` when a ball cannot be made well posed.
fn cover(cs: &[Constraint]) -> Result<Vec<Ball>, [f64; 3]> {
    let (lo, hi) = super::constraints::bbox(cs.iter().map(|c| c.location))
        .expect("cover of a non-empty constraint set");
    let half = 0.5
        * (hi.x - lo.x)
            .max(hi.y - lo.y)
            .max(hi.z - lo.z)
            .max(f64::MIN_POSITIVE);
    let center = [
        0.5 * (lo.x + hi.x),
        0.5 * (lo.y + hi.y),
        0.5 * (lo.z + hi.z),
    ];
    let all: Vec<u32> = (0..cs.len() as u32).collect();
    let mut leaves = Vec::new();
    // (centre, half side, depth, candidates: the parent's members, a superset since OVERLAP ≥ 1)
    let mut todo = vec![(center, half, 0u32, all)];
    while let Some((c, h, depth, candidates)) = todo.pop() {
        let radius = OVERLAP * 3f64.sqrt() * h;
        let radius2 = radius * radius;
        let members = inside(cs, &candidates, c, radius2);
        if members.len() > LEAF_MAX && depth < MAX_DEPTH {
            for octant in 0..8 {
                let s = |bit: usize| if octant >> bit & 1 == 1 { 0.5 } else { -0.5 };
                let cc = [c[0] + s(0) * h, c[1] + s(1) * h, c[2] + s(2) * h];
                todo.push((cc, 0.5 * h, depth + 1, members.clone()));
            }
            continue;
        }
        leaves.push(Ball {
            center: c,
            radius2,
            members,
            grown: false,
        });
    }
    let ok: Vec<bool> = leaves.par_iter_mut().map(|b| grow(cs, b)).collect();
    match ok.iter().position(|&g| !g) {
        Some(i) => Err(leaves[i].center),
        None => Ok(leaves),
    }
}

/// Fits the constraints by the partition of unity of the module doc.
pub fn solve_pou(cs: &[Constraint]) -> Result<Fit, IsmError> {
    check_solvable(cs)?;
    let balls = cover(cs).map_err(|c| IsmError::NoLocalFit {
        at: Point3::new(c[0], c[1], c[2]),
        constraints: GROWN_MAX,
    })?;
    // Each local solve is dense and itself parallel; two at a time keeps both cores busy
    // without holding more than two factorisations.
    let fits: Vec<Result<(Piece, f64), IsmError>> = balls
        .par_iter()
        .with_max_len(1)
        .map(|b| {
            let local: Vec<Constraint> = b.members.iter().map(|&i| cs[i as usize]).collect();
            let v = local[0].value;
            let (f, residual) = if local.iter().all(|c| c.value == v) {
                (Local::Constant(v), 0.0)
            } else {
                let fit = solve_dense(&local)?;
                let Implicit::Dense(f) = fit.implicit else {
                    unreachable!("solve_dense returns a dense interpolant")
                };
                (Local::Rbf(f), fit.residual)
            };
            Ok((
                Piece {
                    center: b.center,
                    radius2: b.radius2,
                    radius: b.radius2.sqrt(),
                    f,
                },
                residual,
            ))
        })
        .collect();
    let mut pieces = Vec::with_capacity(fits.len());
    let mut worst = 0.0f64;
    for r in fits {
        let (p, res) = r?;
        worst = worst.max(res);
        pieces.push(p);
    }
    let sizes: Vec<usize> = balls.iter().map(|b| b.members.len()).collect();
    let stats = PouStats {
        pieces: pieces.len(),
        largest_piece: sizes.iter().copied().max().unwrap_or(0),
        mean_piece: sizes.iter().sum::<usize>() as f64 / sizes.len().max(1) as f64,
        grown: balls.iter().filter(|b| b.grown).count(),
        constant: pieces
            .iter()
            .filter(|p| matches!(p.f, Local::Constant(_)))
            .count(),
        worst_local_residual: worst,
    };
    let pou = bin_pieces(pieces, cs.len());
    Fit::measured(Implicit::Pou(pou), cs, 0, Some(stats))
}

/// Builds the bins of [`PouRbf`] over the pieces' balls.
fn bin_pieces(pieces: Vec<Piece>, n: usize) -> PouRbf {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    let mut smallest = f64::INFINITY;
    for p in &pieces {
        for a in 0..3 {
            lo[a] = lo[a].min(p.center[a] - p.radius);
            hi[a] = hi[a].max(p.center[a] + p.radius);
        }
        smallest = smallest.min(p.radius);
    }
    let extent = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
    // Bins about the smallest ball's radius, at most 64 per side.
    let dims = ((extent / smallest).ceil() as usize).clamp(1, 64);
    let bin = (extent / dims as f64).max(f64::MIN_POSITIVE);
    let mut bins = vec![Vec::new(); dims * dims * dims];
    let cell = |v: f64, lo: f64| (((v - lo) / bin).floor().max(0.0) as usize).min(dims - 1);
    for (i, p) in pieces.iter().enumerate() {
        let a: Vec<(usize, usize)> = (0..3)
            .map(|k| {
                (
                    cell(p.center[k] - p.radius, lo[k]),
                    cell(p.center[k] + p.radius, lo[k]),
                )
            })
            .collect();
        for z in a[2].0..=a[2].1 {
            for y in a[1].0..=a[1].1 {
                for x in a[0].0..=a[0].1 {
                    bins[(z * dims + y) * dims + x].push(i as u32);
                }
            }
        }
    }
    PouRbf {
        pieces,
        lo,
        bin,
        dims,
        bins,
        n,
    }
}
