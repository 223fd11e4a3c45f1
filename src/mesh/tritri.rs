//! Exact triangle–triangle (tri–tri) intersection tests for the self-intersection check.
//!
//! All decisions are signs of [`orient3d`] and [`orient2d`] on input coordinates; nothing is
//! constructed. Triangles are closed (touching counts). The tests assume *non-degenerate*
//! triangles (not collinear, see [`is_degenerate`]); the checker reports degenerate faces as
//! zero-area faces and leaves them out of the pair tests.
//!
//! The method (a Möller-style edge–face decomposition, exact):
//! * two non-coplanar closed triangles meet iff an edge of one meets the other: their
//!   intersection is a segment of the line common to both planes whose endpoints lie on the
//!   boundary of one of them;
//! * a segment meets a triangle when it reaches the triangle's plane and the line through it
//!   passes the three edges on the same side (Plücker signs `orient3d(p, q, a, b)` …, zeros
//!   allowed: a touch);
//! * coplanar cases are projected onto the coordinate plane in which the triangle is not
//!   degenerate (an affine bijection of the common plane, so all 2D signs are faithful) and
//!   decided by `orient2d`.
//!
//! Faces sharing mesh vertices (by index) meet at least in the shared element; what is
//! reported is a meeting *beyond* it ([`faces_intersect`]):
//! * one shared vertex `v` (faces `v b c` and `v e f`): the intersection is convex and
//!   contains `v`, and is larger than `{v}` iff `[b, c]` meets `v e f` or `[e, f]` meets `v b c`
//!   (its boundary away from `v` lies on one of those far edges);
//! * a shared edge `u v` (third vertices `c`, `f`): non-coplanar faces meet exactly in `[u, v]`;
//!   coplanar ones overlap iff `c` and `f` lie on the same side of the line `u v`.

use crate::predicates::{
    PlaneFilter, Point2, Point3, Sign, on_segment, orient2d, orient3d, segment_intersection,
};

/// Projection onto a coordinate plane: drop axis 0 (x), 1 (y) or 2 (z).
#[inline]
fn proj(p: Point3, drop: usize) -> Point2 {
    match drop {
        0 => Point2::new(p.y, p.z),
        1 => Point2::new(p.z, p.x),
        _ => Point2::new(p.x, p.y),
    }
}

/// A coordinate axis along which the projection of `(a, b, c)` is not degenerate, or `None`
/// when the three points are collinear (then all three projections are; the three `orient2d`
/// values are exactly the components of the normal `(b − a) × (c − a)`).
pub fn nondegenerate_axis(a: Point3, b: Point3, c: Point3) -> Option<usize> {
    [2, 0, 1]
        .into_iter()
        .find(|&k| orient2d(proj(a, k), proj(b, k), proj(c, k)) != Sign::Zero)
}

/// Whether `a, b, c` are collinear (including coincident points): the triangle has zero area.
/// Exact.
pub fn is_degenerate(a: Point3, b: Point3, c: Point3) -> bool {
    nondegenerate_axis(a, b, c).is_none()
}

/// `p` in the closed 2D triangle `(a, b, c)` of orientation `s ≠ 0`.
fn point_in_tri2(p: Point2, t: [Point2; 3], s: Sign) -> bool {
    let r = s.reversed();
    orient2d(t[0], t[1], p) != r && orient2d(t[1], t[2], p) != r && orient2d(t[2], t[0], p) != r
}

/// Closed 2D triangles `t` (orientation `s`) and `u` (orientation `r`), both non-degenerate,
/// meet: an edge of `t` meets `u`, or `u` lies inside `t`.
fn tri_tri2(t: [Point2; 3], s: Sign, u: [Point2; 3], r: Sign) -> bool {
    (0..3).any(|i| seg_tri2(t[i], t[(i + 1) % 3], u, r)) || point_in_tri2(u[0], t, s)
}

