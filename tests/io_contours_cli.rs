//! `delone info` on every shared contour file (counts independently verified by
//! `tests/data/verify_counts.py`), and its one-line errors with exit status 2.

use std::path::{Path, PathBuf};
use std::process::Command;

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

fn info(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_delone"))
        .arg("info")
        .args(args)
        .output()
        .expect("run delone");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn info_json(args: &[&str]) -> serde_json::Value {
    let mut a = args.to_vec();
    a.push("--json");
    let (code, out, err) = info(&a);
    assert_eq!(code, 0, "stderr: {err}");
    serde_json::from_str(&out).expect("valid JSON")
}

#[test]
fn info_on_every_shared_file() {
    for rel in [
        "slc/pelvis1_2_3.slc",
        "slc/blibli_parallele.slc",
        "slc/blibli_non_parallele.slc",
        "contour/Bermano.contour",
        "contour/ringc.contour",
        "rtstruct/dicompyler_rtss.dcm",
        "rtstruct/pydicom_rtstruct.dcm",
    ] {
        let p = data(rel);
        let (code, out, err) = info(&[p.to_str().unwrap()]);
        assert_eq!(code, 0, "{rel}: {err}");
        assert!(!out.is_empty(), "{rel}");
    }
}

#[test]
fn info_counts_pelvis() {
    let p = data("slc/pelvis1_2_3.slc");
    let j = info_json(&[p.to_str().unwrap()]);
    assert_eq!(j["levels"], 4);
    assert_eq!(j["contours"], 13);
    assert_eq!(j["points"], 62 + 60 + 69 + 78);
    assert_eq!(j["branching_changes"], 1);
    assert_eq!(j["parallel"], true);
    let per: Vec<u64> = j["per_level"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["contours"].as_u64().unwrap())
        .collect();
    assert_eq!(per, vec![1, 4, 4, 4]);
}

#[test]
fn info_counts_contour_files() {
    let p = data("contour/Bermano.contour");
    let j = info_json(&[p.to_str().unwrap()]);
    assert_eq!(
        (j["levels"].as_u64(), j["points"].as_u64()),
        (Some(5), Some(349))
    );
    assert_eq!(j["parallel"], false);
    let p = data("contour/ringc.contour");
    let j = info_json(&[p.to_str().unwrap()]);
    assert_eq!(j["levels"], 4);
    assert_eq!(j["points"], 29 + 29 + 32 + 32);
    assert_eq!(j["materials"], serde_json::json!([0, 1, 2]));
}

#[test]
fn info_lists_rois_and_reads_one() {
    let p = data("rtstruct/dicompyler_rtss.dcm");
    let ps = p.to_str().unwrap();
    let j = info_json(&[ps]);
    let rois = j["rois"].as_array().unwrap();
    assert_eq!(rois.len(), 10);
    let lung = rois.iter().find(|r| r["name"] == "Lt Lung").unwrap();
    assert_eq!(
        (lung["contours"].as_u64(), lung["points"].as_u64()),
        (Some(165), Some(19956))
    );
    let j = info_json(&[ps, "--roi", "Lt Lung"]);
    assert_eq!(j["contours"], 165);
    assert_eq!(j["points"], 19956);
    assert_eq!(j["levels"], 80);
    assert_eq!(j["holes"], 77);
    assert_eq!(j["max_depth"], 1);
    assert_eq!(j["max_contours_per_level"], 7);
    assert_eq!(j["branching_changes"], 10);
    assert_eq!(j["contour_count_changes"], 36);
    let j = info_json(&[ps, "--roi", "BODY"]);
    assert_eq!(
        (j["contours"].as_u64(), j["points"].as_u64()),
        (Some(141), Some(51846))
    );
    assert_eq!(j["holes"], 2);
    // The bare data set; repeated closing points removed and listed.
    let p = data("rtstruct/pydicom_rtstruct.dcm");
    let j = info_json(&[p.to_str().unwrap(), "--roi", "patient"]);
    assert_eq!(j["contours"], 3);
    assert_eq!(j["points_read"], 17);
    assert_eq!(j["repairs"].as_array().unwrap().len(), 3);
}

#[test]
fn info_errors_are_one_line_exit_2() {
    let rt = data("rtstruct/dicompyler_rtss.dcm");
    let pyd = data("rtstruct/pydicom_rtstruct.dcm");
    let cases: Vec<Vec<String>> = vec![
        vec!["/nonexistent/file.slc".into()],
        vec![rt.to_str().unwrap().into(), "--roi".into(), "Liver".into()],
        vec![rt.to_str().unwrap().into(), "--roi".into(), "Areola".into()],
        vec![
            pyd.to_str().unwrap().into(),
            "--roi".into(),
            "Isocenter 1".into(),
        ],
        vec![data("slc/README.md").to_str().unwrap().into()],
    ];
    for c in cases {
        let args: Vec<&str> = c.iter().map(|s| s.as_str()).collect();
        let (code, out, err) = info(&args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("delone: error: "), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}
