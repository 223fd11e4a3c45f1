//! PSM end to end on analytic shapes sliced exactly (issue 6, "Tests"): each result passes the
//! mesh check, has the shape's shells and genus, keeps every input contour vertex, and its
//! edges on each input plane are the refined contours plus edges inside the material.

#[path = "support/slicer.rs"]
mod slicer;
mod support;

use delone::contour::ContourStack;
use delone::psm::{Reconstruction, reconstruct};
use support::common::*;

fn run(stack: &ContourStack) -> Reconstruction {
    let r = reconstruct(stack, None).unwrap_or_else(|e| panic!("reconstruction failed: {e}"));
    check_cross_sections(stack, &r);
    assert_lifted(&r);
    // The result is the 2DSS's, not the fallback without it.
    assert!(
        r.stats.mapping_groups.fallback.is_none(),
        "{:?}",
        r.stats.mapping_groups
    );
    r
}

#[test]
fn sphere() {
    let r = run(&slicer::sphere(1.0, 8, 24));
    assert_genus(&r, &[0]);
}

#[test]
fn torus_lying_flat() {
    let r = run(&slicer::torus_flat(2.0, 1.0, 8, 32));
    assert_genus(&r, &[1]);
    // The handle spans levels (annuli on every level): no slab closes one.
    assert_eq!(r.stats.slab_handles, vec![]);
}

#[test]
fn torus_standing_branches_one_two_one() {
    let zl: Vec<f64> = (0..12).map(|k| -2.75 + 0.5 * k as f64).collect();
    let r = run(&slicer::torus_standing(2.0, 1.0, &zl, 20));
    assert_genus(&r, &[1]);
    // The handle spans levels (a 1 → 2 → 1 branching): no slab closes one.
    assert_eq!(r.stats.slab_handles, vec![]);
}

#[test]
fn two_spheres_merging() {
    let r = run(&slicer::two_spheres(0.7, 12, 24));
    assert_genus(&r, &[0]);
}

#[test]
fn cup() {
    let r = run(&slicer::cup(0.6, 0.5, 10, 24));
    assert_genus(&r, &[0]);
}

/// A hollow sphere holding a solid ball (nesting depth 2 on the middle levels): three shells of
/// genus 0 — the outer wall, the cavity's wall (oriented into the cavity: the library's check
/// tells nested shells apart) and the ball.
#[test]
fn hollow_sphere_holding_a_ball() {
    let r = run(&slicer::hollow_with_ball(1.0, 0.7, 0.4, 12, 24));
    assert_genus(&r, &[0, 0, 0]);
    assert_eq!(r.stats.repairs.forced_places, 0, "{:?}", r.stats.repairs);
}

/// A unit cylinder on three levels (z = 0, 1, 2) with the contours `extra` beside it on the
/// middle level only.
fn cylinder_with_middle(extra: Vec<Vec<delone::predicates::Point2>>) -> ContourStack {
    let mut middle = vec![slicer::circle(0.0, 0.0, 1.0, 16, 0.3)];
    middle.extend(extra);
    ContourStack {
        levels: vec![
            slicer::level(0.0, vec![slicer::circle(0.0, 0.0, 1.0, 16, 0.0)]),
            slicer::level(1.0, middle),
            slicer::level(2.0, vec![slicer::circle(0.0, 0.0, 1.0, 16, 0.1)]),
        ],
    }
}

/// A cylinder of three levels with a small circle beside it on the middle level only: the
/// circle maps to nothing on either side (its tetrahedra are all eliminated), so the assembly
/// closes it apart by a pyramid to a Steiner apex (`island_caps`): two genus-0 shells, the
/// cross-sections reproduced, no forced repair. (Before the caps the circle was lost, or
/// joined to the cylinder by forced fills.) The 2DSS maps the circle to Φ in both slabs. Near
/// the cylinder (1.5–2.5 from its axis) the Delone tetrahedra join the circle to the
/// cylinder's contours: rule 0 of the elimination removes them (session 7; before, the circle
/// at 2–3 was joined by forced fills), and the cap is the cone over the tetrahedra on the
/// circle's triangles alone (the cone over the whole star of its vertices is seen from no
/// apex there; with it alone the run fell back to no 2DSS).
#[test]
fn isolated_contour_beside_a_cylinder_is_capped_apart() {
    for (d, radius) in [(5.0, 0.3), (4.0, 0.5), (2.5, 0.5), (2.0, 0.3), (1.5, 0.3)] {
        let stack = cylinder_with_middle(vec![slicer::circle(d, 0.0, radius, 8, 0.0)]);
        let r = run(&stack);
        assert_genus(&r, &[0, 0]);
        assert_eq!(r.stats.repairs.island_caps, 1, "{:?}", r.stats.repairs);
        assert_eq!(r.stats.repairs.forced_places, 0, "{:?}", r.stats.repairs);
        let m = &r.stats.mapping_groups;
        assert!(m.phi == 2 && m.fallback.is_none(), "{m:?}");
    }
}

/// Two squares on adjacent levels that do not overlap at all: the 2DSS maps each to Φ, rule 0
/// eliminates every tetrahedron (each joins the two squares), and each square is closed by its
/// own pyramid: two shells. Without the 2DSS (`overlap_threshold: None`) the Delone
/// tetrahedra join them into one slanted prism — the rule is what keeps them apart.
#[test]
fn squares_that_do_not_overlap_are_not_joined() {
    use delone::predicates::Point2;
    let sq = |x: f64, y: f64| {
        vec![
            Point2::new(x, y),
            Point2::new(x + 1.0, y),
            Point2::new(x + 1.0, y + 1.0),
            Point2::new(x, y + 1.0),
        ]
    };
    let stack = ContourStack {
        levels: vec![
            slicer::level(0.0, vec![sq(0.0, 0.0)]),
            slicer::level(1.0, vec![sq(5.0, 5.0)]),
        ],
    };
    let r = run(&stack);
    assert_genus(&r, &[0, 0]);
    assert_eq!(
        r.stats.mapping_groups.phi, 2,
        "{:?}",
        r.stats.mapping_groups
    );
    assert!(
        r.stats.elimination.unmapped > 0,
        "{:?}",
        r.stats.elimination
    );
    assert_eq!(r.stats.repairs.island_caps, 2, "{:?}", r.stats.repairs);
    let off = delone::psm::PsmOptions {
        overlap_threshold: None,
        ..Default::default()
    };
    let joined = delone::psm::reconstruct_with(&stack, None, &off).unwrap();
    assert_eq!(joined.stats.shells.len(), 1, "{:?}", joined.stats.shells);
    assert_eq!(joined.stats.elimination.unmapped, 0);
}

/// An annulus (a contour with a hole) on the middle level only, beside a cylinder: mapped to
/// Φ on both sides, its tetrahedra all go (rule 0), and an island cap cannot close a region
/// that is not a disc, so that reconstruction loses the annulus's vertices. Rule 0 is then
/// turned off in the two slabs beside it, which joins it to the cylinder (one shell), and the
/// contour is listed in `stats.mapping_groups.joined` (not silent); no whole-stack fallback.
#[test]
fn uncappable_isolated_annulus_is_joined_and_reported() {
    let stack = cylinder_with_middle(vec![
        slicer::circle(4.0, 0.0, 1.0, 16, 0.0),
        slicer::circle(4.0, 0.0, 0.5, 12, 0.1),
    ]);
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("reconstruction failed: {e}"));
    let m = &r.stats.mapping_groups;
    // Level 1, the annulus's outer wall (contour 1) or its hole (contour 2).
    assert!(
        m.joined.len() == 1 && m.joined[0][0] == 1 && (1..=2).contains(&m.joined[0][1]),
        "{m:?}"
    );
    assert!(m.fallback.is_none() && m.phi == 2, "{m:?}");
    // Both slabs are beside it: nothing is eliminated by the rule in this run.
    assert_eq!(r.stats.elimination.unmapped, 0);
    assert_eq!(r.stats.shells.len(), 1, "{:?}", r.stats.shells);
}

