//! `delone plot`: the SVG is well-formed XML (checked by the small tag scanner below, written
//! for this test, no dependency) and has the expected elements — one path per contour, one
//! polygon per Delone triangle, one marker per added / internal point, one halo per contour
//! of a mapping group, one line per projected JVD edge. The expected counts are recomputed here
//! from the library's level steps (Delone tree, conditions, internal points, classification,
//! 2DSS, JVD) and, for the triangles, also from Euler's formula on the points drawn; +y is up.

use delone::contour::{ContourStack, NestingForest};
use delone::delone_tree::{DeloneTree, VertexId};
use delone::io::read::{ReadOptions, read_contours};
use delone::predicates::Point2;
use delone::psm::conditions::{DEFAULT_MAX_ROUNDS, satisfy_conditions};
use delone::psm::jvd::Jvd;
use delone::psm::level::slab_internal_points_bridging;
use delone::psm::similarity::{DEFAULT_THRESHOLD, LevelShape, forest_parents, mapping_groups};
use delone::psm::skeleton::{classify, skeletons};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

// ------------------------------------------------------------------------------------------
// A tiny XML well-formedness scanner: declaration, comments, start / end / empty tags with
// quoted attributes, character data with only the predefined or numeric entities; tags
// properly nested, exactly one root element.

#[derive(Debug)]
struct Elem {
    name: String,
    attrs: Vec<(String, String)>,
}

impl Elem {
    fn attr(&self, k: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == k)
            .map(|(_, v)| v.as_str())
    }
    fn classes(&self) -> Vec<&str> {
        self.attr("class")
            .map(|c| c.split_whitespace().collect())
            .unwrap_or_default()
    }
}

fn is_name_start(c: char) -> bool {
    c.is_ascii_alphabetic() || c == '_' || c == ':'
}
fn is_name_char(c: char) -> bool {
    is_name_start(c) || c.is_ascii_digit() || c == '-' || c == '.'
}

fn check_entities(s: &str) -> Result<(), String> {
    let mut rest = s;
    while let Some(i) = rest.find('&') {
        let after = &rest[i + 1..];
        let end = after.find(';').ok_or("unterminated entity")?;
        let ent = &after[..end];
        let ok = matches!(ent, "amp" | "lt" | "gt" | "quot" | "apos")
            || (ent.starts_with("#x")
                && ent.len() > 2
                && ent[2..].chars().all(|c| c.is_ascii_hexdigit()))
            || (ent.starts_with('#')
                && ent.len() > 1
                && ent[1..].chars().all(|c| c.is_ascii_digit()));
        if !ok {
            return Err(format!("bad entity &{ent};"));
        }
        rest = &after[end + 1..];
    }
    Ok(())
}