/// Closed segment `[p, q]` meets the closed 2D triangle `t` (orientation `s ≠ 0`).
fn seg_tri2(p: Point2, q: Point2, t: [Point2; 3], s: Sign) -> bool {
    point_in_tri2(p, t, s)
        || point_in_tri2(q, t, s)
        || (0..3).any(|i| {
            segment_intersection(p, q, t[i], t[(i + 1) % 3])
                != crate::predicates::SegmentIntersection::Disjoint
        })
}

/// Closed segment `[p, q]` (p ≠ q) meets the closed non-degenerate triangle `t`. Exact.
pub fn segment_meets_triangle(p: Point3, q: Point3, t: [Point3; 3]) -> bool {
    let [a, b, c] = t;
    segment_meets_triangle_signed(p, q, orient3d(a, b, c, p), orient3d(a, b, c, q), t)
}

/// [`segment_meets_triangle`] with the sides `sp`, `sq` of `p` and `q` against the plane of
/// `t` (`orient3d(t[0], t[1], t[2], ·)`) already known.
fn segment_meets_triangle_signed(p: Point3, q: Point3, sp: Sign, sq: Sign, t: [Point3; 3]) -> bool {
    let [a, b, c] = t;
    if sp != Sign::Zero && sp == sq {
        return false;
    }
    if sp == Sign::Zero && sq == Sign::Zero {
        let Some(k) = nondegenerate_axis(a, b, c) else {
            return false;
        };
        let t2 = [proj(a, k), proj(b, k), proj(c, k)];
        let s = orient2d(t2[0], t2[1], t2[2]);
        return seg_tri2(proj(p, k), proj(q, k), t2, s);
    }
    // The segment reaches the plane at one point; the line through it passes the closed
    // triangle iff the three Plücker signs are not strictly mixed.
    let o = [
        orient3d(p, q, a, b),
        orient3d(p, q, b, c),
        orient3d(p, q, c, a),
    ];
    !(o.contains(&Sign::Positive) && o.contains(&Sign::Negative))
}

/// The part of a closed triangle lying in the plane `x_axis = c`, when the triangle lies on
/// one side of that plane: the vertices on it (their convex hull), projected along `axis`.
fn piece_on_plane(t: &[Point3; 3], axis: usize, c: f64) -> ([Point2; 3], usize) {
    let mut out = [Point2::new(0.0, 0.0); 3];
    let mut n = 0;
    for p in t {
        if coord(*p, axis) == c {
            out[n] = proj(*p, axis);
            n += 1;
        }
    }
    (out, n)
}

#[inline]
fn coord(p: Point3, axis: usize) -> f64 {
    match axis {
        0 => p.x,
        1 => p.y,
        _ => p.z,
    }
}

/// Whether two convex pieces of one plane (a point, a segment or a triangle each, as their
/// vertices) meet; `None` for a flat triangle piece (left to the general test).
fn pieces_meet(a: &[Point2], b: &[Point2]) -> Option<bool> {
    let tri = |t: &[Point2]| -> Option<([Point2; 3], Sign)> {
        let t = [t[0], t[1], t[2]];
        let s = orient2d(t[0], t[1], t[2]);
        (s != Sign::Zero).then_some((t, s))
    };
    Some(match (a.len(), b.len()) {
        (1, 1) => a[0] == b[0],
        (1, 2) => on_segment(b[0], b[1], a[0]),
        (2, 1) => on_segment(a[0], a[1], b[0]),
        (1, 3) => {
            let (t, s) = tri(b)?;
            point_in_tri2(a[0], t, s)
        }
        (3, 1) => {
            let (t, s) = tri(a)?;
            point_in_tri2(b[0], t, s)
        }
        (2, 2) => {
            segment_intersection(a[0], a[1], b[0], b[1])
                != crate::predicates::SegmentIntersection::Disjoint
        }
        (2, 3) => {
            let (t, s) = tri(b)?;
            seg_tri2(a[0], a[1], t, s)
        }
        (3, 2) => {
            let (t, s) = tri(a)?;
            seg_tri2(b[0], b[1], t, s)
        }
        (3, 3) => {
            let (t, s) = tri(a)?;
            let (u, r) = tri(b)?;
            tri_tri2(t, s, u, r)
        }
        _ => return None,
    })
}

