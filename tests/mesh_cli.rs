//! `delone check` and `delone slice` as a user runs them.

use std::path::PathBuf;
use std::process::Command;

fn data(rel: &str) -> PathBuf {
    PathBuf::from(format!("{}/tests/data/{rel}", env!("CARGO_MANIFEST_DIR")))
}

fn delone(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_delone"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn check_agrees_with_the_expected_values_on_the_shared_meshes() {
    for (name, v, e, f, genus) in [
        ("meshes/sphere966.off", 926, 2772, 1848, 0),
        ("meshes/knot1.off", 3200, 9600, 6400, 1),
        ("meshes/bunny.obj", 1839, 5511, 3674, 0),
    ] {
        let p = data(name);
        let (code, out, err) = delone(&["check", p.to_str().unwrap(), "--json"]);
        assert_eq!(code, 0, "{name}: {out}{err}");
        let j: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(j["ok"], true);
        assert_eq!(j["vertex_count"], v);
        assert_eq!(j["edge_count"], e);
        assert_eq!(j["face_count"], f);
        assert_eq!(j["components"][0]["genus"], genus);
        let (code, out, _) = delone(&["check", p.to_str().unwrap()]);
        assert_eq!(code, 0);
        assert!(
            out.contains(&format!("genus {genus}")) && out.contains("OK"),
            "{out}"
        );
    }
}

#[test]
fn check_exits_1_on_an_open_shell_and_2_on_a_bad_file() {
    let p = data("brep/thesis_example.brep");
    let (code, out, _) = delone(&["check", p.to_str().unwrap()]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("16 boundary edges"), "{out}");

    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("delone-mesh-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.off");
    std::fs::write(&bad, "OFF\n3 1 0\n0 0 0\n1 0 0\n").unwrap();
    let (code, out, err) = delone(&["check", bad.to_str().unwrap()]);
    assert_eq!(code, 2, "{out}{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("bad.off") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn slice_writes_one_contour_per_plane_of_the_sphere() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("delone-mesh-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("sphere.slc");
    let p = data("meshes/sphere966.off");
    let (code, _, err) = delone(&[
        "slice",
        p.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--planes",
        "5",
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("SLC 0\nS 5\n"));
    assert_eq!(text.matches('{').count(), 5);

    let vz = "-9.59493"; // a vertex z value of the sphere
    let (code, _, err) = delone(&[
        "slice",
        p.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--z",
        &format!("1.5,{vz}"),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("passes through vertex"), "{err}");
}

/// `slice --axis x` and `--axis y`: the knot cut by 30 planes x = const (y = const) is written
/// as SLC 1, every point on its plane (the coordinate along the axis equal to the plane's
/// origin), the normal the axis; `reconstruct` gives a genus-1 mesh in the knot's own frame,
/// within one plane spacing of the knot (symmetric Hausdorff distance) and within 5 % of its
/// volume.
#[test]
fn slice_along_x_and_y_reconstructs_in_the_mesh_frame() {
    use delone::io::mesh_formats::read_mesh;
    use delone::mesh::{check, hausdorff};
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("delone-mesh-cli-axis-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = data("meshes/knot1.off");
    let knot = read_mesh(&p).unwrap();
    for (axis, k) in [("x", 0usize), ("y", 1usize)] {
        let slc = dir.join(format!("knot_{axis}.slc"));
        let ply = dir.join(format!("knot_{axis}.ply"));
        let (code, _, err) = delone(&[
            "slice",
            p.to_str().unwrap(),
            "--axis",
            axis,
            "--planes",
            "30",
            "-o",
            slc.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{axis}: {err}");
        let text = std::fs::read_to_string(&slc).unwrap();
        assert!(text.starts_with("SLC 1\nS 30\n"), "{axis}");
        let coord =
            |l: &str, i: usize| -> f64 { l.split_whitespace().nth(i).unwrap().parse().unwrap() };
        let mut plane = f64::NAN;
        let mut points = 0;
        let mut input: Vec<[f64; 3]> = Vec::new();
        for l in text.lines() {
            if l.starts_with("o ") {
                plane = coord(l, 1 + k);
            } else if l.starts_with("n ") {
                let n: Vec<f64> = (1..4).map(|i| coord(l, i)).collect();
                let mut e = vec![0.0; 3];
                e[k] = 1.0;
                assert_eq!(n, e, "{axis}: {l}");
            } else if l.split_whitespace().count() == 3 && !l.starts_with('v') {
                assert_eq!(coord(l, k), plane, "{axis}: {l}");
                input.push([coord(l, 0), coord(l, 1), coord(l, 2)]);
                points += 1;
            }
        }
        assert!(points > 1000, "{axis}: {points}");
        // A plane beside the knot: SLC 1 has no empty section, and the error names the plane.
        let (code, _, err) = delone(&[
            "slice",
            p.to_str().unwrap(),
            "--axis",
            axis,
            "--z=0,100",
            "-o",
            dir.join("miss.slc").to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{axis}: {err}");
        assert!(
            err.contains(&format!("the plane {axis} = 100 misses the mesh")),
            "{err}"
        );
        // A plane through a vertex: the error names the axis chosen, not the turned frame's z.
        let v = knot.vertices[0];
        let at = [v.x, v.y, v.z][k];
        let (code, _, err) = delone(&[
            "slice",
            p.to_str().unwrap(),
            "--axis",
            axis,
            &format!("--z={at:?}"),
            "-o",
            dir.join("through.slc").to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{axis}: {err}");
        assert!(
            err.contains(&format!("plane {axis} = {at:?} passes through vertex"))
                && err.contains(&format!("vertex {axis} values")),
            "{err}"
        );
        let (code, _, err) = delone(&[
            "reconstruct",
            slc.to_str().unwrap(),
            "-q",
            "-o",
            ply.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{axis}: {err}");
        let mesh = read_mesh(&ply).unwrap();
        let report = check(&mesh);
        assert!(report.is_ok(), "{axis}: {report:?}");
        let genus: u32 = report
            .components
            .iter()
            .map(|c| c.genus.unwrap_or(99))
            .sum();
        // Turned to z = const and back exactly: every input point is a mesh vertex, bit for bit
        // (up to the sign of a zero: `+ 0.0` maps −0 to +0).
        let bits = |p: [f64; 3]| p.map(|c| (c + 0.0).to_bits());
        let vertices: std::collections::HashSet<[u64; 3]> = mesh
            .vertices
            .iter()
            .map(|p| bits([p.x, p.y, p.z]))
            .collect();
        for q in &input {
            assert!(
                vertices.contains(&bits(*q)),
                "{axis}: input point {q:?} is not a mesh vertex"
            );
        }
        assert_eq!(genus, 1, "{axis}");
        let along = |q: &delone::predicates::Point3| [q.x, q.y, q.z][k];
        let (lo, hi) = knot
            .vertices
            .iter()
            .map(along)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let spacing = (hi - lo) / 31.0;
        // As in psm_real: the end caps sit one spacing from the knot's extremes, so the
        // distance equals the spacing there; 1e-9 absorbs the rounding of the measurements.
        let h = hausdorff(&knot, &mesh, 20_000).max();
        assert!(
            h <= spacing * (1.0 + 1e-9),
            "{axis}: Hausdorff {h} > spacing {spacing}"
        );
        let (v0, v1) = (knot.signed_volume(), mesh.signed_volume());
        assert!((v1 - v0).abs() <= 0.05 * v0, "{axis}: volume {v1} vs {v0}");
    }
}