/// Scans `s`; returns the elements in document order or the first well-formedness error.
fn scan(s: &str) -> Result<Vec<Elem>, String> {
    let mut out = Vec::new();
    let mut stack: Vec<String> = Vec::new();
    let mut roots = 0;
    let mut i = 0;
    let b = s.as_bytes();
    if s.starts_with("<?xml") {
        i = s.find("?>").ok_or("unterminated declaration")? + 2;
    }
    while i < b.len() {
        if b[i] != b'<' {
            let j = s[i..].find('<').map_or(b.len(), |k| i + k);
            let text = &s[i..j];
            if text.contains('>') {
                return Err(format!("raw '>' in text at {i}"));
            }
            check_entities(text)?;
            if stack.is_empty() && !text.trim().is_empty() {
                return Err(format!("text outside the root at {i}"));
            }
            i = j;
            continue;
        }
        if s[i..].starts_with("<!--") {
            i = s[i..].find("-->").ok_or("unterminated comment")? + i + 3;
            continue;
        }
        let close = s[i..].find('>').ok_or("unterminated tag")? + i;
        let inner = &s[i + 1..close];
        if let Some(name) = inner.strip_prefix('/') {
            let name = name.trim_end();
            match stack.pop() {
                Some(open) if open == name => {}
                other => return Err(format!("</{name}> closes {other:?}")),
            }
        } else {
            let (inner, empty) = match inner.strip_suffix('/') {
                Some(x) => (x, true),
                None => (inner, false),
            };
            let mut chars = inner.char_indices().peekable();
            let mut name = String::new();
            while let Some(&(_, c)) = chars.peek() {
                if name.is_empty() && !is_name_start(c) {
                    return Err(format!("bad tag name at {i}"));
                }
                if !is_name_char(c) {
                    break;
                }
                name.push(c);
                chars.next();
            }
            if name.is_empty() {
                return Err(format!("empty tag name at {i}"));
            }
            let mut attrs = Vec::new();
            loop {
                let mut saw_space = false;
                while let Some(&(_, c)) = chars.peek() {
                    if c.is_whitespace() {
                        saw_space = true;
                        chars.next();
                    } else {
                        break;
                    }
                }
                let Some(&(_, c)) = chars.peek() else { break };
                if !saw_space || !is_name_start(c) {
                    return Err(format!("bad attribute in <{name}> at {i}"));
                }
                let mut an = String::new();
                while let Some(&(_, c)) = chars.peek() {
                    if !is_name_char(c) {
                        break;
                    }
                    an.push(c);
                    chars.next();
                }
                if chars.next().map(|x| x.1) != Some('=') {
                    return Err(format!("attribute {an} without '=' in <{name}>"));
                }
                let q = chars.next().map(|x| x.1);
                if q != Some('"') && q != Some('\'') {
                    return Err(format!("unquoted attribute {an} in <{name}>"));
                }
                let mut v = String::new();
                loop {
                    match chars.next() {
                        None => return Err(format!("unterminated attribute {an} in <{name}>")),
                        Some((_, c)) if Some(c) == q => break,
                        Some((_, '<')) => return Err(format!("'<' in attribute {an}")),
                        Some((_, c)) => v.push(c),
                    }
                }
                check_entities(&v)?;
                if attrs.iter().any(|(n, _): &(String, String)| *n == an) {
                    return Err(format!("duplicate attribute {an} in <{name}>"));
                }
                attrs.push((an, v));
            }
            if stack.is_empty() {
                roots += 1;
                if roots > 1 {
                    return Err("more than one root element".into());
                }
            }
            if !empty {
                stack.push(name.clone());
            }
            out.push(Elem { name, attrs });
        }
        i = close + 1;
    }
    if let Some(open) = stack.pop() {
        return Err(format!("<{open}> never closed"));
    }
    if roots != 1 {
        return Err("no root element".into());
    }
    Ok(out)
}

/// Data elements named `tag` whose class has all of `want` (legend elements excluded).
fn count(elems: &[Elem], tag: &str, want: &[&str]) -> usize {
    elems
        .iter()
        .filter(|e| e.name == tag)
        .filter(|e| {
            let c = e.classes();
            !c.contains(&"legend") && want.iter().all(|w| c.contains(w))
        })
        .count()
}

