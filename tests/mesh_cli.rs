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
