//! `delone reconstruct` with no argument: the README's first command. It must write a mesh that
//! passes the checker, with the bundled knot's genus, and say where it went.

mod hostile_common;
#[path = "support/slicer.rs"]
mod slicer;

use delone::io::mesh_formats::read_mesh;
use delone::mesh::check;
use std::process::Command;

/// Runs `delone ARGS` in `dir`; the run must succeed. Returns its stderr (notes).
fn run_ok(dir: &std::path::Path, args: &[&str]) -> String {
    let (code, _, err) = run(dir, args);
    assert_eq!(code, Some(0), "{args:?}: {err}");
    err
}

/// Runs `delone ARGS` in `dir`: its exit status, stdout and stderr.
fn run(dir: &std::path::Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_delone"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A directory of this process for one test's files (`tag` names the test), created.
fn temp_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("delone-psm-cli-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// An SLC file of one contour per level.
fn slc_text(levels: &[(f64, Vec<delone::predicates::Point2>)]) -> String {
    let mut slc = format!("SLC 0\nS {}\n", levels.len());
    for (z, ring) in levels {
        slc += &format!("v {} z {z:?}\n{{\n", ring.len());
        for p in ring {
            slc += &format!("{:?} {:?}\n", p.x, p.y);
        }
        slc += "}\n";
    }
    slc
}

#[test]
fn reconstruct_without_argument_writes_a_checked_mesh() {
    let dir = temp_dir("sample");
    let (code, stdout, stderr) = run(&dir, &["reconstruct", "--stats", "stats.json"]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.contains("knot1_60.ply"), "{stdout}");
    // The summary gives the shells by genus (the knot is one torus) and the volume, the same
    // as `--stats` writes.
    assert!(
        stdout.contains("1 shell(s): 1 of genus 1; volume "),
        "{stdout}"
    );
    let mesh = read_mesh(dir.join("knot1_60.ply")).unwrap();
    let report = check(&mesh);
    assert!(report.is_ok(), "{report}");
    // Every vertex of the bundled sample's contours is a mesh vertex.
    let sample = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/data/knot1_60.slc"),
    )
    .unwrap();
    let declared: usize = sample
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            l.split_whitespace()
                .next()
                .unwrap()
                .parse::<usize>()
                .unwrap()
        })
        .sum();
    assert!(mesh.vertices.len() >= declared);
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("stats.json")).unwrap()).unwrap();
    assert_eq!(stats["levels"], 60, "{stats}");
    // The sample has genus 1, so it is redone without rule 2c (`psm::reconstruct_with`); the
    // redo has the same genus and is not kept, and its time is counted apart.
    assert_eq!(
        stats["concavity_rule_redo"],
        serde_json::Value::Null,
        "{stats}"
    );
    assert!(
        stats["elimination"]["t12_outside"].as_u64().unwrap() > 0,
        "{stats}"
    );
    assert!(
        stats["seconds"]["earlier_attempts"].as_f64().unwrap() > 0.0,
        "{stats}"
    );
    // The knot's handle runs along the tube through all the levels: no slab closes one.
    assert_eq!(stats["slab_handles"], serde_json::json!([]), "{stats}");
    // The volume printed (six digits) is the written mesh's.
    let printed: f64 = stdout
        .split("; volume ")
        .nth(1)
        .and_then(|t| t.split_whitespace().next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no volume in {stdout}"));
    let v = mesh.signed_volume();
    assert!((printed - v).abs() <= 1e-5 * v, "{printed} vs {v}");
    assert!((stats["measures"]["volume"].as_f64().unwrap() - v).abs() <= 1e-9 * v);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A handle closing within one slab is a note naming the slab, and is in `--stats`: a C under
/// a C turned half a turn, whose projections overlap at both ends (a ring between two
/// levels; `psm_shapes::interlocking_cs_close_a_handle_within_one_slab`).
#[test]
fn handle_within_one_slab_is_a_note() {
    let dir = temp_dir("cs");
    let d = std::f64::consts::PI / 180.0;
    let slc = slc_text(&[
        (0.0, slicer::c_shape(30.0 * d, 330.0 * d)),
        (3.0, slicer::c_shape(210.0 * d, 510.0 * d)),
    ]);
    std::fs::write(dir.join("cs.slc"), slc).unwrap();
    let err = run_ok(
        &dir,
        &[
            "reconstruct",
            "cs.slc",
            "-o",
            "cs.ply",
            "-q",
            "--stats",
            "s.json",
        ],
    );
    assert!(
        err.contains("1 handle(s) of the surface close within one slab (1 between levels 0 and 1)"),
        "{err}"
    );
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("s.json")).unwrap()).unwrap();
    assert_eq!(
        stats["slab_handles"],
        serde_json::json!([{"levels": [0, 1], "handles": 1}]),
        "{stats}"
    );
    assert!(check(&read_mesh(dir.join("cs.ply")).unwrap()).is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--overlap-threshold`: two squares on adjacent levels that do not overlap are two shells
/// with the 2DSS (the default) and one with `--overlap-threshold 0` (the 2DSS off); a value
/// outside (0, 0.5) is refused (exit 2, named), and so is an option of the other method (the
/// ISM has no 2DSS; the PSM no polygoniser cell or solver).
#[test]
fn overlap_threshold_zero_turns_the_2dss_off() {
    let dir = temp_dir("2dss");
    std::fs::write(
        dir.join("apart.slc"),
        "SLC 0\nS 2\nv 4 z 0.0\n{\n0 0\n1 0\n1 1\n0 1\n}\nv 4 z 1.0\n{\n5 5\n6 5\n6 6\n5 6\n}\n",
    )
    .unwrap();
    let shells = |extra: &[&str]| -> usize {
        let args = [
            "reconstruct",
            "apart.slc",
            "-o",
            "apart.ply",
            "-q",
            "--stats",
            "s.json",
        ];
        run_ok(&dir, &[&args[..], extra].concat());
        let stats: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("s.json")).unwrap()).unwrap();
        assert!(check(&read_mesh(dir.join("apart.ply")).unwrap()).is_ok());
        stats["shells"].as_array().map_or(0, |a| a.len())
    };
    assert_eq!(shells(&[]), 2);
    assert_eq!(shells(&["--overlap-threshold", "0"]), 1);
    let (code, _, stderr) = run(
        &dir,
        &["reconstruct", "apart.slc", "--overlap-threshold", "0.7"],
    );
    assert_eq!(code, Some(2));
    assert!(stderr.contains("overlap threshold"));
    // An option of the other method is refused, not ignored, and no mesh is written.
    for (args, named) in [
        (
            &["--method", "ism", "--overlap-threshold", "0.2"][..],
            "--overlap-threshold",
        ),
        (&["--cell", "0.1"][..], "--cell"),
        (&["--method", "psm", "--solver", "dense"][..], "--solver"),
        (
            &["--method", "ism", "--no-internal-points"][..],
            "--no-internal-points",
        ),
    ] {
        let _ = std::fs::remove_file(dir.join("foreign.ply"));
        let all = [
            &["reconstruct", "apart.slc", "-o", "foreign.ply", "-q"][..],
            args,
        ]
        .concat();
        let (code, _, stderr) = run(&dir, &all);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(named) && stderr.contains("only"),
            "{args:?}: {stderr}"
        );
        assert!(!dir.join("foreign.ply").exists(), "{args:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Parallel planes that are not z = const (SLC 1, planes x = c): the PSM works on the stack
/// rotated to z = const, and the mesh written is back in the input's frame — every input
/// point is a mesh vertex, exactly (the frame of an axis-aligned normal is a signed
/// permutation). Before, the mesh was written in the rotated frame.
#[test]
fn sagittal_planes_give_a_mesh_in_the_input_frame() {
    let dir = temp_dir("sag");
    let mut slc = String::from("SLC 1\nS 3\n");
    let mut points = Vec::new();
    for (k, x) in [0.0f64, 1.0, 2.0].into_iter().enumerate() {
        let r = [1.0, 1.5, 1.0][k];
        slc += &format!("v 12 o {x} 0 0 n 1 0 0\n{{\n");
        for i in 0..12 {
            let a = std::f64::consts::TAU * i as f64 / 12.0;
            let p = [x, 5.0 + r * a.cos(), 7.0 + r * a.sin()];
            slc += &format!("{:?} {:?} {:?}\n", p[0], p[1], p[2]);
            points.push(p);
        }
        slc += "}\n";
    }
    std::fs::write(dir.join("sag.slc"), slc).unwrap();
    run_ok(&dir, &["reconstruct", "sag.slc", "-o", "sag.ply", "-q"]);
    let mesh = read_mesh(dir.join("sag.ply")).unwrap();
    assert!(check(&mesh).is_ok());
    for p in &points {
        assert!(
            mesh.vertices.iter().any(|v| [v.x, v.y, v.z] == *p),
            "input point {p:?} is not a mesh vertex"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The fallback without internal points is not silent: on the dense rounded sphere of
/// `psm_shapes::dense_rounded_sphere_falls_back_to_no_internal_points` (written as SLC), the
/// CLI writes the mesh and a note naming the fallback and the first failure.
#[test]
fn fallback_without_internal_points_is_a_note() {
    let dir = temp_dir("noint");
    let rings = slicer::rounded_sphere_rings(20.0, 9, 1500);
    let slc = slc_text(&rings);
    std::fs::write(dir.join("sphere.slc"), slc).unwrap();
    let err = run_ok(
        &dir,
        &["reconstruct", "sphere.slc", "-o", "sphere.ply", "-q"],
    );
    assert!(
        err.contains("reconstructed without the internal points")
            && err.contains("fails the check"),
        "{err}"
    );
    assert!(check(&read_mesh(dir.join("sphere.ply")).unwrap()).is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--no-internal-points` runs the PSM without the internal points of §5.3: the bundled knot
/// sample has some by default, none with the option, and both runs write a checked mesh of the
/// knot's genus 1.
#[test]
fn no_internal_points_option_drops_them() {
    let dir = temp_dir("noip");
    let run = |extra: &[&str]| -> serde_json::Value {
        let args = ["reconstruct", "-o", "knot.ply", "-q", "--stats", "s.json"];
        run_ok(&dir, &[&args[..], extra].concat());
        assert!(check(&read_mesh(dir.join("knot.ply")).unwrap()).is_ok());
        serde_json::from_str(&std::fs::read_to_string(dir.join("s.json")).unwrap()).unwrap()
    };
    let with = run(&[]);
    let without = run(&["--no-internal-points"]);
    assert!(
        with["internal_points"].as_u64().unwrap() > 0,
        "{}",
        with["internal_points"]
    );
    assert_eq!(without["internal_points"].as_u64(), Some(0));
    for s in [&with, &without] {
        let g: Vec<i64> = s["shells"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x["genus"].as_i64().unwrap())
            .collect();
        assert_eq!(g, [1]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--fix-repeated` removals (a repeated point, a spike's tip and the repeat it leaves) are
/// notes that name the place as errors do (file, the removed vertex's own line, level,
/// contour), for both methods, not a debug dump of the record; without the option the spike
/// is refused with a hint.
#[test]
fn repeated_point_notes_name_file_and_line() {
    let dir = temp_dir("rep");
    // Level 0's contour repeats its vertex 2 (1 0) on line 7; level 1's square has a spike out
    // to its vertex 3 (1.5 0.5, line 16) and back (vertex 4, line 17).
    let slc = "SLC 0\nS 2\nv 5 z 0.0\n{\n0 0\n1 0\n1 0\n1 1\n0 1\n}\n\
               v 7 z 1.0\n{\n0 0\n1 0\n1 0.5\n1.5 0.5\n1 0.5\n1 1\n0 1\n}\n";
    std::fs::write(
        dir.join("rep.slc"),
        slc.replace("v 5 z 0.0\n{\n0 0\n1 0\n1 0\n", "v 4 z 0.0\n{\n0 0\n1 0\n"),
    )
    .unwrap();
    let (code, _, err) = run(&dir, &["reconstruct", "rep.slc", "-o", "rep.ply", "-q"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("rep.slc:14: contour 1: level 1: self-intersection")
            && err.contains("folds back on itself at vertex 3"),
        "{err}"
    );
    std::fs::write(dir.join("rep.slc"), slc).unwrap();
    for method in ["psm", "ism"] {
        let err = run_ok(
            &dir,
            &[
                "reconstruct",
                "rep.slc",
                "-o",
                "rep.ply",
                "--fix-repeated",
                "--method",
                method,
                // Notes are printed with --quiet too.
                "-q",
            ],
        );
        assert!(
            err.contains("note: rep.slc:7: contour 0: level 0: removed repeated vertex 2"),
            "{method}: {err}"
        );
        assert!(
            err.contains(
                "note: rep.slc:16: contour 1: level 1: removed vertex 3, the tip of a zero-width spike"
            ) && err.contains("note: rep.slc:17: contour 1: level 1: removed repeated vertex 4"),
            "{method}: {err}"
        );
        assert!(!err.contains("RemovedRepeated"), "{method}: {err}");
        assert!(check(&read_mesh(dir.join("rep.ply")).unwrap()).is_ok());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The bunny (genus 0) sliced at the 20 planes `z_min + k (z_max − z_min) / 21`, k = 1..20 (what
/// `--planes 20` gave until session 15; it now moves planes off nearby vertices): its first
/// reconstruction has a handle inside slab 5–6 (README, known limits until session 13); the
/// redo without Steiner cones there is kept, said in a note naming the slab and both genera,
/// recorded in `--stats` (`cone_redo`, its time in `earlier_attempts`), and the mesh written is
/// the bunny's genus.
#[test]
fn redo_without_cones_is_a_note() {
    let dir = temp_dir("redo");
    let bunny =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/meshes/bunny.obj");
    let mesh = read_mesh(&bunny).unwrap();
    let zs = || {
        mesh.triangles
            .iter()
            .flatten()
            .map(|&i| mesh.vertices[i as usize].z)
    };
    let (lo, hi) = (
        zs().fold(f64::INFINITY, f64::min),
        zs().fold(f64::NEG_INFINITY, f64::max),
    );
    let planes: Vec<String> = (1..=20)
        .map(|k| (lo + k as f64 * (hi - lo) / 21.0 + 0.0).to_string())
        .collect();
    run_ok(
        &dir,
        &[
            "slice",
            bunny.to_str().unwrap(),
            "--z",
            &planes.join(","),
            "-o",
            "b20.slc",
        ],
    );
    let err = run_ok(
        &dir,
        &[
            "reconstruct",
            "b20.slc",
            "-o",
            "b20.ply",
            "-q",
            "--stats",
            "s.json",
        ],
    );
    assert!(
        err.contains("1 handle(s) closed within slabs (levels 5-6; genus 1): redone without Steiner cones there, genus 0"),
        "{err}"
    );
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("s.json")).unwrap()).unwrap();
    assert_eq!(stats["method"], "psm", "{stats}");
    assert_eq!(stats["cone_redo"][0]["genus_after"], 0, "{stats}");
    assert_eq!(stats["slab_handles"], serde_json::json!([]), "{stats}");
    assert!(
        stats["seconds"]["earlier_attempts"].as_f64().unwrap() > 0.0,
        "{stats}"
    );
    let report = check(&read_mesh(dir.join("b20.ply")).unwrap());
    assert!(report.is_ok(), "{report}");
    let genus: Vec<Option<u32>> = report.components.iter().map(|c| c.genus).collect();
    assert_eq!(genus, [Some(0)]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// An RT Structure Set's coordinates are millimetres: the summary gives the volume in mm³ and
/// cm³. pydicom's ROI "patient" is a 400 × 300 box over 20 mm (2,400 cm³), its contours
/// written explicitly closed, which is read without an option and noted.
#[test]
fn rt_volume_is_in_cubic_millimetres_and_centimetres() {
    let dir = temp_dir("rtvol");
    let rt = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/rtstruct/pydicom_rtstruct.dcm");
    let (code, stdout, stderr) = run(
        &dir,
        &[
            "reconstruct",
            rt.to_str().unwrap(),
            "--roi",
            "patient",
            "-o",
            "box.ply",
        ],
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stdout.contains("volume 2400000 mm³ = 2400.00 cm³"),
        "{stdout}"
    );
    assert_eq!(
        stderr.matches("the first point written again").count(),
        3,
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--all-rois`: every ROI with closed contours, one checked mesh each, named after the ROI
/// (a name taken twice gets the number); a POINT marker and an ROI without contours are
/// skipped with a note; an ROI whose contours cross is named in an error while the others
/// are still written, and the run ends with exit status 2 listing it.
#[test]
fn all_rois_writes_one_mesh_per_roi_and_names_the_one_that_fails() {
    use hostile_common::{Item, roi, rtstruct, square};
    let dir = temp_dir("allrois");
    std::fs::create_dir_all(dir.join("out")).unwrap();
    let box_at = |dx: f64| {
        vec![
            Item::closed(&square(0.0).map(|p| [p[0] + dx, p[1], p[2]])),
            Item::closed(&square(1.0).map(|p| [p[0] + dx, p[1], p[2]])),
        ]
    };
    let crossed = vec![
        Item::closed(&square(0.0)),
        Item::closed(&square(0.0).map(|p| [p[0] + 2.0, p[1] + 2.0, p[2]])),
        Item::closed(&square(1.0)),
    ];
    let bytes = rtstruct(&[
        roi(1, "Lobe A", box_at(0.0)),
        roi(2, "Lobe_A", box_at(10.0)),
        roi(3, "Crossed", crossed),
        roi(
            4,
            "Marker",
            vec![Item::closed(&[[1.0, 2.0, 3.0]]).with_type("POINT")],
        ),
        roi(5, "Empty", vec![]),
    ]);
    std::fs::write(dir.join("rt.dcm"), bytes).unwrap();
    let (code, stdout, stderr) = run(
        &dir,
        &["reconstruct", "rt.dcm", "--all-rois", "-o", "out/m.off"],
    );
    assert_eq!(code, Some(2), "{stdout}{stderr}");
    for name in ["m_Lobe_A.off", "m_Lobe_A_2.off"] {
        let mesh = read_mesh(dir.join("out").join(name)).unwrap();
        assert!(check(&mesh).is_ok(), "{name}");
        assert!((mesh.signed_volume() - 16.0).abs() < 1e-12, "{name}");
    }
    assert!(!dir.join("out/m_Crossed.off").exists());
    assert!(
        stderr.contains("ROI 4 \"Marker\": 1 contour(s) of type POINT")
            && stderr.contains("ROI 5 \"Empty\": no contours, skipped"),
        "{stderr}"
    );
    assert!(
        stderr.contains("delone: error: ROI 3 \"Crossed\":")
            && stderr.contains("2 ROI(s) reconstructed, 1 failed: ROI 3 \"Crossed\""),
        "{stderr}"
    );
    // Without the directory nothing is reconstructed; without an RT input the option is refused.
    for args in [
        &["reconstruct", "rt.dcm", "--all-rois", "-o", "nowhere/m.ply"][..],
        &["reconstruct", "x.slc", "--all-rois"][..],
    ] {
        let (code, _, err) = run(&dir, args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `input` (in `dir`) is refused by the PSM with an error naming `--method auto`, nothing
/// written; with `--method auto` the ISM writes `auto.ply`, which passes the check, with a
/// note containing `note` (stderr kept in `auto.err`) and `"method": "ism"` in the stats.
fn psm_refuses_and_auto_takes_the_ism(
    dir: &std::path::Path,
    input: &str,
    note: &str,
) -> delone::mesh::MeshReport {
    let (code, _, err) = run(dir, &["reconstruct", input, "-o", "psm.ply", "-q"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--method auto"), "{err}");
    assert!(!dir.join("psm.ply").exists());
    let err = run_ok(
        dir,
        &[
            "reconstruct",
            input,
            "--method",
            "auto",
            "-o",
            "auto.ply",
            "-q",
            "--stats",
            "auto.json",
        ],
    );
    assert!(
        err.contains(note) && err.contains("implicit method"),
        "{err}"
    );
    std::fs::write(dir.join("auto.err"), &err).unwrap();
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("auto.json")).unwrap()).unwrap();
    assert_eq!(stats["method"], "ism", "{stats}");
    let report = check(&read_mesh(dir.join("auto.ply")).unwrap());
    assert!(report.is_ok(), "{input}: {report:?}");
    report
}

/// `--method auto`: the shared knot cut by 7 planes y = const (so few that the PSM's repairs
/// cannot make its slabs manifold; README, known limits) is refused by the PSM, whose error
/// names `--method auto`; with `--method auto` the ISM builds it, said in a note that gives the
/// PSM's first failure, and the mesh written passes the check with the knot's genus. A file
/// that cannot be read is not handed to the ISM: the error is the reader's, once.
#[test]
fn method_auto_falls_back_to_the_ism_where_the_psm_fails() {
    let dir = temp_dir("auto");
    let knot = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/meshes/knot1.off");
    run_ok(
        &dir,
        &[
            "slice",
            knot.to_str().unwrap(),
            "--axis",
            "y",
            "--planes",
            "7",
            "-o",
            "k7.slc",
        ],
    );
    let report = psm_refuses_and_auto_takes_the_ism(
        &dir,
        "k7.slc",
        "the polyhedral method could not build a checked mesh",
    );
    let err = std::fs::read_to_string(dir.join("auto.err")).unwrap();
    assert!(
        err.contains("reconstructing with the implicit method instead"),
        "{err}"
    );
    let genus: u32 = report
        .components
        .iter()
        .map(|c| c.genus.unwrap_or(99))
        .sum();
    assert_eq!(genus, 1);
    let (code, _, err) = run(
        &dir,
        &[
            "reconstruct",
            "missing.slc",
            "--method",
            "auto",
            "-o",
            "m.ply",
        ],
    );
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(err.matches("missing.slc").count(), 1, "{err}");
    assert!(!err.contains("implicit"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--method auto` also takes to the ISM contours on planes that are not parallel (the PSM
/// refuses them, naming both other methods) and valid contours that the PSM's conditions
/// cannot refine in f64 (an annulus 7e-12 wide; `tests/data/slc/README.md`). A level alone
/// between planes the object does not meet stays refused: no method has a solid to build
/// there.
#[test]
fn method_auto_takes_other_planes_and_unrefinable_levels_to_the_ism() {
    let dir = temp_dir("auto_planes");
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let bermano = data.join("contour/Bermano.contour");
    let torus = data.join("slc/torus_two_planes_1e-12_apart.slc");
    for (input, note) in [
        (&bermano, "not on parallel planes"),
        (
            &torus,
            "the polyhedral method could not build a checked mesh",
        ),
    ] {
        psm_refuses_and_auto_takes_the_ism(&dir, input.to_str().unwrap(), note);
        std::fs::remove_file(dir.join("auto.ply")).unwrap();
    }
    std::fs::write(
        dir.join("alone.slc"),
        "SLC 0\nS 3\nv 4 z 0\n{\n0 0\n1 0\n1 1\n0 1\n}\nv 0 z 1\nv 4 z 2\n{\n0 0\n1 0\n1 1\n0 1\n}\n",
    )
    .unwrap();
    let (code, _, err) = run(
        &dir,
        &[
            "reconstruct",
            "alone.slc",
            "--method",
            "auto",
            "-o",
            "a.ply",
            "-q",
        ],
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("nothing to join"), "{err}");
    assert!(!err.contains("implicit method instead"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