/// Uncappable isolated annuli on five levels of an eleven-level cylinder (levels 1, 3, 5, 7, 9):
/// each costs one retry with the rule off beside it; after `MAX_JOINED` (4) the fifth makes
/// the whole stack be redone without the 2DSS, and `fallback` names the failure.
#[test]
fn too_many_uncappable_regions_fall_back_without_the_2dss() {
    let levels = (0..11)
        .map(|k| {
            let mut cs = vec![slicer::circle(0.0, 0.0, 1.0, 16, 0.1 * k as f64)];
            if k % 2 == 1 {
                cs.push(slicer::circle(4.0, 0.0, 1.0, 16, 0.0));
                cs.push(slicer::circle(4.0, 0.0, 0.5, 12, 0.1));
            }
            slicer::level(k as f64, cs)
        })
        .collect();
    let stack = ContourStack { levels };
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("reconstruction failed: {e}"));
    let m = &r.stats.mapping_groups;
    let why = m.fallback.as_deref().unwrap_or_default();
    assert!(why.contains("is not on the surface"), "{m:?}");
    // The statistics are those of the run without the 2DSS.
    assert!(m.groups == 0 && m.joined.is_empty(), "{m:?}");
    assert_redone_attempts_are_timed(&r.stats.seconds);
}

/// After redone attempts, `seconds` still accounts for the whole call: the thrown-away
/// attempts have their own figure and `total` covers them and the kept attempt's stages (up
/// to the rounding of the sums: the stages are differences of the same clock readings whose
/// span is `total`, so the two sides can be equal but for the last bits).
fn assert_redone_attempts_are_timed(s: &delone::psm::stats::Seconds) {
    let stages = s.refine + s.jvd_and_elimination + s.assembly + s.check;
    assert!(s.earlier_attempts > 0.0, "{s:?}");
    assert!(
        stages + s.earlier_attempts <= s.total * (1.0 + 1e-12),
        "{s:?}"
    );
}

/// The 2DSS threshold must lie in (0, 0.5); anything else is refused by name before any work.
#[test]
fn overlap_threshold_out_of_range_is_refused() {
    let stack = slicer::sphere(1.0, 4, 12);
    for t in [0.0, 0.5, 0.7, -0.1, f64::NAN] {
        let o = delone::psm::PsmOptions {
            overlap_threshold: Some(t),
            ..Default::default()
        };
        match delone::psm::reconstruct_with(&stack, None, &o) {
            Err(delone::psm::PsmError::Threshold(x)) => assert!(x.is_nan() || x == t),
            other => panic!("threshold {t}: {:?}", other.map(|r| r.stats.shells)),
        }
    }
}

/// A departure from the cross-sections that no forced repair caused is reported, not silent.
/// Found by the `psm_stack` fuzz target (session 6): a triangle under a larger quadrilateral
/// that overhangs it on one side; the overhanging part's Ti tetrahedra find no T12 (rule 3),
/// so two contour edges of the quadrilateral are on no kept tetrahedron while their vertices
/// are. Exact repairs only; `stats.cross_sections` must count exactly what an independent look
/// at the mesh finds. (Keeping those Ti again makes the stack need forced repairs instead, so
/// that was not done; if a later rule reproduces these edges, this becomes `run`.)
#[test]
fn unforced_departure_is_reported() {
    use delone::predicates::Point2;
    let p = |v: &[(f64, f64)]| v.iter().map(|&(x, y)| Point2::new(x, y)).collect();
    let stack = ContourStack {
        levels: vec![
            slicer::level(-2.0, vec![p(&[(19.0, -4.0), (-4.0, 8.0), (2.5, -4.75)])]),
            slicer::level(
                2.0,
                vec![p(&[
                    (8.75, 10.5),
                    (-31.25, -1.75),
                    (0.25, -10.5),
                    (-25.25, 0.0),
                ])],
            ),
        ],
    };
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("reconstruction failed: {e}"));
    assert_eq!(r.stats.repairs.forced_places, 0, "{:?}", r.stats.repairs);
    assert_eq!(r.stats.repairs.t12_bridges, 0, "{:?}", r.stats.repairs);
    let d = assert_cross_section_stats(&stack, &r);
    assert!(!d.contour_edges_missing.is_empty(), "{d:?}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// A random star-shaped blob (issue 6: "a random star-shaped blob per proptest case"): the
    /// checks of `run` (mesh check, every input vertex kept, the mesh edges on each plane are
    /// the refined contours plus edges inside the material) and one genus-0 shell, with no
    /// forced repair. Before the fan rule of the elimination (rule 2b) about one blob in a few
    /// hundred broke the cross-sections (session 3: coef = [(0.198…, 3.077…), (−0.259…,
    /// 0.919…)], m = 4, n = 39; [(0.0986…, 4.619…), (0.263…, 3.850…)], m = 5, n = 35;
    /// session 4: [(0.2385…, 1.7204…)], m = 4, n = 40, replayed below), so this test asserted
    /// less; 3 × 1,000 blobs passed with the rule (release, session 4).
    #[test]
    fn random_star_blob(
        coef in proptest::collection::vec((-0.3f64..0.3, 0.0f64..6.3), 1..4),
        m in 4usize..16,
        n in 8usize..48,
    ) {
        let total: f64 = coef.iter().map(|c| c.0.abs()).sum();
        proptest::prop_assume!(total < 0.9);
        let stack = slicer::star_blob(&coef, m, n);
        let r = run(&stack);
        assert_genus(&r, &[0]);
        proptest::prop_assert_eq!(r.stats.repairs.forced_places, 0);
    }
}

/// The blob that proptest shrank to in session 4 when it broke the cross-sections before rule
/// 2b (a mesh edge on z = 0.25 outside the contour); replayed in every run. (The two blobs of
/// session 3 were recorded with truncated coefficients, so they are not replayed here.)
#[test]
fn recorded_star_blob() {
    let r = run(&slicer::star_blob(
        &[(0.23850404080226162, 1.7203904942365675)],
        4,
        40,
    ));
    assert_genus(&r, &[0]);
}

/// A scan-like stack: the lobed "torso" of `benches/psm_stack.py` on 100 levels with points
/// spaced uniformly along each contour (as in a segmentation, ~78k vertices) and moved
/// radially by a random amount below a quarter of the spacing (xorshift, seed `seed`), written
/// to an SLC file and read back, as `delone reconstruct` sees it (the reader's order of the
/// vertices decides which of several equal repairs comes first); reconstructed.
/// Near the poles, where a level's contour lies many point spacings inside the next one's, the
/// elimination leaves pinched contour vertices and internal points touched by the outside;
/// these stacks need forced repairs (README, known limits).
fn noisy_torso(seed: u64) -> (ContourStack, Reconstruction) {
    use delone::contour::{Contour, Level, SourceRef};
    use delone::predicates::Point2;
    let mut rnd = delone::mesh::unit_stream(seed);
    let levels = 100;
    let golden = 2.399_963_229_728_653;
    let stack = ContourStack {
        levels: (0..levels)
            .map(|k| {
                let z = -1.0 + 2.0 * (k as f64 + 0.5) / levels as f64;
                let r = (1.0 - z * z).sqrt();
                let n = ((1000.0 * r).round() as usize).max(8);
                let h = std::f64::consts::TAU * r / n as f64;
                let points = (0..n)
                    .map(|i| {
                        let a = k as f64 * golden + std::f64::consts::TAU * i as f64 / n as f64;
                        let s = r
                            * (1.0
                                + 0.1 * (5.0 * a + 3.0 * z).cos()
                                + 0.05 * (11.0 * a - 2.0 * z).cos())
                            + 0.5 * h * (rnd() - 0.5);
                        Point2::new(1.8 * s * a.cos(), s * a.sin())
                    })
                    .collect();
                Level {
                    z,
                    contours: vec![Contour {
                        points,
                        source: SourceRef::default(),
                    }],
                }
            })
            .collect(),
    };
    // Through an SLC file and the reader, as `delone reconstruct` sees it (the reader's
    // order of the vertices decides which of several equal repairs comes first).
    let slices: Vec<(f64, Vec<Vec<Point2>>)> = stack
        .levels
        .iter()
        .map(|l| (l.z, l.contours.iter().map(|c| c.points.clone()).collect()))
        .collect();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("delone-psm-noisy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("noisy_torso_{seed}.slc"));
    delone::mesh::write_slc0(&mut std::fs::File::create(&path).unwrap(), &slices).unwrap();
    let input = delone::io::read::read_contours(&path, &Default::default()).unwrap();
    let stack = input.stack_or_err().unwrap().clone();
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("reconstruction failed: {e}"));
    (stack, r)
}

