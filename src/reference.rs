//! The CGAL reference harness (feature `cgal`; issue 3): safe wrappers over the C++17 code in
//! `reference_cpp/`, compiled by `build.rs` against Debian's CGAL 5.5 (header-only, with GMP and
//! MPFR). It exists for the differential tests and the `compare` binary only; nothing in the
//! library depends on it.
//!
//! * DT2 / DT3 — 2D / 3D Delaunay ("Delone") triangulations: `Delaunay_triangulation_2` and
//!   `Delaunay_triangulation_3` over Epick (`Exact_predicates_inexact_constructions_kernel`).
//! * PMP — CGAL's `Polygon_mesh_processing`: closedness, manifoldness, orientation,
//!   self-intersection, volume, Hausdorff distance of triangle meshes.
//! * The four predicates through Epick, a second exact oracle besides `rug`.
//!
//! Sign conventions (the tests rely on these): CGAL's `orientation` in 2D and
//! `side_of_oriented_circle` agree with [`crate::predicates::orient2d`] and
//! [`crate::predicates::incircle`]. In 3D CGAL calls `(p, q, r, s)` positive when
//! det[q−p, r−p, s−p] > 0, which is the opposite of Shewchuk's orient3d (det[a−d, b−d, c−d]);
//! hence `orientation_3 = −orient3d` and, since "inside" is positive for a positively oriented
//! tetrahedron in both conventions, `side_of_oriented_sphere = −insphere`.

use crate::mesh::TriMesh;
use crate::predicates::{Point2, Point3, Sign};
use std::ffi::CStr;
use std::os::raw::{c_char, c_int};

mod ffi {
    use super::*;
    unsafe extern "C" {
        pub fn delone_cgal_last_error() -> *const c_char;
        pub fn delone_cgal_free(p: *mut std::ffi::c_void);
        pub fn delone_cgal_dt2(
            xy: *const f64,
            n: usize,
            mode: c_int,
            seed: u64,
            tris: *mut *mut u32,
            ntris: *mut usize,
        ) -> c_int;
        pub fn delone_cgal_dt2_count(
            xy: *const f64,
            n: usize,
            mode: c_int,
            seed: u64,
            nfaces: *mut usize,
        ) -> c_int;
        pub fn delone_cgal_dt3(
            xyz: *const f64,
            n: usize,
            tets: *mut *mut u32,
            ntets: *mut usize,
        ) -> c_int;
        pub fn delone_cgal_dt3_count(xyz: *const f64, n: usize, ncells: *mut usize) -> c_int;
        pub fn delone_cgal_orientation_2(cases: *const f64, n: usize, out: *mut i8) -> c_int;
        pub fn delone_cgal_side_of_oriented_circle(
            cases: *const f64,
            n: usize,
            out: *mut i8,
        ) -> c_int;
        pub fn delone_cgal_orientation_3(cases: *const f64, n: usize, out: *mut i8) -> c_int;
        pub fn delone_cgal_side_of_oriented_sphere(
            cases: *const f64,
            n: usize,
            out: *mut i8,
        ) -> c_int;
        pub fn delone_cgal_mesh_properties(
            xyz: *const f64,
            nv: usize,
            tris: *const u32,
            nt: usize,
            flags: *mut i8,
            volume: *mut f64,
        ) -> c_int;
        #[allow(clippy::too_many_arguments)]
        pub fn delone_cgal_hausdorff(
            xyz1: *const f64,
            nv1: usize,
            tris1: *const u32,
            nt1: usize,
            xyz2: *const f64,
            nv2: usize,
            tris2: *const u32,
            nt2: usize,
            samples: usize,
            seed: u32,
            out: *mut f64,
        ) -> c_int;
    }
}

/// A C++ exception (or refused argument) inside the harness, with CGAL's message.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("CGAL reference harness: {0}")]
pub struct CgalError(pub String);

fn status(rc: c_int) -> Result<(), CgalError> {
    if rc == 0 {
        return Ok(());
    }
    // SAFETY: the harness returns a pointer to its thread-local, NUL-terminated message.
    let msg = unsafe { CStr::from_ptr(ffi::delone_cgal_last_error()) };
    Err(CgalError(msg.to_string_lossy().into_owned()))
}

/// Copies a malloc'ed array of `len · K` u32 into a Vec of `[u32; K]` and frees it.
fn take<const K: usize>(ptr: *mut u32, len: usize) -> Vec<[u32; K]> {
    if ptr.is_null() || len == 0 {
        return Vec::new();
    }
    // SAFETY: the harness allocated `len · K` u32 at `ptr` and hands over ownership.
    let flat = unsafe { std::slice::from_raw_parts(ptr, len * K) };
    let out = flat
        .chunks_exact(K)
        .map(|c| {
            let mut a = [0u32; K];
            a.copy_from_slice(c);
            a
        })
        .collect();
    // SAFETY: allocated by the harness with malloc, freed once.
    unsafe { ffi::delone_cgal_free(ptr.cast()) };
    out
}