/// Triangles whose bounding boxes only touch, on a plane `x_axis = c` with one triangle on
/// each side: they can meet only in that plane, where each is the convex hull of its vertices
/// on it. Decided by coordinate comparisons and `orient2d` in the plane; `None` when the boxes
/// do not merely touch on some axis (or a piece is flat), for the general test.
fn touching_meet(t: &[Point3; 3], u: &[Point3; 3]) -> Option<bool> {
    for axis in 0..3 {
        let (t_lo, t_hi) = min_max(t, axis);
        let (u_lo, u_hi) = min_max(u, axis);
        if t_hi < u_lo || u_hi < t_lo {
            return Some(false);
        }
        let c = if t_hi == u_lo {
            t_hi
        } else if u_hi == t_lo {
            u_hi
        } else {
            continue;
        };
        let (a, na) = piece_on_plane(t, axis, c);
        let (b, nb) = piece_on_plane(u, axis, c);
        return pieces_meet(&a[..na], &b[..nb]);
    }
    None
}

fn min_max(t: &[Point3; 3], axis: usize) -> (f64, f64) {
    let v = t.map(|p| coord(p, axis));
    (v[0].min(v[1]).min(v[2]), v[0].max(v[1]).max(v[2]))
}

/// Closed non-degenerate triangles `t` and `u` share at least one point. Exact.
pub fn triangles_meet(t: [Point3; 3], u: [Point3; 3]) -> bool {
    if let Some(m) = touching_meet(&t, &u) {
        return m;
    }
    triangles_meet_general(t, u)
}

/// [`triangles_meet`] without the touching-boxes shortcut.
fn triangles_meet_general(t: [Point3; 3], u: [Point3; 3]) -> bool {
    let su = u.map(|p| orient3d(t[0], t[1], t[2], p));
    if su[0] != Sign::Zero && su[0] == su[1] && su[1] == su[2] {
        return false;
    }
    let st = t.map(|p| orient3d(u[0], u[1], u[2], p));
    if st[0] != Sign::Zero && st[0] == st[1] && st[1] == st[2] {
        return false;
    }
    if su.iter().all(|s| s.is_zero()) {
        let Some(k) = nondegenerate_axis(t[0], t[1], t[2]) else {
            return false;
        };
        let t2 = t.map(|p| proj(p, k));
        let u2 = u.map(|p| proj(p, k));
        let s = orient2d(t2[0], t2[1], t2[2]);
        let r = orient2d(u2[0], u2[1], u2[2]);
        return tri_tri2(t2, s, u2, r);
    }
    // The sides already known are reused: an edge of `t` against the plane of `u` is `st`.
    (0..3).any(|i| {
        let j = (i + 1) % 3;
        segment_meets_triangle_signed(t[i], t[j], st[i], st[j], u)
    }) || (0..3).any(|i| {
        let j = (i + 1) % 3;
        segment_meets_triangle_signed(u[i], u[j], su[i], su[j], t)
    })
}

/// The slots `(i, j)` with `ti[i] == ui[j]` when the faces share at most one vertex by index
/// (`Some(None)`: none), `None` when they share two or more.
fn at_most_one_shared(ti: [u32; 3], ui: [u32; 3]) -> Option<Option<(usize, usize)>> {
    let mut shared = None;
    for (i, &a) in ti.iter().enumerate() {
        for (j, &b) in ui.iter().enumerate() {
            if a == b {
                if shared.is_some() {
                    return None;
                }
                shared = Some((i, j));
            }
        }
    }
    Some(shared)
}