/// Seed 4: the forced phase filled one of the empty wedges of an internal point, pinching the
/// contour vertex beside it, whose fan removal undid the fill, round after round until the 320
/// rounds ran out (refused with a non-manifold vertex after 44 s, release, before commit
/// 3aad9d8); an internal point need not stay on the surface, so its closed wedges are filled
/// now, all but the crack (the one with external bases).
#[test]
fn noisy_scan_like_torso_stack() {
    let (stack, r) = noisy_torso(4);
    // `reconstruct` has checked the mesh and that every input vertex is on it; forced repairs
    // are allowed here (the surface leaves the cross-sections at those places), the topology
    // is the shape's.
    assert_genus(&r, &[0]);
    // Where they were forced the surface leaves the cross-sections, and the library's count of
    // that (`stats.cross_sections`) is the one found independently. Non-vacuous while this
    // stack needs forced repairs (README "Known limits"); once it does not, this becomes
    // `check_cross_sections`.
    let d = support::common::assert_cross_section_stats(&stack, &r);
    assert!(d.levels_affected > 0 && r.stats.repairs.forced_places > 0);
}

/// Seed 3 was refused ("1 non-manifold vertex", before this test): a contour vertex pinched
/// between its fan and a three-tetrahedron fan that joins a vertex of the next level to it;
/// removing that fan opened a closed wedge at the other vertex, whose fill brought it back,
/// until the forced phase gave up. The pinch is now closed by a chain of eliminated
/// tetrahedra around the vertex (`forced_chains`), and the result is the shape's.
#[test]
fn noisy_scan_like_torso_stack_needing_a_chain() {
    let (stack, r) = noisy_torso(3);
    assert_genus(&r, &[0]);
    assert!(r.stats.repairs.forced_chains > 0, "{:?}", r.stats.repairs);
    let d = support::common::assert_cross_section_stats(&stack, &r);
    // No contour edge is lost on this stack (a fan removal could lose some; none does here).
    assert!(d.contour_edges_missing.is_empty(), "{d:?}");
}

/// Two concentric circles of 1000 points each, coordinates rounded to 0.001 (as an RT
/// Structure Set's decimal strings may be): at that spacing (0.06) the rounding makes the
/// contours zigzag, and the notches' external triangles, whose Voronoi vertices lie far
/// across the disc, give non-manifold places that only forced repairs resolve (README, known
/// limits). What must hold: a checked mesh of the frustum's genus, every input vertex on it,
/// and departures from the cross-sections reported exactly as they are.
#[test]
fn dense_rounded_concentric_circles_give_a_checked_mesh() {
    use delone::predicates::Point2;
    let ring = |r: f64| -> Vec<Point2> {
        (0..1000)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 1000.0;
                let q = |v: f64| (v * 1000.0).round() / 1000.0;
                Point2::new(q(r * a.cos()), q(r * a.sin()))
            })
            .collect()
    };
    let stack = ContourStack {
        levels: vec![
            slicer::level(0.0, vec![ring(9.119)]),
            slicer::level(4.4, vec![ring(14.847)]),
        ],
    };
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("repairs {:?}", r.stats.repairs);
    assert_cross_section_stats(&stack, &r);
    let g: Vec<i64> = r.stats.shells.iter().map(|s| s.genus).collect();
    assert_eq!(g, [0], "{:?}", r.stats.repairs);
}

/// A sphere as an RT structure set at 0.001 mm might hold it: 9 levels of 1,500 points on
/// circles of radius 9–20 mm, the coordinates rounded to 0.001. The rounding dents the
/// circles, and the dents' external triangles have Voronoi vertices far out from their contour;
/// inserted as internal points into the neighbouring levels they leave non-manifold places no
/// repair resolves (the reconstruction with them fails its check). `psm::reconstruct_with`
/// then reconstructs the stack without internal points, and says so in
/// `stats.internal_points_fallback`: the result must be the sphere (genus 0), every input
/// vertex on it, its departures from the cross-sections reported exactly.
#[test]
fn dense_rounded_sphere_falls_back_to_no_internal_points() {
    let stack = ContourStack {
        levels: slicer::rounded_sphere_rings(20.0, 9, 1500)
            .into_iter()
            .map(|(z, ring)| slicer::level(z, vec![ring]))
            .collect(),
    };
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("{e}"));
    let why = r
        .stats
        .internal_points_fallback
        .as_deref()
        .expect("the reconstruction with internal points passed its check");
    assert!(why.contains("fails the check"), "{why}");
    assert_eq!(r.stats.internal_points, 0);
    assert_cross_section_stats(&stack, &r);
    let g: Vec<i64> = r.stats.shells.iter().map(|s| s.genus).collect();
    assert_eq!(g, [0], "{:?}", r.stats.repairs);
    assert_redone_attempts_are_timed(&r.stats.seconds);
}

/// A level without contours between two cylinders (a plane the object does not meet): the
/// runs of levels on either side are reconstructed apart, each closed by its own caps, giving
/// two genus-0 shells that contain every input vertex and keep off the empty plane (they were
/// refused as "level without contours"); the statistics count all five levels and both runs'
/// slabs. A level with contours alone between empty ones is refused by name.
#[test]
fn empty_level_separates_two_parts() {
    let disc = |z: f64, x: f64| slicer::level(z, vec![slicer::circle(x, 0.0, 1.0, 12, 0.1)]);
    let empty = delone::contour::Level {
        z: 1.0,
        contours: Vec::new(),
    };
    let stack = ContourStack {
        levels: vec![
            disc(0.0, 0.0),
            disc(0.5, 0.2),
            empty.clone(),
            disc(1.5, 0.0),
            disc(2.0, 0.3),
        ],
    };
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("{e}"));
    assert_genus(&r, &[0, 0]);
    assert_eq!((r.stats.levels, r.stats.slabs), (5, 2));
    assert!(r.report.is_ok());
    let missing = cross_section_defects(&stack, &r).vertices_missing;
    assert!(
        missing.is_empty(),
        "input vertices not on the mesh: {missing:?}"
    );
    assert!(r.mesh.vertices.iter().all(|v| v.z != 1.0));
    // Each run on its own gives the same shells.
    for run in [&stack.levels[0..2], &stack.levels[3..5]] {
        let one = run_sub(run);
        assert_genus(&one, &[0]);
    }
    let alone = ContourStack {
        levels: vec![disc(0.0, 0.0), disc(0.5, 0.0), empty, disc(1.5, 0.0)],
    };
    match reconstruct(&alone, None) {
        Err(delone::psm::PsmError::IsolatedLevel { index: 3, z }) => assert_eq!(z, 1.5),
        other => panic!("{:?}", other.map(|r| r.stats.shells)),
    }
}

fn run_sub(levels: &[delone::contour::Level]) -> Reconstruction {
    run(&ContourStack {
        levels: levels.to_vec(),
    })
}

/// `text` with every level index shifted by `by`: "level N", "levels A and B".
fn shift_levels(text: &str, by: usize) -> String {
    let words: Vec<&str> = text.split(' ').collect();
    let mut out: Vec<String> = Vec::with_capacity(words.len());
    let mut shift_next = false;
    for (k, w) in words.iter().enumerate() {
        let digits = w.len() - w.trim_start_matches(|c: char| c.is_ascii_digit()).len();
        let after_levels = k >= 3 && words[k - 1] == "and" && words[k - 3] == "levels";
        if (shift_next || after_levels) && digits > 0 {
            let n: usize = w[..digits].parse().unwrap();
            out.push(format!("{}{}", n + by, &w[digits..]));
        } else {
            out.push(w.to_string());
        }
        shift_next = *w == "level" || *w == "levels";
    }
    out.join(" ")
}

