//! The exact triangle–triangle test against an independent oracle: the separating axis theorem
//! (SAT) in exact integer arithmetic, on small integer coordinates (where coplanar, collinear,
//! touching and overlapping configurations are frequent).
//!
//! Two closed triangles are disjoint iff some axis strictly separates their projections; the
//! candidate axes (normals of the facets of their Minkowski difference) are the two normals,
//! the nine edge × edge cross products and the six in-plane edge normals `n × e`.

use delone::mesh::tritri::{faces_intersect, is_degenerate, triangles_meet};
use delone::predicates::Point3;
use proptest::prelude::*;

type V = [i64; 3];

fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(u: V, v: V) -> V {
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}
fn dot(u: V, v: V) -> i64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

fn sat_meet(t: [V; 3], u: [V; 3]) -> bool {
    let et = [sub(t[1], t[0]), sub(t[2], t[1]), sub(t[0], t[2])];
    let eu = [sub(u[1], u[0]), sub(u[2], u[1]), sub(u[0], u[2])];
    let nt = cross(et[0], sub(t[2], t[0]));
    let nu = cross(eu[0], sub(u[2], u[0]));
    let mut axes = vec![nt, nu];
    for a in et {
        for b in eu {
            axes.push(cross(a, b));
        }
        axes.push(cross(nt, a));
        axes.push(cross(nu, a));
    }
    for b in eu {
        axes.push(cross(nu, b));
        axes.push(cross(nt, b));
    }
    for ax in axes {
        if ax == [0, 0, 0] {
            continue;
        }
        let pt = t.map(|p| dot(ax, p));
        let pu = u.map(|p| dot(ax, p));
        let (tmin, tmax) = (*pt.iter().min().unwrap(), *pt.iter().max().unwrap());
        let (umin, umax) = (*pu.iter().min().unwrap(), *pu.iter().max().unwrap());
        if tmax < umin || umax < tmin {
            return false;
        }
    }
    true
}

fn pt(v: V) -> Point3 {
    Point3::new(v[0] as f64, v[1] as f64, v[2] as f64)
}

fn tri() -> impl Strategy<Value = [V; 3]> {
    prop::array::uniform3(prop::array::uniform3(-3i64..=3))
}

/// A triangle in the plane z = 0 or x = y (to force coplanar pairs often).
fn planar_tri() -> impl Strategy<Value = [V; 3]> {
    (
        prop::bool::ANY,
        prop::array::uniform3((-3i64..=3, -3i64..=3)),
    )
        .prop_map(|(xy, t)| t.map(|(a, b)| if xy { [a, b, 0] } else { [a, a, b] }))
}

fn nondegenerate(t: &[V; 3]) -> bool {
    !is_degenerate(pt(t[0]), pt(t[1]), pt(t[2]))
}

proptest! {
    // Degenerate (collinear) integer triangles are rejected by `prop_assume!`: on the 7 × 7
    // grid of `planar_tri` a triangle is degenerate with probability 0.102, a pair 0.194:
    // ≈ 965 rejections expected for 4,000 accepted cases, against proptest's default limit of
    // 1,024 — the coplanar test failed at random with "too many global rejects" (a clean-clone
    // suite run of session 3). The limit is raised well above that.
    #![proptest_config(ProptestConfig {
        cases: 4000,
        max_global_rejects: 40_000,
        ..ProptestConfig::default()
    })]

    #[test]
    fn agrees_with_sat(t in tri(), u in tri()) {
        prop_assume!(nondegenerate(&t) && nondegenerate(&u));
        let got = triangles_meet(t.map(pt), u.map(pt));
        prop_assert_eq!(got, sat_meet(t, u), "t = {:?}, u = {:?}", t, u);
        prop_assert_eq!(got, triangles_meet(u.map(pt), t.map(pt)));
    }

    #[test]
    fn agrees_with_sat_on_coplanar_pairs(t in planar_tri(), u in planar_tri()) {
        prop_assume!(nondegenerate(&t) && nondegenerate(&u));
        prop_assert_eq!(
            triangles_meet(t.map(pt), u.map(pt)),
            sat_meet(t, u),
            "t = {:?}, u = {:?}", t, u
        );
    }

    /// With no shared index, `faces_intersect` is the plain closed test.
    #[test]
    fn faces_without_shared_indices_use_the_closed_test(t in tri(), u in tri()) {
        prop_assume!(nondegenerate(&t) && nondegenerate(&u));
        prop_assert_eq!(
            faces_intersect([0, 1, 2], t.map(pt), [3, 4, 5], u.map(pt)),
            sat_meet(t, u)
        );
    }

    /// Sharing vertex v (faces v b c and v e f): they meet beyond v iff the far edge [b, c]
    /// meets v e f or [e, f] meets v b c (see `tritri`'s module doc); the oracle decides those
    /// segment–triangle meetings by SAT, the segment as a degenerate triangle (b, c, c).
    #[test]
    fn one_shared_vertex(v in tri().prop_map(|t| t[0]), t in tri(), u in tri()) {
        let tt = [v, t[1], t[2]];
        let uu = [v, u[1], u[2]];
        prop_assume!(nondegenerate(&tt) && nondegenerate(&uu));
        let far_t = [tt[1], tt[2], tt[2]];
        let far_u = [uu[1], uu[2], uu[2]];
        let want = sat_meet(far_t, uu) || sat_meet(far_u, tt);
        prop_assert_eq!(
            faces_intersect([0, 1, 2], tt.map(pt), [0, 3, 4], uu.map(pt)),
            want,
            "t = {:?}, u = {:?}", tt, uu
        );
    }
}