/// A quick certificate that two faces of a mesh do **not** meet beyond the element they share
/// by index: `true` only when the certified float filters of the two planes ([`PlaneFilter`],
/// built on `tp` and `up` in that order) prove it — the vertices of one face not shared with
/// the other lie strictly on one side of the other's plane. With no shared vertex that keeps the
/// faces apart; with one shared vertex `v` the far face meets the plane in `{v}` alone. `false`
/// means "not proved" (always so for faces sharing two or more vertices): ask
/// [`faces_intersect`]. Never `true` for a pair [`faces_intersect`] reports.
pub fn faces_apart_by_planes(
    ti: [u32; 3],
    tp: [Point3; 3],
    ft: &PlaneFilter,
    ui: [u32; 3],
    up: [Point3; 3],
    fu: &PlaneFilter,
) -> bool {
    let Some(shared) = at_most_one_shared(ti, ui) else {
        return false;
    };
    match shared {
        None => ft.strictly_one_side(&up) || fu.strictly_one_side(&tp),
        Some((i, j)) => {
            ft.strictly_one_side(&[up[(j + 1) % 3], up[(j + 2) % 3]])
                || fu.strictly_one_side(&[tp[(i + 1) % 3], tp[(i + 2) % 3]])
        }
    }
}

/// A second quick certificate, exact: the faces projected along the coordinate axis `k` on
/// which the first face's projection is not flat (then the projection is one-to-one on its
/// plane) are kept apart by the line of an edge of either projection — the other face's
/// vertices not shared with it lie strictly outside. Projections apart means faces apart; with
/// a shared vertex `v` on that edge, the projections meet in `v` alone, hence so do the faces.
/// `k` is a hint (the float normal's largest component, say); any axis is correct. `false`
/// means "not proved" (always so for two or more shared vertices).
pub fn faces_apart_in_projection(
    ti: [u32; 3],
    tp: [Point3; 3],
    ui: [u32; 3],
    up: [Point3; 3],
    k: usize,
) -> bool {
    let Some(shared) = at_most_one_shared(ti, ui) else {
        return false;
    };
    let t = tp.map(|p| proj(p, k));
    let u = up.map(|p| proj(p, k));
    let st = orient2d(t[0], t[1], t[2]);
    if st == Sign::Zero {
        return false;
    }
    let su = orient2d(u[0], u[1], u[2]);
    // An edge (i, i+1) of `x` (orientation `s`) separates `y` when every vertex of `y` except
    // the shared one lies strictly on its outer side; the shared vertex must be on the edge.
    let separates =
        |x: &[Point2; 3], s: Sign, xs: Option<usize>, y: &[Point2; 3], ys: Option<usize>| {
            (0..3).any(|i| {
                let j = (i + 1) % 3;
                if xs.is_some_and(|v| v != i && v != j) {
                    return false;
                }
                (0..3)
                    .filter(|&m| Some(m) != ys)
                    .all(|m| orient2d(x[i], x[j], y[m]) == s.reversed())
            })
        };
    let (sa, sb) = (shared.map(|p| p.0), shared.map(|p| p.1));
    separates(&t, st, sa, &u, sb) || (su != Sign::Zero && separates(&u, su, sb, &t, sa))
}