/// The parallel stack of `tests/data/slc/NAME` (provenance in the README there).
fn test_slc(name: &str) -> ContourStack {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/slc")
        .join(name);
    let input = delone::io::read::read_contours(&path, &Default::default())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    input.stack_or_err().expect("parallel stack").clone()
}

/// A part after an empty level is reconstructed apart; when it fails, the error names the
/// levels of the whole stack, not those of the part (it named the part's before). The part
/// is a stack the PSM refuses (tests/data/slc/README.md); below it, two discs and an empty
/// level: its levels 0, 1, 2 are the stack's 3, 4, 5.
#[test]
fn error_in_a_later_part_names_the_stack_levels() {
    let tripod = test_slc("tripod_3levels.slc");
    let alone = match reconstruct(&tripod, None) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("the tripod's three levels reconstruct now: pick another refused stack"),
    };
    assert!(alone.contains("level 1 (z"), "{alone}");
    let disc = |z: f64| slicer::level(z, vec![slicer::circle(0.0, 0.0, 0.1, 12, 0.0)]);
    let mut levels = vec![
        disc(-1.0),
        disc(-0.9),
        delone::contour::Level {
            z: -0.6,
            contours: Vec::new(),
        },
    ];
    levels.extend(tripod.levels.iter().cloned());
    let e = reconstruct(&ContourStack { levels }, None)
        .unwrap_err()
        .to_string();
    assert_eq!(e, shift_levels(&alone, 3));
    assert!(e.contains("level 4 (z"), "{e}");
}

/// The same for the contours' validation inside a part (a bow-tie on the stack's level 4),
/// and the order of the levels across an empty one, which neither part alone sees (it was
/// not checked: the two parts below overlapped in z and were put together).
#[test]
fn validation_errors_in_a_later_part_name_the_stack_levels() {
    use delone::contour::Level;
    use delone::predicates::Point2;
    use delone::psm::PsmError;
    let disc = |z: f64| slicer::level(z, vec![slicer::circle(0.0, 0.0, 1.0, 12, 0.0)]);
    let empty = |z: f64| Level {
        z,
        contours: Vec::new(),
    };
    let bow_tie = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)].map(|(x, y)| Point2::new(x, y));
    let levels = vec![
        disc(-1.0),
        disc(-0.9),
        empty(-0.6),
        disc(0.0),
        slicer::level(0.5, vec![bow_tie.to_vec()]),
        disc(1.0),
    ];
    match reconstruct(&ContourStack { levels }, None) {
        Err(PsmError::Contours(e)) => {
            assert_eq!(e.level, 4, "{e}");
            assert!(e.to_string().contains("level 4"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    let levels = vec![disc(0.0), disc(1.0), empty(2.0), disc(0.5), disc(0.7)];
    match reconstruct(&ContourStack { levels }, None) {
        Err(PsmError::UnsortedLevels { index, z }) => assert_eq!((index, z), (3, 0.5)),
        other => panic!("{other:?}"),
    }
}

/// A five-lobed flower under a wider circle (two levels, 60 points each): the flower's
/// external skeleton puts internal points on the circle's level, which is the top cap, so they
/// stay there as vertices of the cap (every face at them in the plane). The surface contains
/// the plane there by design: they are not counted as touching it, by the library or by the
/// independent count, while the cap holds such vertices. Before, all of them (44) were.
#[test]
fn internal_points_inside_a_cap_are_not_departures() {
    let flower: Vec<delone::predicates::Point2> = (0..60)
        .map(|k| {
            let a = 2.0 * std::f64::consts::PI * k as f64 / 60.0;
            let r = 0.3 * (1.0 + 0.3 * (5.0 * a).cos());
            delone::predicates::Point2::new(r * a.cos(), r * a.sin())
        })
        .collect();
    let stack = ContourStack {
        levels: vec![
            slicer::level(0.0, vec![flower]),
            slicer::level(0.5, vec![slicer::circle(0.0, 0.0, 1.0, 60, 0.0)]),
        ],
    };
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("{e}"));
    assert!(r.stats.internal_points > 0, "{:?}", r.stats);
    assert_cross_section_stats(&stack, &r);
    assert_eq!(r.stats.cross_sections.internal_points_on_levels, 0);
    // The cap does hold internal points: top-level vertices off the circle.
    let m = &r.mesh;
    let inside_cap = m
        .vertices
        .iter()
        .filter(|p| p.z == 0.5 && (p.x * p.x + p.y * p.y) < 0.99)
        .count();
    assert!(inside_cap > 0, "no vertex inside the top cap");
}

/// A C under a C turned half a turn (two levels, annulus sectors of 300° opening east, then
/// west): their projections overlap at both ends, so the solid between them is a ring — a
/// handle that closes within the one slab, which `stats.slab_handles` names (and the CLI
/// notes), while the genus alone would not say where it is. For a two-level stack the count
/// is the genus itself: every face bounds the one slab's solid.
#[test]
fn interlocking_cs_close_a_handle_within_one_slab() {
    let d = std::f64::consts::PI / 180.0;
    let stack = ContourStack {
        levels: vec![
            slicer::level(0.0, vec![slicer::c_shape(30.0 * d, 330.0 * d)]),
            slicer::level(3.0, vec![slicer::c_shape(210.0 * d, 510.0 * d)]),
        ],
    };
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("{e}"));
    assert_cross_section_stats(&stack, &r);
    assert_genus(&r, &[1]);
    let want = vec![delone::psm::topology::SlabHandles {
        levels: [0, 1],
        handles: 1,
    }];
    assert_eq!(r.stats.slab_handles, want);
}

/// The measures in `--stats` (f64, reported) on solids whose volume and area are known: a
/// regular 40-gon of radius 10 moved by (3, 1) on each of four levels 2 apart is a sheared
/// prism — volume A · 6 (Cavalieri), area 2A plus three rings of parallelograms, each spanned
/// by a polygon edge and the shift (3, 1, 2) — by the mesh and, for the volume, by the
/// trapezoid rule on the contour areas; the hollow sphere holding a ball has two outward
/// shells and a cavity of negative volume, which add up to the solid's volume.
#[test]
fn measures_give_a_sheared_prism_s_volume_and_area() {
    use delone::predicates::Point2;
    let n = 40;
    let poly: Vec<Point2> = (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            Point2::new(10.0 * t.cos(), 10.0 * t.sin())
        })
        .collect();
    let edges = || (0..n).map(|i| (poly[i], poly[(i + 1) % n]));
    let area: f64 = edges().map(|(p, q)| 0.5 * (p.x * q.y - q.x * p.y)).sum();
    // |e × s| for e = q − p in the plane and s = (3, 1, 2).
    let side: f64 = edges()
        .map(|(p, q)| {
            let (ex, ey) = (q.x - p.x, q.y - p.y);
            let c = [ey * 2.0, -ex * 2.0, ex * 1.0 - ey * 3.0];
            (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()
        })
        .sum();
    let stack = ContourStack {
        levels: (0..4)
            .map(|k| {
                let (dx, dy) = (3.0 * k as f64, 1.0 * k as f64);
                let moved = poly.iter().map(|p| Point2::new(p.x + dx, p.y + dy));
                slicer::level(2.0 * k as f64, vec![moved.collect()])
            })
            .collect(),
    };
    let r = run(&stack);
    assert_genus(&r, &[0]);
    let m = r.stats.measures;
    let (volume, total_area) = (area * 6.0, 2.0 * area + 3.0 * side);
    assert!(
        (m.volume - volume).abs() < 1e-9 * volume,
        "{m:?}, want {volume}"
    );
    assert!((m.volume_trapezoid - volume).abs() < 1e-9 * volume, "{m:?}");
    assert!(
        (m.area - total_area).abs() < 1e-9 * total_area,
        "{m:?}, want {total_area}"
    );
    assert!((r.stats.shells[0].volume - m.volume).abs() < 1e-9 * volume);

    let r = run(&slicer::hollow_with_ball(1.0, 0.7, 0.4, 12, 24));
    let v: Vec<f64> = r.stats.shells.iter().map(|s| s.volume).collect();
    assert_eq!(v.iter().filter(|x| **x < 0.0).count(), 1, "{v:?}");
    assert_eq!(v.iter().filter(|x| **x > 0.0).count(), 2, "{v:?}");
    let m = r.stats.measures;
    let sum: f64 = v.iter().sum();
    assert!(
        (sum - m.volume).abs() <= 1e-9 * m.volume.abs(),
        "{v:?} {m:?}"
    );
    // Holes subtracted in the trapezoid rule: within a few per cent of the mesh's volume on
    // the sphere's nearly ruled bands (the caps make the difference).
    assert!(
        (m.volume - m.volume_trapezoid).abs() < 0.05 * m.volume,
        "{m:?}"
    );
}

/// Rule 2c of `psm::elimination` (session 14): a T12 on two contour edges whose JVD vertex
/// lies outside both, inside the convex hull of one of their contours, fills part of a
/// concavity and is eliminated. Solids of known volume (Cavalieri: a sheared prism has its
/// section's area times its height): a 4 × 4 square washer with a 2 × 2 hole on two levels 2
/// apart, as written and moved by (0.125, 0.0625) on the second level — volume 24 (it was
/// 24 + 4/3: a T12 joined two sides of the hole); a disc of radius 10 with a hole of radius 4
/// (60 and 30 points) moved by (0.5, 0.2) per level over three levels (was 6 % too large); a
/// five-lobed star moved by (0.3, 0.1) per level (was 0.3 % too large).
#[test]
fn concavities_are_not_filled_by_t12_across_them() {
    use delone::predicates::Point2;
    let ring = |n: usize, r0: f64, amp: f64| -> Vec<Point2> {
        (0..n)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / n as f64;
                let r = r0 + amp * (5.0 * t).cos();
                Point2::new(r * t.cos(), r * t.sin())
            })
            .collect()
    };
    let sq = |c: f64, h: f64| {
        vec![
            Point2::new(c - h, c - h),
            Point2::new(c + h, c - h),
            Point2::new(c + h, c + h),
            Point2::new(c - h, c + h),
        ]
    };
    let area = |q: &[Point2]| -> f64 {
        (0..q.len())
            .map(|i| {
                let (p, r) = (q[i], q[(i + 1) % q.len()]);
                0.5 * (p.x * r.y - r.x * p.y)
            })
            .sum()
    };
    // `levels` copies of `contours`, the k-th moved by k (dx, dy) at z = dz k.
    let sheared =
        |contours: &[Vec<Point2>], levels: usize, (dx, dy, dz): (f64, f64, f64)| ContourStack {
            levels: (0..levels)
                .map(|k| {
                    let (mx, my) = (dx * k as f64, dy * k as f64);
                    let moved = contours
                        .iter()
                        .map(|c| c.iter().map(|p| Point2::new(p.x + mx, p.y + my)).collect())
                        .collect();
                    slicer::level(dz * k as f64, moved)
                })
                .collect(),
        };
    let washer = [sq(2.0, 2.0), sq(2.0, 1.0)];
    let disc = [ring(60, 10.0, 0.0), ring(30, 4.0, 0.0)];
    let star = [ring(100, 10.0, 3.0)];
    for (what, stack, genus, want) in [
        ("washer", sheared(&washer, 2, (0.0, 0.0, 2.0)), 1, 24.0),
        (
            "washer moved",
            sheared(&washer, 2, (0.125, 0.0625, 2.0)),
            1,
            24.0,
        ),
        (
            "disc with a hole",
            sheared(&disc, 3, (0.5, 0.2, 2.0)),
            1,
            (area(&disc[0]) - area(&disc[1])) * 4.0,
        ),
        (
            "star",
            sheared(&star, 4, (0.3, 0.1, 2.0)),
            0,
            area(&star[0]) * 6.0,
        ),
    ] {
        let r = run(&stack);
        assert_genus(&r, &[genus]);
        let m = r.stats.measures;
        assert!(
            (m.volume - want).abs() < 1e-9 * want,
            "{what}: {m:?}, want {want}"
        );
        assert!(
            r.stats.elimination.t12_outside > 0,
            "{what}: {:?}",
            r.stats.elimination
        );
    }
}

