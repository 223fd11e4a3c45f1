//! Hostile-input catalogue (issue 8), through the command line: a representative subset of the
//! malformed inputs given to `delone info` (and `reconstruct`, `check`). Each must end with exit
//! status 2 and exactly one line on stderr naming the file (and the line when there is one),
//! never a panic.

mod hostile_common;

use hostile_common::{Item, body, roi, rtstruct, square};
use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("delone-hostile-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// Runs `delone args…`, asserts exit 2 and a single stderr line without "panicked", and returns
/// that line.
fn fails(args: &[&std::ffi::OsStr]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_delone"))
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "not one stderr line: {stderr:?}");
    lines[0].to_string()
}

fn info(name: &str, bytes: &[u8]) -> String {
    let p = tmp(name, bytes);
    let line = fails(&["info".as_ref(), p.as_os_str()]);
    assert!(
        line.contains(name),
        "the message does not name the file: {line}"
    );
    line
}

#[test]
fn cli_empty_slc() {
    let l = info("empty.slc", b"");
    assert!(l.contains("empty.slc:1"), "{l}");
}

#[test]
fn cli_count_1e12() {
    let l = info("huge.slc", b"S 1000000000000\nv 3 z 0\n{ 0 0 1 0 0 1 }\n");
    assert!(
        l.contains("huge.slc:1") && l.contains("1000000000000"),
        "{l}"
    );
}

#[test]
fn cli_nan() {
    let l = info(
        "nan.slc",
        b"S 2\nv 3 z 0\n{\n0 0\n4 0\n0 4\n}\nv 3 z 1\n{\n0 0\nnan 0\n0 4\n}\n",
    );
    assert!(l.contains("nan.slc:11") && l.contains("contour 1"), "{l}");
}

#[test]
fn cli_bow_tie() {
    let l = info("bowtie.cnt", b"S 1\nv 4 z 0\n{\n0 0\n4 4\n4 0\n0 4\n}\n");
    assert!(l.contains("contour 0"), "{l}");
}

#[test]
fn cli_equal_z() {
    let l = info(
        "equalz.slc",
        b"S 2\nv 3 z 1\n{ 0 0 4 0 0 4 }\nv 3 z 1\n{ 0 0 4 0 0 4 }\n",
    );
    assert!(l.contains("equalz.slc:5"), "{l}");
}

#[test]
fn cli_not_utf8() {
    let l = info("binary.slc", b"S 1\nv 3 z 0\n{ 0 0 \xff 0 0 4 }\n");
    assert!(l.contains("binary.slc:3"), "{l}");
}

#[test]
fn cli_contour_junction() {
    let text = "1\n0 0 1 0\n5 5\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n0 1 1 0\n1 2 1 0\n2 3 1 0\n3 0 1 0\n1 4 1 0\n";
    let l = info("junction.contour", text.as_bytes());
    assert!(l.contains("junction.contour:5"), "{l}");
}

#[test]
fn cli_rt_missing_roi() {
    let p = tmp("rt.dcm", &rtstruct(&[body()]));
    let l = fails(&[
        "info".as_ref(),
        p.as_os_str(),
        "--roi".as_ref(),
        "Liver".as_ref(),
    ]);
    assert!(l.contains("Liver") && l.contains("Body"), "{l}");
}

#[test]
fn cli_rt_open_planar() {
    let r = roi(
        1,
        "Line",
        vec![Item::closed(&square(0.0)).with_type("OPEN_PLANAR")],
    );
    let p = tmp("open.dcm", &rtstruct(&[r]));
    let l = fails(&[
        "info".as_ref(),
        p.as_os_str(),
        "--roi".as_ref(),
        "Line".as_ref(),
    ]);
    assert!(l.contains("OPEN_PLANAR"), "{l}");
}

#[test]
fn cli_rt_garbage() {
    info("garbage.dcm", b"\x00\x01\x02 not a DICOM file");
}

#[test]
fn cli_unknown_extension() {
    info("contours.txt", b"S 1\n");
}

#[test]
fn cli_missing_file() {
    let l = fails(&["info".as_ref(), "/nonexistent/delone/none.slc".as_ref()]);
    assert!(l.contains("none.slc"), "{l}");
}

#[test]
fn cli_reconstruct_single_level() {
    let p = tmp("single.slc", b"S 1\nv 4 z 0\n{ 0 0 4 0 4 4 0 4 }\n");
    let out = p.with_extension("ply");
    fails(&[
        "reconstruct".as_ref(),
        p.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "-q".as_ref(),
    ]);
    assert!(!out.exists(), "a mesh was written for a refused input");
}

#[test]
fn cli_check_truncated_brep() {
    let b = include_str!("data/brep/thesis_example.brep");
    let cut = &b[..b.len() / 2];
    let p = tmp("cut.brep", cut.as_bytes());
    let l = fails(&["check".as_ref(), p.as_os_str()]);
    assert!(l.contains("cut.brep"), "{l}");
}

#[test]
fn cli_check_off_count_1e12() {
    let p = tmp("huge.off", b"OFF\n1000000000000 1 0\n0 0 0\n");
    let l = fails(&["check".as_ref(), p.as_os_str()]);
    assert!(l.contains("huge.off:2"), "{l}");
}