/// Whether two non-degenerate faces of a mesh, given by vertex indices and points, meet beyond
/// the element (vertex or edge) they share by index. Faces with the same three indices are
/// duplicates and are not decided here (returns `false`; the checker reports them).
pub fn faces_intersect(ti: [u32; 3], tp: [Point3; 3], ui: [u32; 3], up: [Point3; 3]) -> bool {
    let mut shared = [(0usize, 0usize); 3];
    let mut n = 0;
    for (i, &a) in ti.iter().enumerate() {
        for (j, &b) in ui.iter().enumerate() {
            if a == b && n < 3 {
                shared[n] = (i, j);
                n += 1;
            }
        }
    }
    match n {
        0 => triangles_meet(tp, up),
        1 => {
            let (i, j) = shared[0];
            let (b, c) = (tp[(i + 1) % 3], tp[(i + 2) % 3]);
            let (e, f) = (up[(j + 1) % 3], up[(j + 2) % 3]);
            segment_meets_triangle(b, c, up) || segment_meets_triangle(e, f, tp)
        }
        2 => {
            let (i0, j0) = shared[0];
            let (i1, _) = shared[1];
            let u = tp[i0];
            let v = tp[i1];
            let c = tp[3 - i0 - i1];
            let j1 = shared[1].1;
            let f = up[3 - j0 - j1];
            if orient3d(u, v, c, f) != Sign::Zero {
                return false;
            }
            let Some(k) = nondegenerate_axis(tp[0], tp[1], tp[2]) else {
                return false;
            };
            let (u2, v2) = (proj(u, k), proj(v, k));
            let sc = orient2d(u2, v2, proj(c, k));
            let sf = orient2d(u2, v2, proj(f, k));
            sc == sf
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64, z: f64) -> Point3 {
        Point3::new(x, y, z)
    }

    #[test]
    fn crossing_and_separate() {
        let t = [p(0., 0., 0.), p(2., 0., 0.), p(0., 2., 0.)];
        let u = [p(0.5, 0.5, -1.), p(0.5, 0.5, 1.), p(3., 3., 0.5)];
        assert!(triangles_meet(t, u));
        let w = [p(0.5, 0.5, 0.1), p(0.5, 0.6, 1.), p(3., 3., 0.5)];
        assert!(!triangles_meet(t, w));
    }

    #[test]
    fn touching_at_a_vertex_counts() {
        let t = [p(0., 0., 0.), p(2., 0., 0.), p(0., 2., 0.)];
        // u's vertex lies exactly on t's edge.
        let u = [p(1., 0., 0.), p(1., -1., 1.), p(1., -1., -1.)];
        assert!(triangles_meet(t, u));
        let u2 = [p(1., -1e-300, 0.), p(1., -1., 1.), p(1., -1., -1.)];
        assert!(!triangles_meet(t, u2));
    }

    #[test]
    fn coplanar_overlap_and_containment() {
        let t = [p(0., 0., 0.), p(4., 0., 0.), p(0., 4., 0.)];
        let inner = [p(1., 1., 0.), p(1.5, 1., 0.), p(1., 1.5, 0.)];
        assert!(triangles_meet(t, inner));
        assert!(triangles_meet(inner, t));
        let apart = [p(3., 3., 0.), p(4., 3., 0.), p(3., 4., 0.)];
        assert!(!triangles_meet(t, apart));
    }

    #[test]
    fn shared_edge_fold_versus_flat() {
        let tp = [p(0., 0., 0.), p(1., 0., 0.), p(0., 1., 0.)];
        // Flat neighbour on the other side: fine.
        let up = [p(1., 0., 0.), p(0., 0., 0.), p(0., -1., 0.)];
        assert!(!faces_intersect([0, 1, 2], tp, [1, 0, 3], up));
        // Folded onto the same side: overlap.
        let fold = [p(1., 0., 0.), p(0., 0., 0.), p(0.2, 0.5, 0.)];
        assert!(faces_intersect([0, 1, 2], tp, [1, 0, 3], fold));
        // Bent out of the plane: fine.
        let bent = [p(1., 0., 0.), p(0., 0., 0.), p(0.2, 0.5, 1.)];
        assert!(!faces_intersect([0, 1, 2], tp, [1, 0, 3], bent));
    }

    #[test]
    fn shared_vertex_beyond() {
        let tp = [p(0., 0., 0.), p(1., 0., 0.), p(0., 1., 0.)];
        // Fan neighbour sharing only vertex 0, not overlapping.
        let up = [p(0., 0., 0.), p(-1., 0., 0.), p(0., -1., 0.)];
        assert!(!faces_intersect([0, 1, 2], tp, [0, 3, 4], up));
        // Piercing through t away from v.
        let pierce = [p(0., 0., 0.), p(0.3, 0.3, 1.), p(0.3, 0.3, -1.)];
        assert!(faces_intersect([0, 1, 2], tp, [0, 3, 4], pierce));
        // Non-coplanar, touching only at v.
        let tent = [p(0., 0., 0.), p(-1., 0., 1.), p(0., -1., 1.)];
        assert!(!faces_intersect([0, 1, 2], tp, [0, 3, 4], tent));
    }

    /// The touching-boxes shortcut against the general test, on random small-integer
    /// triangles on the two sides of a coordinate plane with vertices on it (and a few not
    /// touching it at all).
    #[test]
    fn touching_shortcut_agrees_with_the_general_test() {
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = |m: u64| (crate::mesh::xorshift64(&mut s) % m) as f64;
        let (mut met, mut apart, mut shortcut) = (0, 0, 0);
        for case in 0..40_000 {
            let axis = case % 3;
            let side = |sign: f64, rnd: &mut dyn FnMut(u64) -> f64| -> [Point3; 3] {
                [0, 1, 2].map(|_| {
                    let h = if rnd(3) < 1.0 { 0.0 } else { sign * rnd(3) };
                    let (a, b) = (rnd(5) - 2.0, rnd(5) - 2.0);
                    match axis {
                        0 => p(h, a, b),
                        1 => p(a, h, b),
                        _ => p(a, b, h),
                    }
                })
            };
            let t = side(-1.0, &mut rnd);
            let u = side(1.0, &mut rnd);
            if is_degenerate(t[0], t[1], t[2]) || is_degenerate(u[0], u[1], u[2]) {
                continue;
            }
            let general = triangles_meet_general(t, u);
            if touching_meet(&t, &u).is_some() {
                shortcut += 1;
            }
            assert_eq!(triangles_meet(t, u), general, "{t:?} {u:?}");
            assert_eq!(triangles_meet(u, t), general, "{u:?} {t:?}");
            if general {
                met += 1;
            } else {
                apart += 1;
            }
        }
        assert!(
            met > 1000 && apart > 1000 && shortcut > 10_000,
            "{met} {apart} {shortcut}"
        );
    }

    /// The plane and projection certificates never clear a pair the exact test reports, on pairs built to be
    /// close: small integer coordinates (many coplanar and touching configurations) and shared
    /// vertices or edges by index.
    #[test]
    fn plane_certificate_never_clears_a_meeting_pair() {
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = |m: u64| (crate::mesh::xorshift64(&mut s) % m) as f64;
        let (mut cleared, mut met, mut projected) = (0, 0, 0);
        for case in 0..60_000 {
            let mut pt = || p(rnd(4) - 1.5, rnd(4) - 1.5, rnd(3) - 1.0);
            let t = [pt(), pt(), pt()];
            let mut u = [pt(), pt(), pt()];
            let ti = [0, 1, 2];
            // 0, 1 or 2 shared vertices (by index and position).
            let share = case % 3;
            let mut ui = [3, 4, 5];
            u[..share].copy_from_slice(&t[..share]);
            ui[..share].copy_from_slice(&ti[..share]);
            // The shared vertices in any slots of `u`.
            u.rotate_left((case / 3) % 3);
            ui.rotate_left((case / 3) % 3);
            if is_degenerate(t[0], t[1], t[2]) || is_degenerate(u[0], u[1], u[2]) {
                continue;
            }
            let (ft, fu) = (
                PlaneFilter::new(t[0], t[1], t[2]),
                PlaneFilter::new(u[0], u[1], u[2]),
            );
            let exact = faces_intersect(ti, t, ui, u);
            let apart = faces_apart_by_planes(ti, t, &ft, ui, u, &fu);
            assert!(!(apart && exact), "{t:?} {u:?} share {share}");
            assert_eq!(apart, faces_apart_by_planes(ui, u, &fu, ti, t, &ft));
            for k in 0..3 {
                let apart2 = faces_apart_in_projection(ti, t, ui, u, k);
                assert!(!(apart2 && exact), "{t:?} {u:?} share {share} axis {k}");
                projected += usize::from(apart2 && !apart);
            }
            cleared += usize::from(apart);
            met += usize::from(exact);
        }
        assert!(
            cleared > 5000 && met > 5000 && projected > 1000,
            "{cleared} {met} {projected}"
        );
    }

    #[test]
    fn degenerate_detection() {
        assert!(is_degenerate(p(0., 0., 0.), p(1., 1., 1.), p(2., 2., 2.)));
        assert!(is_degenerate(p(0., 0., 0.), p(0., 0., 0.), p(2., 2., 2.)));
        assert!(!is_degenerate(
            p(0., 0., 0.),
            p(1., 1., 1.),
            p(2., 2., 2.0000000000000004)
        ));
    }
}