/// Two concentric circles of 400 points each, radii 0.5 and 1 on levels `dz` apart, each point
/// moved radially by a random amount below a quarter of its contour's spacing (xorshift, seed
/// `seed`), as a segmentation's rough contour is.
fn noisy_frustum(seed: u64, dz: f64) -> ContourStack {
    use delone::predicates::Point2;
    let mut rnd = delone::mesh::unit_stream(seed);
    let mut ring = |r: f64| -> Vec<Point2> {
        let h = std::f64::consts::TAU * r / 400.0;
        (0..400)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 400.0;
                let s = r + 0.5 * h * (rnd() - 0.5);
                Point2::new(s * a.cos(), s * a.sin())
            })
            .collect()
    };
    let (lo, hi) = (ring(0.5), ring(1.0));
    ContourStack {
        levels: vec![slicer::level(0.0, vec![lo]), slicer::level(dz, vec![hi])],
    }
}

/// Rule 2d (`psm::elimination`), as the default's second attempt: on the noisy frustum the
/// thesis's rule 2 eliminates every T12 above the notches of the small contour, and the
/// repairs have to force hundreds of places and close handles (seed 1: 379 forced places,
/// genus 10, when this test was written). With the default options the stack is redone with
/// rule 2d: the result must be the frustum (one shell, genus 0) with fewer forced places than
/// without the rule, every input vertex on it, its departures from the cross-sections reported
/// exactly, and its volume that of the smooth frustum within 2 %.
#[test]
fn rough_contour_inside_the_next_is_redone_with_the_band_rule() {
    use delone::psm::{BandRule, PsmOptions, reconstruct_with};
    let dz = 0.25;
    let stack = noisy_frustum(1, dz);
    let never = PsmOptions {
        band_rule: BandRule::Never,
        internal_points_handle_redo: false,
        ..Default::default()
    };
    let without = reconstruct_with(&stack, None, &never).unwrap_or_else(|e| panic!("{e}"));
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("{e}"));
    let (f0, f1) = (
        without.stats.repairs.forced_places,
        r.stats.repairs.forced_places,
    );
    assert_eq!(
        r.stats.band_rule_redo,
        Some([f0, f1]),
        "{:?}",
        r.stats.repairs
    );
    assert!(f1 < f0 && r.stats.elimination.t12_band > 0, "{f0} -> {f1}");
    assert_genus(&r, &[0]);
    assert_cross_section_stats(&stack, &r);
    let smooth = std::f64::consts::PI * dz / 3.0 * (0.25 + 0.5 + 1.0);
    let v = r.stats.measures.volume;
    assert!(
        (v - smooth).abs() < 0.02 * smooth,
        "volume {v}, smooth {smooth}"
    );
}

