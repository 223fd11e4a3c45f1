//! `delone reconstruct --method ism` on the shared non-parallel inputs (`.contour`) and the
//! SLC 1 fixtures: the written mesh passes `mesh::check`, the stats JSON has the promised
//! fields, and bad input is one error line with exit status 2.

mod ism_common;

use ism_common::*;
use std::process::Command;

fn run(input: &str, extra: &[&str]) -> (std::path::PathBuf, serde_json::Value) {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("delone-ism-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let name = std::path::Path::new(input)
        .file_name()
        .unwrap()
        .to_string_lossy();
    // The options are part of the name: two tests may run the same input with different
    // options at the same time (ringc.contour, dense and scalable).
    let stem = std::iter::once(name.replace('.', "_"))
        .chain(
            extra
                .iter()
                .map(|a| a.trim_start_matches('-').replace('.', "_")),
        )
        .collect::<Vec<_>>()
        .join("_");
    let out = dir.join(format!("{stem}.off"));
    let stats = dir.join(format!("{stem}.json"));
    let st = Command::new(env!("CARGO_BIN_EXE_delone"))
        .arg("reconstruct")
        .arg(data(input))
        .args(["--method", "ism", "--quiet", "-o"])
        .arg(&out)
        .arg("--stats")
        .arg(&stats)
        .args(extra)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{input}: {}",
        String::from_utf8_lossy(&st.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    (out, json)
}

fn check_run(input: &str, extra: &[&str]) -> serde_json::Value {
    let (out, json) = run(input, extra);
    let mesh = read_mesh(&out);
    let rep = assert_checked(&mesh, input);
    assert_eq!(json["method"], "ism");
    let scalable = extra.windows(2).any(|w| w == ["--solver", "scalable"]);
    assert_eq!(
        json["solver"],
        if scalable {
            "scalable-pou"
        } else {
            "dense-lblt"
        }
    );
    // The partition of unity's pieces are reported on the scalable path only.
    assert_eq!(json["partition_of_unity"].is_null(), !scalable);
    let residual = json["residual"].as_f64().unwrap();
    assert!(residual <= 1e-8, "{input}: residual {residual}");
    assert_eq!(
        json["output_size"]["triangles"].as_u64().unwrap() as usize,
        mesh.triangles.len()
    );
    assert_eq!(
        json["output_size"]["components"].as_u64().unwrap() as usize,
        rep.components.len()
    );
    for k in ["constraints", "solve", "polygonise", "check", "write"] {
        assert!(json["seconds"][k].as_f64().is_some(), "seconds.{k}");
    }
    println!(
        "{input}: {} constraints, residual {residual:.3e}, {} triangles, {} shell(s), seconds {}",
        json["constraints"]["total"],
        mesh.triangles.len(),
        rep.components.len(),
        json["seconds"]
    );
    json
}

#[test]
fn bermano_contour() {
    let j = check_run("Bermano.contour", &[]);
    assert_eq!(j["sections"], 5);
    assert_eq!(j["input_vertices"], 349);
}

#[test]
fn ringc_contour() {
    let j = check_run("ringc.contour", &[]);
    assert_eq!(j["sections"], 4);
    // The file holds 280 vertices over several material labels; the reader takes the curves
    // bounding one material (io::read::ReadOptions::material), one contour per plane.
    assert_eq!(j["contours"], 4);
    let n = j["input_vertices"].as_u64().unwrap();
    assert!(n > 0 && n < 280, "{n}");
}

/// The shared SLC 1 file (`tests/data/slc`, provenance there): two triangles on z = 0 and
/// z = 0.5, one of them going on to z = 1 and z = 2, so two separate objects.
#[test]
fn blibli_non_parallele_slc1() {
    let j = check_run("../slc/blibli_non_parallele.slc", &[]);
    assert_eq!(j["sections"], 4);
    assert_eq!(j["contours"], 6);
    assert_eq!(j["input_vertices"], 20);
    assert_eq!(j["output_size"]["components"], 2);
}

#[test]
fn ringc_contour_on_the_scalable_path() {
    let j = check_run("ringc.contour", &["--solver", "scalable"]);
    assert!(j["partition_of_unity"]["pieces"].as_u64().unwrap() >= 1);
}

#[test]
fn tamarind_slc1_with_cell_option() {
    let j = check_run("tamarind.slc", &["--cell", "0.4"]);
    assert_eq!(j["lattice"]["cell"], 0.4);
}

#[test]
fn bad_input_is_one_line_exit_2() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("delone-ism-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.slc");
    std::fs::write(
        &bad,
        "SLC 1\nS 1\nv 3\no 0 0 0\nn 0 0 1\n{\n0 0 0\n1 0 x\n}\n",
    )
    .unwrap();
    let st = Command::new(env!("CARGO_BIN_EXE_delone"))
        .args(["reconstruct", "--method", "ism", "--quiet"])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(2));
    let err = String::from_utf8_lossy(&st.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("bad.slc") && err.contains('8'),
        "names file and line: {err}"
    );
}