/// Flat `x0, y0, x1, y1, …`.
pub fn flatten2(points: &[Point2]) -> Vec<f64> {
    points.iter().flat_map(|p| [p.x, p.y]).collect()
}

/// Flat `x0, y0, z0, x1, …`.
pub fn flatten3(points: &[Point3]) -> Vec<f64> {
    points.iter().flat_map(|p| [p.x, p.y, p.z]).collect()
}

/// How CGAL builds a 2D Delaunay triangulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dt2Mode {
    /// Range insertion of (point, index) pairs: CGAL spatially sorts them first.
    Range,
    /// One-by-one insertion in a random order (the seed) into a `Triangulation_hierarchy_2`.
    HierarchyOneByOne { seed: u64 },
}

impl Dt2Mode {
    fn raw(self) -> (c_int, u64) {
        match self {
            Dt2Mode::Range => (0, 0),
            Dt2Mode::HierarchyOneByOne { seed } => (1, seed),
        }
    }
}

fn check_len(n: usize) -> Result<(), CgalError> {
    if n > u32::MAX as usize {
        return Err(CgalError(format!("{n} points: more than 2^32")));
    }
    Ok(())
}

/// CGAL's 2D Delaunay triangulation of `points`: the finite triangles as input-index triples,
/// counter-clockwise. Of duplicate points only one index appears (compare on distinct points).
pub fn dt2(points: &[Point2], mode: Dt2Mode) -> Result<Vec<[u32; 3]>, CgalError> {
    dt2_flat(&flatten2(points), mode)
}

/// [`dt2`] on a flat coordinate array (length `2n`).
pub fn dt2_flat(xy: &[f64], mode: Dt2Mode) -> Result<Vec<[u32; 3]>, CgalError> {
    let n = xy.len() / 2;
    check_len(n)?;
    let (m, seed) = mode.raw();
    let mut ptr = std::ptr::null_mut();
    let mut len = 0usize;
    // SAFETY: `xy` holds 2n doubles; the out-pointers are valid for writes.
    status(unsafe { ffi::delone_cgal_dt2(xy.as_ptr(), n, m, seed, &mut ptr, &mut len) })?;
    Ok(take::<3>(ptr, len))
}

/// Builds CGAL's 2D triangulation of a flat array and returns only its number of finite faces
/// (for timing without the output copy).
pub fn dt2_count_flat(xy: &[f64], mode: Dt2Mode) -> Result<usize, CgalError> {
    let n = xy.len() / 2;
    check_len(n)?;
    let (m, seed) = mode.raw();
    let mut count = 0usize;
    // SAFETY: `xy` holds 2n doubles; `count` is valid for writes.
    status(unsafe { ffi::delone_cgal_dt2_count(xy.as_ptr(), n, m, seed, &mut count) })?;
    Ok(count)
}

/// CGAL's 3D Delaunay triangulation: the finite tetrahedra as input-index quadruples,
/// positively oriented in CGAL's convention (so `orient3d` of each is `Negative`, see the module
/// doc). Empty if the points do not span space.
pub fn dt3(points: &[Point3]) -> Result<Vec<[u32; 4]>, CgalError> {
    dt3_flat(&flatten3(points))
}

/// [`dt3`] on a flat coordinate array (length `3n`).
pub fn dt3_flat(xyz: &[f64]) -> Result<Vec<[u32; 4]>, CgalError> {
    let n = xyz.len() / 3;
    check_len(n)?;
    let mut ptr = std::ptr::null_mut();
    let mut len = 0usize;
    // SAFETY: `xyz` holds 3n doubles; the out-pointers are valid for writes.
    status(unsafe { ffi::delone_cgal_dt3(xyz.as_ptr(), n, &mut ptr, &mut len) })?;
    Ok(take::<4>(ptr, len))
}

/// Builds CGAL's 3D triangulation and returns its number of finite cells (for timing).
pub fn dt3_count_flat(xyz: &[f64]) -> Result<usize, CgalError> {
    let n = xyz.len() / 3;
    check_len(n)?;
    let mut count = 0usize;
    // SAFETY: `xyz` holds 3n doubles; `count` is valid for writes.
    status(unsafe { ffi::delone_cgal_dt3_count(xyz.as_ptr(), n, &mut count) })?;
    Ok(count)
}

fn sign(v: i8) -> Sign {
    match v.signum() {
        -1 => Sign::Negative,
        0 => Sign::Zero,
        _ => Sign::Positive,
    }
}

type RawBatch = unsafe extern "C" fn(*const f64, usize, *mut i8) -> c_int;

fn batch(f: RawBatch, flat: &[f64], per_case: usize) -> Result<Vec<Sign>, CgalError> {
    let n = flat.len() / per_case;
    let mut out = vec![0i8; n];
    // SAFETY: `flat` holds n·per_case doubles, `out` n bytes.
    status(unsafe { f(flat.as_ptr(), n, out.as_mut_ptr()) })?;
    Ok(out.into_iter().map(sign).collect())
}