/// Rule 2d as the default's fallback: the first four levels of the noisy torso of
/// `benches/psm_stack.py` (`noisy 40 1000`; 1,000 points a level, the level-0 contour about
/// a hundred point spacings inside the level-1 one) are refused without the rule, however the
/// other fallbacks try (the test checks it with `BandRule::Never`), and built with it: one
/// genus-0 shell (a pole cap of the torso), every input vertex on it, its departures from the
/// cross-sections reported exactly, the first failure kept in the statistics, and its volume
/// within 2 % of the frustum rule on the contour areas (h/3 (A0 + √(A0 A1) + A1) per slab,
/// exact for homothetic sections; these are nearly so, but for the noise; the trapezoid rule
/// is 2.5 % high on the cone-like first slab).
/// Its first two levels alone: the redo with rule 2d is kept (one shell, genus 0).
#[test]
fn rough_pole_is_built_with_the_band_rule() {
    use delone::psm::{BandRule, PsmError, PsmOptions, reconstruct_with};
    let stack = test_slc("noisy_torso_pole_4levels.slc");
    let never = PsmOptions {
        band_rule: BandRule::Never,
        internal_points_handle_redo: false,
        ..Default::default()
    };
    let first = match reconstruct_with(&stack, None, &never) {
        Err(e @ PsmError::Check(_)) => e.to_string(),
        Err(e) => panic!("refused for another reason: {e}"),
        Ok(r) => panic!(
            "built without rule 2d now ({} forced places): pick another stack",
            r.stats.repairs.forced_places
        ),
    };
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.stats.band_rule_fallback.as_deref(), Some(first.as_str()));
    assert!(r.stats.elimination.t12_band > 0);
    assert_genus(&r, &[0]);
    assert_cross_section_stats(&stack, &r);
    let area = |l: &delone::contour::Level| {
        let p = &l.contours[0].points;
        let n = p.len();
        (0..n)
            .map(|i| p[i].x * p[(i + 1) % n].y - p[(i + 1) % n].x * p[i].y)
            .sum::<f64>()
            .abs()
            / 2.0
    };
    let frustum: f64 = stack
        .levels
        .windows(2)
        .map(|w| {
            let (a0, a1) = (area(&w[0]), area(&w[1]));
            (w[1].z - w[0].z) / 3.0 * (a0 + (a0 * a1).sqrt() + a1)
        })
        .sum();
    let v = r.stats.measures.volume;
    assert!(
        (v - frustum).abs() < 0.02 * frustum,
        "volume {v}, frustum rule {frustum}"
    );
    // Its first two levels alone are built without the rule, but with hundreds of forced
    // places, an extra shell and handles (1,609 places, 2 shells, genus 53 when this test
    // was written): the redo with it has fewer shells (a redo used to be kept only with as
    // many, and was not) and must be kept.
    let two = ContourStack {
        levels: stack.levels[..2].to_vec(),
    };
    let without = reconstruct_with(&two, None, &never).unwrap_or_else(|e| panic!("{e}"));
    assert!(without.stats.genus() > 0 && without.stats.shells.len() > 1);
    let r = reconstruct(&two, None).unwrap_or_else(|e| panic!("{e}"));
    let (f0, f1) = (
        without.stats.repairs.forced_places,
        r.stats.repairs.forced_places,
    );
    assert_eq!(r.stats.band_rule_redo, Some([f0, f1]));
    assert!(f1 < f0, "{f0} -> {f1}");
    assert_genus(&r, &[0]);
    assert_cross_section_stats(&two, &r);
}

/// The `w` × `h` rectangle with its corner at (`x`, `y`), turned by `angle` about the origin.
fn turned_square(x: f64, y: f64, w: f64, h: f64, angle: f64) -> Vec<delone::predicates::Point2> {
    let (c, s) = (angle.cos(), angle.sin());
    [(x, y), (x + w, y), (x + w, y + h), (x, y + h)]
        .into_iter()
        .map(|(px, py)| delone::predicates::Point2::new(c * px - s * py, s * px + c * py))
        .collect()
}

/// Branchings whose contours are far apart for their size: two unit squares two apart under
/// one 1 × 3 rectangle covering both, three under one, a 3 × 3 grid of squares under one
/// square, the legs of a U. The saddle points are the EVS vertices between the squares, which
/// lie inside the diametral circles of the rectangle's long sides (encroaching internal
/// points); with the non-encroaching ones only, a leg was capped on its own (2, 3, 9 and 2
/// shells). Axis-aligned (co-circular squares, vertices repeated between the levels) and
/// turned by 0.3 rad.
#[test]
fn far_apart_branches_join_in_one_shell() {
    for angle in [0.0, 0.3] {
        let sq = |x: f64, y: f64, w: f64, h: f64| turned_square(x, y, w, h, angle);
        let two = [
            slicer::level(0.0, vec![sq(0.0, 0.0, 1.0, 1.0), sq(0.0, 2.0, 1.0, 1.0)]),
            slicer::level(1.0, vec![sq(0.0, 0.0, 1.0, 3.0)]),
        ];
        let three = [
            slicer::level(
                0.0,
                vec![
                    sq(0.0, 0.0, 1.0, 1.0),
                    sq(0.0, 2.0, 1.0, 1.0),
                    sq(0.0, 4.0, 1.0, 1.0),
                ],
            ),
            slicer::level(1.0, vec![sq(0.0, 0.0, 1.0, 5.0)]),
        ];
        let grid = [
            slicer::level(
                0.0,
                (0..9)
                    .map(|k| sq(2.0 * (k % 3) as f64, 2.0 * (k / 3) as f64, 1.0, 1.0))
                    .collect(),
            ),
            slicer::level(1.0, vec![sq(0.0, 0.0, 5.0, 5.0)]),
        ];
        let legs = vec![sq(0.0, 0.0, 1.0, 1.0), sq(0.0, 2.0, 1.0, 1.0)];
        let u = [
            slicer::level(0.0, legs.clone()),
            slicer::level(1.0, legs),
            slicer::level(2.0, vec![sq(0.0, 0.0, 1.0, 3.0)]),
        ];
        for (name, levels) in [
            ("two", &two[..]),
            ("three", &three[..]),
            ("grid", &grid[..]),
            ("U", &u[..]),
        ] {
            let stack = ContourStack {
                levels: levels.to_vec(),
            };
            let r = run(&stack);
            assert_eq!(
                r.stats.shells.len(),
                1,
                "{name} at {angle}: {:?}",
                r.stats.shells
            );
            assert_genus(&r, &[0]);
            assert!(
                r.stats.internal_points_encroaching > 0,
                "{name} at {angle}: {:?}",
                r.stats.internal_points
            );
            // Every leg reaches the top: with a leg capped on its own the volume fell 11 % to
            // 34 % below the contours' trapezoid estimate; a branching's saddle lies above it.
            let m = &r.stats.measures;
            assert!(
                m.volume >= 0.98 * m.volume_trapezoid,
                "{name} at {angle}: {m:?}"
            );
        }
    }
}

/// A middle level with a square hole holding a square of material (nesting depth 2) between
/// two full squares: the hole closes above and below into a ring-shaped cavity around the
/// inner square, which is joined to the material above and below. Shells: the outside (genus
/// 0) and the cavity (genus 1). With the non-encroaching internal points only, a vertex of the
/// hole was lost and the reconstruction refused.
#[test]
fn ring_cavity_around_a_nested_square() {
    let sq = |a: f64, b: f64| turned_square(a, a, b - a, b - a, 0.0);
    let stack = ContourStack {
        levels: vec![
            slicer::level(0.0, vec![sq(0.0, 9.0)]),
            slicer::level(1.0, vec![sq(0.0, 9.0), sq(1.0, 8.0), sq(2.0, 7.0)]),
            slicer::level(2.0, vec![sq(0.0, 9.0)]),
        ],
    };
    let r = run(&stack);
    assert_genus(&r, &[0, 1]);
}

