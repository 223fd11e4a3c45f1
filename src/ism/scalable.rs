//! The global r³ interpolant fitted and evaluated by the `ferreus_rbf` crate (MIT), kept beside
//! our own scalable path ([`super::pou`]) for comparison ([`super::solve::Solver::Fmm`]): a domain-decomposition preconditioner inside
//! flexible GMRES, with matrix–vector products and evaluation by a black-box fast multipole
//! method (Chebyshev interpolation) for the cubic kernel φ(r) = r³ with linear drift — the
//! same function space as the dense path (8.4).
//!
//! It computes the same function as the dense path (8.4), which the partition of unity does
//! not; but on this 2-core machine it fitted 10k constraints in 163 s (`benches/README.md`),
//! an order of magnitude over the dense path there, so it is not the default scalable path.
//!
//! Its API panics on points outside the evaluator's extents and on non-3-column input: the
//! wrapper only passes finite 3-column data and builds the evaluator over the polygoniser's
//! box (grown slightly) before evaluating, and refuses targets outside with a −1 ("outside")
//! value never reached in practice (the polygoniser only evaluates inside its box).
//!
//! Behind the cargo feature `ferreus` (not a default: ≈ 30 % of a cold build; enable it with
//! `cargo build --release --features ferreus`). Without it [`solve_scalable`] returns
//! [`IsmError::FmmUnavailable`].

#[cfg(feature = "ferreus")]
mod imp {
    use super::super::IsmError;
    use super::super::constraints::Constraint;
    use super::super::solve::{Fit, Implicit, check_solvable};
    use crate::predicates::Point3;
    use faer023::Mat;
    use ferreus_rbf::RBFInterpolator;
    use ferreus_rbf::config::Params;
    use ferreus_rbf::interpolant_config::{
        FittingAccuracy, FittingAccuracyType, InterpolantSettings, RBFKernelType,
    };

    /// Absolute residual the iterative solver is asked for (h values are ±1, 0).
    pub const SCALABLE_TOLERANCE: f64 = 1e-7;

    /// A fitted interpolant with its fast evaluator.
    pub struct FmmRbf {
        rbf: RBFInterpolator,
        n: usize,
        extents: Option<[f64; 6]>,
    }

    impl FmmRbf {
        pub fn len(&self) -> usize {
            self.n
        }
        pub fn is_empty(&self) -> bool {
            self.n == 0
        }
        /// Builds the FMM evaluator over `[lo, hi]` grown by 1 % (and the constraints' extent).
        pub fn prepare(&mut self, lo: Point3, hi: Point3) {
            let g = 0.01 * (hi.x - lo.x).max(hi.y - lo.y).max(hi.z - lo.z).max(1e-300);
            let e = [lo.x - g, lo.y - g, lo.z - g, hi.x + g, hi.y + g, hi.z + g];
            if let Some(old) = self.extents
                && old[0] <= e[0]
                && old[1] <= e[1]
                && old[2] <= e[2]
                && old[3] >= e[3]
                && old[4] >= e[4]
                && old[5] >= e[5]
            {
                return;
            }
            self.rbf.build_evaluator(Some(e.to_vec()));
            self.extents = Some(e);
        }
        pub fn eval_many(&mut self, pts: &[Point3]) -> Vec<f64> {
            if pts.is_empty() {
                return Vec::new();
            }
            let Some(e) = self.extents else {
                return vec![f64::NAN; pts.len()];
            };
            let inside = |p: &Point3| {
                p.x >= e[0]
                    && p.y >= e[1]
                    && p.z >= e[2]
                    && p.x <= e[3]
                    && p.y <= e[4]
                    && p.z <= e[5]
            };
            let idx: Vec<usize> = (0..pts.len()).filter(|&i| inside(&pts[i])).collect();
            let mut out = vec![-1.0; pts.len()];
            if idx.is_empty() {
                return out;
            }
            let m = Mat::<f64>::from_fn(idx.len(), 3, |r, c| {
                let p = pts[idx[r]];
                [p.x, p.y, p.z][c]
            });
            let v = self.rbf.evaluate_targets(m.as_ref());
            for (r, &i) in idx.iter().enumerate() {
                out[i] = v[(r, 0)];
            }
            out
        }
    }

    /// Fits the constraints with `ferreus_rbf` (FGMRES + domain decomposition + FMM).
    pub fn solve_scalable(cs: &[Constraint]) -> Result<Fit, IsmError> {
        check_solvable(cs)?;
        let n = cs.len();
        let pts = Mat::<f64>::from_fn(n, 3, |r, c| {
            let p = cs[r].location;
            [p.x, p.y, p.z][c]
        });
        let vals = Mat::<f64>::from_fn(n, 1, |r, _| cs[r].value);
        let settings = InterpolantSettings::builder(RBFKernelType::Cubic)
            .fitting_accuracy(FittingAccuracy {
                tolerance: SCALABLE_TOLERANCE,
                tolerance_type: FittingAccuracyType::Absolute,
            })
            .build();
        // Our constraints are already de-duplicated exactly; the crate's own near-duplicate
        // removal would drop constraints silently, so it is off.
        let params = Params::builder(RBFKernelType::Cubic)
            .test_unique(false)
            .build();
        let rbf = RBFInterpolator::builder(pts, vals, settings)
            .params(params)
            .build();
        let implicit = Implicit::Fmm(FmmRbf {
            rbf,
            n,
            extents: None,
        });
        Fit::measured(implicit, cs, 0, None)
    }
}
#[cfg(feature = "ferreus")]
pub use imp::{FmmRbf, SCALABLE_TOLERANCE, solve_scalable};
/// Whether the scalable path is built in (cargo feature `scalable`).
pub const AVAILABLE: bool = cfg!(feature = "ferreus");

#[cfg(not(feature = "ferreus"))]
mod imp {
    use super::super::IsmError;
    use super::super::constraints::Constraint;
    use super::super::solve::Fit;
    use crate::predicates::Point3;

    /// Absolute residual the iterative solver is asked for (h values are ±1, 0).
    pub const SCALABLE_TOLERANCE: f64 = 1e-7;

    /// Placeholder: the crate was built without the `ferreus` feature; never constructed.
    pub struct FmmRbf(());

    impl FmmRbf {
        pub fn len(&self) -> usize {
            0
        }
        pub fn is_empty(&self) -> bool {
            true
        }
        pub fn prepare(&mut self, _lo: Point3, _hi: Point3) {}
        pub fn eval_many(&mut self, pts: &[Point3]) -> Vec<f64> {
            vec![f64::NAN; pts.len()]
        }
    }

    /// Without the `ferreus` feature there is no FMM path.
    pub fn solve_scalable(_cs: &[Constraint]) -> Result<Fit, IsmError> {
        Err(IsmError::FmmUnavailable)
    }
}
#[cfg(not(feature = "ferreus"))]
pub use imp::{FmmRbf, SCALABLE_TOLERANCE, solve_scalable};