/// CGAL `orientation(p, q, r)` per case (same sign as `orient2d`).
pub fn orientation_2(cases: &[[Point2; 3]]) -> Result<Vec<Sign>, CgalError> {
    let flat: Vec<f64> = cases.iter().flat_map(|c| flatten2(c)).collect();
    batch(ffi::delone_cgal_orientation_2, &flat, 6)
}

/// CGAL `side_of_oriented_circle(p, q, r, t)` per case (same sign as `incircle`).
pub fn side_of_oriented_circle(cases: &[[Point2; 4]]) -> Result<Vec<Sign>, CgalError> {
    let flat: Vec<f64> = cases.iter().flat_map(|c| flatten2(c)).collect();
    batch(ffi::delone_cgal_side_of_oriented_circle, &flat, 8)
}

/// CGAL `orientation(p, q, r, s)` per case (the opposite sign of `orient3d`).
pub fn orientation_3(cases: &[[Point3; 4]]) -> Result<Vec<Sign>, CgalError> {
    let flat: Vec<f64> = cases.iter().flat_map(|c| flatten3(c)).collect();
    batch(ffi::delone_cgal_orientation_3, &flat, 12)
}

/// CGAL `side_of_oriented_sphere(p, q, r, s, t)` per case (the opposite sign of `insphere`).
pub fn side_of_oriented_sphere(cases: &[[Point3; 5]]) -> Result<Vec<Sign>, CgalError> {
    let flat: Vec<f64> = cases.iter().flat_map(|c| flatten3(c)).collect();
    batch(ffi::delone_cgal_side_of_oriented_sphere, &flat, 15)
}

/// What CGAL says about a triangle soup. `None` where the property is not defined for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshProperties {
    /// `is_polygon_soup_a_polygon_mesh`: every edge has at most two faces, traversed in
    /// opposite directions, and every vertex is manifold (no degenerate triangle).
    pub is_polygon_mesh: bool,
    /// `orient_polygon_soup` succeeds on a copy without duplicating vertices: an orientable
    /// 2-manifold, possibly with boundary, possibly inconsistently oriented as given.
    pub orientable_manifold: bool,
    /// `is_closed` of the (re-oriented) mesh: no boundary edge. Defined when orientable.
    pub closed: Option<bool>,
    /// `is_outward_oriented`, defined for a closed polygon mesh as given.
    pub outward: Option<bool>,
    /// `does_self_intersect` of the (re-oriented) mesh. Defined when orientable.
    pub self_intersects: Option<bool>,
    /// `volume` (signed: negative if inward), defined for a closed polygon mesh as given.
    pub volume: Option<f64>,
}

/// Runs CGAL's PMP checks on `mesh`. Out-of-range vertex indices are an error.
pub fn mesh_properties(mesh: &TriMesh) -> Result<MeshProperties, CgalError> {
    let xyz = flatten3(&mesh.vertices);
    let tris: Vec<u32> = mesh.triangles.iter().flatten().copied().collect();
    let mut flags = [-1i8; 5];
    let mut volume = f64::NAN;
    // SAFETY: array lengths as passed; flags has 5 entries.
    status(unsafe {
        ffi::delone_cgal_mesh_properties(
            xyz.as_ptr(),
            mesh.vertices.len(),
            tris.as_ptr(),
            mesh.triangles.len(),
            flags.as_mut_ptr(),
            &mut volume,
        )
    })?;
    let opt = |f: i8| (f >= 0).then_some(f == 1);
    Ok(MeshProperties {
        is_polygon_mesh: flags[0] == 1,
        orientable_manifold: flags[1] == 1,
        closed: opt(flags[2]),
        outward: opt(flags[3]),
        self_intersects: opt(flags[4]),
        volume: (!volume.is_nan()).then_some(volume),
    })
}

/// CGAL's approximate symmetric Hausdorff distance between two polygon meshes, sampling
/// `samples` random points (seeded) on the faces of each, besides vertices and edges.
pub fn hausdorff(a: &TriMesh, b: &TriMesh, samples: usize, seed: u32) -> Result<f64, CgalError> {
    let (xa, xb) = (flatten3(&a.vertices), flatten3(&b.vertices));
    let ta: Vec<u32> = a.triangles.iter().flatten().copied().collect();
    let tb: Vec<u32> = b.triangles.iter().flatten().copied().collect();
    let mut out = f64::NAN;
    // SAFETY: array lengths as passed; `out` valid for writes.
    status(unsafe {
        ffi::delone_cgal_hausdorff(
            xa.as_ptr(),
            a.vertices.len(),
            ta.as_ptr(),
            a.triangles.len(),
            xb.as_ptr(),
            b.vertices.len(),
            tb.as_ptr(),
            b.triangles.len(),
            samples,
            seed,
            &mut out,
        )
    })?;
    Ok(out)
}