/// Prisms (the same contour on every level) of polygons with notches: an arrow (one reflex
/// vertex whose notch chord is a hull edge), a three-pointed star, an L turned by an
/// irrational angle; 2 and 3 levels. The volume is the area times the height, exactly as
/// rounding allows. T12 tetrahedra across a notch (a contour edge on each side of it) passed
/// rule 2c, whose bisector crossing lies beyond the notch's chord, outside the hull, and
/// filled part of the notch without a word (in session 17's sweep: this arrow 2.2 instead of
/// 1.8, a three-pointed star +22 %, a turned L +5.5 %); their centroid, outside both levels'
/// material and inside both hulls, now removes them.
#[test]
fn prisms_of_notched_polygons_have_their_volume() {
    use delone::predicates::Point2;
    let (c, s) = (0.7f64.cos(), 0.7f64.sin());
    let turn = |p: &[(f64, f64)]| -> Vec<Point2> {
        p.iter()
            .map(|&(x, y)| Point2::new(c * x - s * y, s * x + c * y))
            .collect()
    };
    let plain =
        |p: &[(f64, f64)]| -> Vec<Point2> { p.iter().map(|&(x, y)| Point2::new(x, y)).collect() };
    let star: Vec<Point2> = (0..6)
        .map(|k| {
            let a = std::f64::consts::PI * k as f64 / 3.0;
            let r = if k % 2 == 0 { 1.0 } else { 0.3 };
            Point2::new(r * a.cos(), r * a.sin())
        })
        .collect();
    let arrow = plain(&[(0.0, 0.0), (3.0, 0.0), (3.0, 1.0), (1.5, 0.2), (0.0, 1.0)]);
    let l = turn(&[
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 0.5),
        (0.5, 0.5),
        (0.5, 2.0),
        (0.0, 2.0),
    ]);
    let area = |p: &[Point2]| -> f64 {
        let n = p.len();
        0.5 * (0..n)
            .map(|i| p[i].x * p[(i + 1) % n].y - p[(i + 1) % n].x * p[i].y)
            .sum::<f64>()
    };
    for (name, poly) in [("arrow", arrow), ("star", star), ("L", l)] {
        for levels in [2usize, 3] {
            let stack = ContourStack {
                levels: (0..levels)
                    .map(|k| slicer::level(k as f64, vec![poly.clone()]))
                    .collect(),
            };
            let r = run(&stack);
            assert_genus(&r, &[0]);
            let want = area(&poly).abs() * (levels - 1) as f64;
            let got = r.stats.measures.volume;
            assert!(
                (got - want).abs() <= 1e-9 * want,
                "{name}, {levels} levels: volume {got}, area × height {want}"
            );
        }
    }
}

/// A Y-branching onto a capped level: one rectangle over (under) two regular 16-gons, whose
/// gap puts a row of internal points, a few ulps apart in pairs (the rounded Voronoi vertices
/// of the nearly symmetric polygons), on the rectangle's level, the first or last of the
/// stack. The saddle's crack reaches them from the slab; moving them off the level would dent
/// the cap, so copies of them are raised into the slab instead (`raised_points`) and the
/// saddle is built without repairs. Before, the repairs could not take those slivers off the
/// level: the two-level stack had the saddle on the rectangle's plane (9 edges there outside
/// the contours, 8 forced places) and the closed pants (rectangle, 16-gons, rectangle) lost
/// their handle (genus 0). Axis-aligned and turned by 0.4 rad; the pants also with two levels
/// of 16-gons.
#[test]
fn branching_saddles_reaching_a_capped_level_need_no_repairs() {
    for angle in [0.0, 0.4] {
        let (c, s) = (f64::cos(angle), f64::sin(angle));
        let turn = |pts: Vec<delone::predicates::Point2>| -> Vec<delone::predicates::Point2> {
            pts.into_iter()
                .map(|p| delone::predicates::Point2::new(c * p.x - s * p.y, s * p.x + c * p.y))
                .collect()
        };
        let rect = || turn(turned_square(-0.8, -0.8, 3.1, 1.6, 0.0));
        let legs = || {
            vec![
                turn(slicer::circle(0.0, 0.0, 0.5, 16, 0.0)),
                turn(slicer::circle(1.5, 0.0, 0.5, 16, 0.0)),
            ]
        };
        let y = [slicer::level(0.0, vec![rect()]), slicer::level(1.0, legs())];
        let y_down = [slicer::level(0.0, legs()), slicer::level(1.0, vec![rect()])];
        let pants = [
            slicer::level(0.0, vec![rect()]),
            slicer::level(1.0, legs()),
            slicer::level(2.0, vec![rect()]),
        ];
        let long_pants = [
            slicer::level(0.0, vec![rect()]),
            slicer::level(1.0, legs()),
            slicer::level(2.0, legs()),
            slicer::level(3.0, vec![rect()]),
        ];
        for (name, levels, genus) in [
            ("Y", &y[..], 0),
            ("Y upside down", &y_down[..], 0),
            ("pants", &pants[..], 1),
            ("long pants", &long_pants[..], 1),
        ] {
            let stack = ContourStack {
                levels: levels.to_vec(),
            };
            let r = run(&stack);
            assert_genus(&r, &[genus]);
            let rp = &r.stats.repairs;
            assert!(rp.raised_points > 0, "{name} at {angle}: {rp:?}");
            assert_eq!(
                (rp.forced_places, rp.t12_bridges),
                (0, 0),
                "{name} at {angle}: {rp:?}"
            );
        }
    }
}

/// A hole that ends at a capped level: a disc of radius 2 and, on the next level, the same disc
/// with a hole of radius 0.6 (a blind hole); and the hole between two discs (a closed bubble).
/// Regular 32-gons: the Voronoi vertices inside the hole all lie at its centre and round to a
/// cluster of points a few ulps apart. The disc's level gets one of them as the hole's floor
/// (the rest are shadowed by it: `skeleton::add_candidates`), raised into the slab before the
/// repairs. Before, the whole cluster went in, and the bubble came out as one shell of genus 1
/// after 42 forced places (the cavity punched through to the disc's plane), the blind hole with
/// edges on that plane outside the contours. Axis-aligned and turned by 0.4 rad.
#[test]
fn hole_floors_on_a_capped_level_need_no_repairs() {
    for phase in [0.0, 0.4] {
        let disc = || slicer::circle(0.0, 0.0, 2.0, 32, phase);
        let hole = || {
            let mut h = slicer::circle(0.0, 0.0, 0.6, 32, phase);
            h.reverse();
            h
        };
        let blind = [
            slicer::level(0.0, vec![disc()]),
            slicer::level(1.0, vec![disc(), hole()]),
        ];
        let bubble = [
            slicer::level(0.0, vec![disc()]),
            slicer::level(1.0, vec![disc(), hole()]),
            slicer::level(2.0, vec![disc()]),
        ];
        for (name, levels, shells) in [("blind", &blind[..], 1), ("bubble", &bubble[..], 2)] {
            let stack = ContourStack {
                levels: levels.to_vec(),
            };
            let r = run(&stack);
            assert_eq!(
                r.stats.shells.len(),
                shells,
                "{name} at {phase}: {:?}",
                r.stats.shells
            );
            assert_genus(&r, &vec![0; shells]);
            let rp = &r.stats.repairs;
            assert!(rp.raised_points > 0, "{name} at {phase}: {rp:?}");
            assert_eq!(rp.forced_places, 0, "{name} at {phase}: {rp:?}");
            if shells == 2 {
                // The cavity: a shell of negative volume inside the disc's.
                let v: Vec<f64> = r.stats.shells.iter().map(|s| s.volume).collect();
                assert!(v.iter().any(|&x| x < 0.0), "{name} at {phase}: {v:?}");
            }
        }
    }
}

/// Four L shapes in a 2 × 2 grid under one square, turned and jittered (the sweep generator's
/// stacks of `tests/data/slc/README.md`): the saddle points between the L's are raised on the
/// square's level, the top cap. Where the crack from the gaps had come through a whole cap
/// triangle at a saddle point (its tetrahedron eliminated), the space under the cap stayed
/// open after the raising and the result had a handle (genus 1, five internal points left on
/// the cap); the prisms under the cap at a raised point are now kept (the triangle is inside
/// the contour), so the crack ends at the raised copies.
#[test]
fn turned_grid_of_l_shapes_joins_without_a_handle() {
    for name in [
        "l_grid_turned_tight.slc",
        "l_grid_turned_loose_jittered.slc",
    ] {
        let stack = test_slc(name);
        let r = run(&stack);
        assert_genus(&r, &[0]);
        let rp = &r.stats.repairs;
        assert!(rp.raised_points > 0, "{name}: {rp:?}");
        assert_eq!(rp.forced_places, 0, "{name}: {rp:?}");
    }
}