#[test]
fn the_scanner_refuses_malformed_xml() {
    assert!(scan(r#"<svg><g></g></svg>"#).is_ok());
    assert!(scan(r#"<svg><g></svg>"#).is_err());
    assert!(scan(r#"<svg a=1/>"#).is_err());
    assert!(scan(r#"<svg a="1" a="2"/>"#).is_err());
    assert!(scan(r#"<svg/><svg/>"#).is_err());
    assert!(scan(r#"<svg>a & b</svg>"#).is_err());
    assert!(scan(r#"<svg>a &amp; b</svg>"#).is_ok());
    assert!(scan(r#"<svg><text>x</tex></svg>"#).is_err());
}

// ------------------------------------------------------------------------------------------

fn tmp(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join(name)
}

fn delone(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_delone"))
        .args(args)
        .output()
        .expect("run delone")
}

fn plot(input: &str, extra: &[&str], out: &str) -> (String, Vec<Elem>) {
    let out = tmp(out);
    let mut args = vec!["plot", input, "-o", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = delone(&args);
    assert!(
        o.status.success(),
        "delone plot failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let svg = std::fs::read_to_string(&out).unwrap();
    let elems = scan(&svg).unwrap_or_else(|e| panic!("not well-formed: {e}"));
    assert_eq!(elems[0].name, "svg");
    (svg, elems)
}

fn read(path: &str, roi: Option<&str>) -> (ContourStack, Vec<NestingForest>) {
    let opts = ReadOptions {
        roi: roi.map(String::from),
        ..Default::default()
    };
    let input = read_contours(Path::new(path), &opts).unwrap();
    (input.stack_or_err().unwrap().clone(), input.stack_forests)
}

/// A level as the PSM prepares it, counted independently of the plot module.
struct Expected {
    tree: DeloneTree,
    contours: Vec<Vec<VertexId>>,
    c01: usize,
    c2: usize,
    internal: usize,
}

fn prepare(stack: &ContourStack, l: usize) -> Expected {
    let pts: Vec<Point2> = stack.levels[l]
        .contours
        .iter()
        .flat_map(|c| c.points.clone())
        .collect();
    let (mut tree, ids) = DeloneTree::from_points(&pts).unwrap();
    let mut contours = Vec::new();
    let mut i = 0;
    for c in &stack.levels[l].contours {
        contours.push(ids[i..i + c.points.len()].to_vec());
        i += c.points.len();
    }
    let st = satisfy_conditions(&mut tree, &mut contours, DEFAULT_MAX_ROUNDS).unwrap();
    Expected {
        tree,
        contours,
        c01: st.condition01_points,
        c2: st.condition2_points,
        internal: 0,
    }
}

/// Levels `lower` and `lower + 1` with the slab's internal points, as the PSM inserts them.
fn prepare_slab(stack: &ContourStack, lower: usize) -> (Expected, Expected) {
    let (mut lo, mut up) = (prepare(stack, lower), prepare(stack, lower + 1));
    let ip = slab_internal_points_bridging(
        &mut lo.tree,
        &mut lo.contours,
        &mut up.tree,
        &mut up.contours,
        DEFAULT_MAX_ROUNDS,
    )
    .unwrap();
    for (e, s) in [(&mut lo, &ip.lower), (&mut up, &ip.upper)] {
        e.internal = s.inserted.len();
        e.c01 += s.conditions.condition01_points;
        e.c2 += s.conditions.condition2_points;
    }
    (lo, up)
}

fn check_level(
    elems: &[Elem],
    stack: &ContourStack,
    forests: &[NestingForest],
    l: usize,
    e: &Expected,
) {
    let level = &stack.levels[l];
    // One path per contour, outer and inner walls told apart by the nesting depth.
    let outer = forests[l].nodes.iter().filter(|n| n.depth % 2 == 0).count();
    let inner = level.contours.len() - outer;
    let paths = |w: &str| {
        elems
            .iter()
            .filter(|x| x.name == "path")
            .filter(|x| {
                let c = x.classes();
                c.contains(&"contour") && c.contains(&w) && !c.contains(&"other")
            })
            .count()
    };
    assert_eq!(paths("outer"), outer);
    assert_eq!(paths("inner"), inner);
    assert_eq!(
        count(elems, "path", &[]),
        level.contours.len() + count(elems, "path", &["other"]),
        "no path but the contours"
    );
    // One polygon per Delone triangle, shaded by the classification.
    let cls = classify(&e.tree, &e.contours).unwrap();
    assert_eq!(count(elems, "polygon", &[]), e.tree.num_triangles());
    assert_eq!(count(elems, "polygon", &["int"]), cls.num_internal());
    assert_eq!(count(elems, "polygon", &["ext"]), cls.num_external());
    // Points: the input vertices, one marker per added / internal point.
    let input: usize = level.contours.iter().map(|c| c.points.len()).sum();
    assert_eq!(count(elems, "circle", &["pt", "input"]), input);
    assert_eq!(count(elems, "circle", &["pt", "c01"]), e.c01);
    assert_eq!(count(elems, "rect", &["pt", "c2"]), e.c2);
    assert_eq!(count(elems, "rect", &["pt", "ip"]), e.internal);
    // Euler on the drawn points: a triangulation of n points, h of them on the hull, has
    // 2n − 2 − h triangles.
    let n = input + e.c01 + e.c2 + e.internal;
    assert_eq!(n, e.tree.num_vertices());
    let h = e.tree.convex_hull().len();
    assert_eq!(count(elems, "polygon", &[]), 2 * n - 2 - h);
    // Skeletons: every IVS edge lies inside the contours (condition 2), so all are drawn;
    // EVS edges and rays may be clipped away.
    let sk = skeletons(&e.tree, &cls);
    assert_eq!(count(elems, "line", &["ivs"]), sk.ivs_edges.len());
    let evs = count(elems, "line", &["evs"]) - count(elems, "line", &["ray"]);
    assert!(evs <= sk.evs_edges.len());
    assert!(count(elems, "line", &["ray"]) <= sk.evs_rays.len());
    // Orientation arrows on every contour.
    assert!(count(elems, "polyline", &["arrow"]) >= level.contours.len());
}

#[test]
fn pelvis_level_one() {
    let file = "tests/data/slc/pelvis1_2_3.slc";
    let (_svg, elems) = plot(file, &["--level", "1"], "pelvis1.svg");
    let (stack, forests) = read(file, None);
    // Internal points of level 1 come from the slab (1, 2).
    let (lo, _up) = prepare_slab(&stack, 1);
    assert!(lo.internal > 0, "the sample has internal points");
    let sk = skeletons(&lo.tree, &classify(&lo.tree, &lo.contours).unwrap());
    assert!(!sk.evs_edges.is_empty() && count(&elems, "line", &["evs"]) > 0);
    check_level(&elems, &stack, &forests, 1, &lo);
    // No slab: no groups, no JVD.
    assert_eq!(count(&elems, "polyline", &["group"]), 0);
    assert_eq!(count(&elems, "line", &["jvd"]), 0);
}

#[test]
fn pelvis_top_level_uses_the_slab_below() {
    let file = "tests/data/slc/pelvis1_2_3.slc";
    let (stack, forests) = read(file, None);
    let top = stack.levels.len() - 1;
    let (_svg, elems) = plot(file, &["--level", &top.to_string()], "pelvis_top.svg");
    let (_lo, up) = prepare_slab(&stack, top - 1);
    check_level(&elems, &stack, &forests, top, &up);
}

#[test]
fn pelvis_slab_groups_and_jvd() {
    let file = "tests/data/slc/pelvis1_2_3.slc";
    let (_svg, elems) = plot(file, &["--level", "1", "--slab", "0"], "pelvis_slab0.svg");
    let (stack, forests) = read(file, None);
    let (lo, up) = prepare_slab(&stack, 0);
    check_level(&elems, &stack, &forests, 1, &up);
    // The other level's contours, dashed.
    assert_eq!(
        count(&elems, "path", &["contour", "other"]),
        stack.levels[0].contours.len()
    );
    // One halo per contour of a kept mapping group.
    let shape = |l: usize| -> (Vec<Vec<Point2>>, Vec<Option<usize>>) {
        (
            stack.levels[l]
                .contours
                .iter()
                .map(|c| c.points.clone())
                .collect(),
            forest_parents(&forests[l]),
        )
    };
    let ((lc, lp), (uc, upp)) = (shape(0), shape(1));
    let sim = mapping_groups(
        LevelShape {
            contours: &lc,
            parent: &lp,
        },
        LevelShape {
            contours: &uc,
            parent: &upp,
        },
        DEFAULT_THRESHOLD,
    )
    .unwrap();
    let halos: usize = sim
        .groups
        .iter()
        .map(|g| g.lower.len() + g.upper.len())
        .sum();
    assert_eq!(count(&elems, "polyline", &["group"]), halos);
    for g in 0..sim.groups.len() {
        let cls = format!("g{g}");
        assert_eq!(
            count(&elems, "polyline", &["group", &cls]),
            sim.groups[g].lower.len() + sim.groups[g].upper.len()
        );
    }
    // One line per distinct tetrahedron edge joining the two levels.
    let jvd = Jvd::build(&lo.tree, stack.levels[0].z, &up.tree, stack.levels[1].z).unwrap();
    jvd.is_valid().unwrap();
    let mut cross = BTreeSet::new();
    for t in &jvd.tets {
        for a in t {
            for b in t {
                if a.level < b.level {
                    cross.insert((a.v, b.v));
                }
            }
        }
    }
    assert!(!cross.is_empty());
    assert_eq!(count(&elems, "line", &["jvd"]), cross.len());
}

/// A square with a square hole, on two levels.
const HOLE_SLC: &str = "SLC 0\nS 2\n\
v 8 z 0\n{ 0 0 10 0 10 10 0 10 }\n{ 3 3 3 7 7 7 7 3 }\n\
v 8 z 1\n{ 0 0 10 0 10 10 0 10 }\n{ 3 3 3 7 7 7 7 3 }\n";

fn shoelace(pts: &[(f64, f64)]) -> f64 {
    (0..pts.len())
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            a.0 * b.1 - a.1 * b.0
        })
        .sum()
}

fn path_points(d: &str) -> Vec<(f64, f64)> {
    let nums: Vec<f64> = d
        .split(|c: char| c == 'M' || c == 'L' || c == 'Z' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect();
    nums.chunks(2).map(|c| (c[0], c[1])).collect()
}

#[test]
fn square_with_hole_walls_orientation_and_y_up() {
    let input = tmp("hole.slc");
    std::fs::write(&input, HOLE_SLC).unwrap();
    let (_svg, elems) = plot(input.to_str().unwrap(), &["--level", "0"], "hole.svg");
    let (stack, forests) = read(input.to_str().unwrap(), None);
    let (lo, _) = prepare_slab(&stack, 0);
    check_level(&elems, &stack, &forests, 0, &lo);
    assert_eq!(count(&elems, "path", &["contour", "outer"]), 1);
    assert_eq!(count(&elems, "path", &["contour", "inner"]), 1);
    let d = |w: &str| {
        let e = elems
            .iter()
            .find(|e| e.name == "path" && e.classes().contains(&w))
            .unwrap();
        path_points(e.attr("d").unwrap())
    };
    let (outer, inner) = (d("outer"), d("inner"));
    // Counter-clockwise with +y up is clockwise on the screen (y down): negative shoelace.
    assert!(shoelace(&outer) < 0.0, "outer wall drawn with y flipped");
    assert!(shoelace(&inner) > 0.0, "inner wall drawn with y flipped");
    // The world point (0, 10) is the top-left corner of the square on the screen.
    let (minx, miny) = outer
        .iter()
        .fold((f64::MAX, f64::MAX), |m, p| (m.0.min(p.0), m.1.min(p.1)));
    let (maxx, maxy) = outer
        .iter()
        .fold((f64::MIN, f64::MIN), |m, p| (m.0.max(p.0), m.1.max(p.1)));
    assert!(
        (maxx - minx - (maxy - miny)).abs() < 0.05,
        "square stays square"
    );
    // The viewBox holds the level: the drawing area starts at the left edge.
    let svg = &elems[0];
    let vb: Vec<f64> = svg
        .attr("viewBox")
        .unwrap()
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(vb[..2], [0.0, 0.0]);
    assert!(minx > 0.0 && miny > 0.0 && maxy < vb[3] && maxx < vb[2]);
}

#[test]
fn errors_are_one_line_with_exit_status_2() {
    let file = "tests/data/slc/pelvis1_2_3.slc";
    let out = tmp("err.svg");
    let out = out.to_str().unwrap();
    for args in [
        vec!["plot", file, "--level", "99", "-o", out],
        vec!["plot", file, "--level", "3", "--slab", "0", "-o", out],
        vec!["plot", file, "--slab", "3", "--level", "3", "-o", out],
        vec!["plot", "tests/data/no_such_file.slc", "-o", out],
    ] {
        let o = delone(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("delone: error:"), "{err}");
    }
    let o = delone(&["plot", file, "--level", "99", "-o", out]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("level 99"));
}