/// A pixel island inside the next level's region joins it (rule 3b of `psm::elimination`):
/// two two-level windows of the voxel sweep (tests/data/slc/README.md) where a 4- or 6-point
/// island touches the boundary of the region above at a corner. Rules 2b and 3 had cut it off
/// the slab and it was capped apart, a third shell.
#[test]
fn an_island_inside_the_next_level_joins_it() {
    for name in ["island_under_region_a.slc", "island_under_region_b.slc"] {
        let stack = ContourStack {
            levels: test_slc(name).levels,
        };
        let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(r.stats.shells.len(), 2, "{name}: {:?}", r.stats.shells);
        assert_genus(&r, &[0, 0]);
        assert!(r.stats.shells.iter().all(|s| s.volume > 0.0), "{name}");
        assert!(r.stats.elimination.island_restored > 0, "{name}");
        assert_eq!(r.stats.repairs.forced_places, 0, "{name}");
        let missing = cross_section_defects(&stack, &r).vertices_missing;
        assert!(missing.is_empty(), "{name}: {missing:?}");
        assert!(r.report.is_ok(), "{name}: {:?}", r.report);
    }
    // The whole stack of the first window: a drilled sphere, genus 1.
    let stack = ContourStack {
        levels: test_slc("tunnel_45_pixels_n10.slc").levels,
    };
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.stats.shells.len(), 1, "{:?}", r.stats.shells);
    assert_genus(&r, &[1]);
    assert!(r.stats.elimination.island_restored > 0);
    assert!(r.report.is_ok(), "{:?}", r.report);
}

/// A float32 mesh sliced a hair from its vertices (tests/data/slc/README.md): contours with
/// two points 8.5e-9 apart at a corner a hair less than square, where condition 2's split
/// point (the apex's projection) rounds onto the edge's end. The edge is halved instead
/// (`psm::conditions`); the stack was refused before.
#[test]
fn a_slice_a_hair_from_mesh_vertices_reconstructs() {
    one_checked_shell("twisted_star_z40.slc", 0);
}

/// The stack of tests/data/slc `name`, reconstructed with the defaults: one shell of genus
/// `genus`, the mesh check passed, every input vertex on the mesh. The result, for more.
fn one_checked_shell(name: &str, genus: i64) -> Reconstruction {
    let stack = test_slc(name);
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.stats.shells.len(), 1, "{:?}", r.stats.shells);
    assert_genus(&r, &[genus]);
    assert!(r.report.is_ok(), "{:?}", r.report);
    let missing = cross_section_defects(&stack, &r).vertices_missing;
    assert!(missing.is_empty(), "{missing:?}");
    r
}

/// A hole that goes through the stack is a tunnel, whatever the redos prefer: a turned
/// octagonal tube shifted by 0.6 of its radius over two levels (tests/data/slc/README.md) came
/// out of genus 0 — the redo without rule 2c closed the tube and was kept for its lower
/// genus. `level::through_holes` counts the chains of overlapping holes from the first level
/// to the last (here 1), and no redo below that genus is kept.
#[test]
fn a_hole_through_the_stack_stays_a_tunnel() {
    let stack = ContourStack {
        levels: test_slc("tube_shifted_turned.slc").levels,
    };
    let r = reconstruct(&stack, None).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.stats.through_holes, 1);
    assert_eq!(r.stats.shells.len(), 1, "{:?}", r.stats.shells);
    assert_genus(&r, &[1]);
    assert!(r.stats.shells[0].volume > 0.0);
    assert!(r.report.is_ok(), "{:?}", r.report);
}

/// Holes that move between levels (sweep cases `ho_n32_shift0.6_tube2__a1`,
/// `ho_n32_jump_AB__a1`, `ho_n32_jump_ABA__a1`, `ho_n32_jump_ABA__a100` and
/// `ho_n8_jump_ABA__r1i` of
/// `scripts/topology_sweep`): a hole of radius 0.5 in a disc of radius 2 moved by 0.6 (a
/// slanted tube through both levels: genus 1); holes of radius 0.4 at x = −1 and x = +1 on
/// alternate levels, which overlap nowhere (two blind dents: genus 0; over three levels the
/// middle one is a closed bubble; the octagons of the last case are turned and jittered,
/// tests/data/slc/README.md). With every neighbour's hole EVS vertex as an internal point
/// these came out with 43–70 forced places and a handle too many, or were refused; the redo
/// without the EVS vertices of holes that go on, with those of holes that end as floors (one
/// point per cluster: the 32-gon's Voronoi vertices, a cluster of rounded points, could not
/// all be lifted from the middle level), builds them.
#[test]
fn holes_that_shift_or_jump_keep_their_topology() {
    let holed_at = |s: f64, z: f64, x: f64, r: f64| {
        let mut h = slicer::circle(s * x, 0.0, s * r, 32, 0.0);
        h.reverse();
        slicer::level(z, vec![slicer::circle(0.0, 0.0, s * 2.0, 32, 0.0), h])
    };
    let holed = |z: f64, x: f64, r: f64| holed_at(1.0, z, x, r);
    // (name, levels, genus per shell, cavities, cross-sections exact)
    let cases: [(&str, Vec<_>, &[i64], usize, bool); 5] = [
        (
            "shifted tube",
            vec![holed(0.0, 0.0, 0.5), holed(1.0, 0.6, 0.5)],
            &[1],
            0,
            true,
        ),
        (
            "jump AB",
            vec![holed(0.0, -1.0, 0.4), holed(1.0, 1.0, 0.4)],
            &[0],
            0,
            true,
        ),
        (
            "jump ABA",
            vec![
                holed(0.0, -1.0, 0.4),
                holed(1.0, 1.0, 0.4),
                holed(2.0, -1.0, 0.4),
            ],
            &[0, 0],
            1,
            true,
        ),
        (
            // Size 100, slabs 30 thick (sweep variant a100): the redo's bubble is a second
            // shell, which the first attempt (one shell, genus 2) did not have.
            "jump ABA at size 100",
            vec![
                holed_at(100.0, 0.0, -1.0, 0.4),
                holed_at(100.0, 30.0, 1.0, 0.4),
                holed_at(100.0, 60.0, -1.0, 0.4),
            ],
            &[0, 0],
            1,
            true,
        ),
        (
            "jump ABA, turned octagons",
            test_slc("holes_jump_aba_turned.slc").levels,
            &[0, 0],
            1,
            false,
        ),
    ];
    for (name, levels, genus, cavities, exact) in cases {
        let stack = ContourStack { levels };
        // The turned bubble keeps 12 internal points on its middle level (the cross-section
        // there departs from the input; a known limit, README): its topology is checked only.
        let r = if exact {
            run(&stack)
        } else {
            reconstruct(&stack, None).unwrap_or_else(|e| panic!("{name}: {e}"))
        };
        assert_eq!(
            r.stats.shells.len(),
            genus.len(),
            "{name}: {:?}",
            r.stats.shells
        );
        assert_genus(&r, genus);
        let inside_out = r.stats.shells.iter().filter(|s| s.volume < 0.0).count();
        assert_eq!(inside_out, cavities, "{name}: {:?}", r.stats.shells);
        assert!(
            r.stats.continuing_holes_redo.is_some(),
            "{name}: the first attempt was kept: {:?}",
            r.stats.repairs
        );
    }
}

/// A smooth blob cut by 60 planes (tests/data/slc/README.md, from `scripts/organic_probe`):
/// three levels of one contour each, a genus-0 piece, came out with a handle closing in one
/// slab; the last redo of `psm::reconstruct_part`, everything again without the internal
/// points (cones kept), has none, and is kept.
#[test]
fn a_blob_whose_internal_points_made_a_handle_is_redone_without_them() {
    let r = one_checked_shell("metaballs_1_z60_L57-59.slc", 0);
    assert!(
        r.stats.slab_handles.is_empty(),
        "{:?}",
        r.stats.slab_handles
    );
    assert!(
        r.stats.cone_redo.iter().any(|c| c.without_internal_points),
        "{:?}",
        r.stats.cone_redo
    );
}

/// The bottom of a smooth blob cut by 20 planes (tests/data/slc/README.md): the second level's
/// lobe reaches far beyond the first level. Refused with and without rule 2d while the
/// internal points were kept in the attempt with the rule; with the rule and without them the
/// stack gives one genus-0 shell.
#[test]
fn a_blob_refused_without_rule_2d_is_tried_with_it_and_without_internal_points() {
    let r = one_checked_shell("metaballs_4_z20_L0-4.slc", 0);
    assert!(r.stats.band_rule_fallback.is_some());
    assert!(r.stats.internal_points_fallback.is_some());
}
