//! Hostile-input catalogue (issue 8), through the command line: a representative subset of the
//! malformed inputs given to `delone info` (and `reconstruct`, `check`). Each must end with exit
//! status 2 and exactly one line on stderr naming the file (and the line when there is one),
//! never a panic.

mod hostile_common;

use hostile_common::{Item, body, roi, rtstruct, square};
use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("delone-hostile-cli-{}", std::process::id()));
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

/// Runs `delone args…` and asserts success (stderr in the message otherwise).
fn succeeds(args: &[&std::ffi::OsStr]) {
    let out = Command::new(env!("CARGO_BIN_EXE_delone"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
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
    let line = fails(&[
        "reconstruct".as_ref(),
        p.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "-q".as_ref(),
    ]);
    assert!(
        line.contains("single.slc") && line.contains("at least two levels"),
        "{line}"
    );
    assert!(!out.exists(), "a mesh was written for a refused input");
}

/// `--roi` on a format without ROIs would be ignored: it is refused, naming the file.
#[test]
fn cli_roi_on_slc_is_refused() {
    let p = tmp(
        "roi.slc",
        b"S 2\nv 4 z 0\n{ 0 0 4 0 4 4 0 4 }\nv 4 z 1\n{ 0 0 4 0 4 4 0 4 }\n",
    );
    for cmd in ["info", "reconstruct"] {
        let line = fails(&[
            cmd.as_ref(),
            p.as_os_str(),
            "--roi".as_ref(),
            "BODY".as_ref(),
        ]);
        assert!(
            line.contains("roi.slc") && line.contains("RT Structure Sets (.dcm) only"),
            "{cmd}: {line}"
        );
    }
}

/// `slice` writes only what `reconstruct` reads: two equal planes are refused before anything
/// is written, and so is an unbounded plane count; a plane missing the mesh is a level without
/// contours, which the reader takes (a plane the object does not meet).
#[test]
fn cli_slice_refuses_what_the_reader_would() {
    let mesh = tmp(
        "slice_tet.off",
        b"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
    );
    let out = mesh.with_file_name("slice_out.slc");
    let _ = std::fs::remove_file(&out);
    let line = fails(&[
        "slice".as_ref(),
        mesh.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--z".as_ref(),
        "0.25,0.25".as_ref(),
    ]);
    assert!(
        line.contains("slice_tet.off") && line.contains("not valid contours"),
        "{line}"
    );
    assert!(!out.exists(), "a refused slicing was written");
    succeeds(&[
        "slice".as_ref(),
        mesh.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--z".as_ref(),
        "0.25,2".as_ref(),
    ]);
    succeeds(&["info".as_ref(), out.as_os_str()]);
    let line = fails(&[
        "slice".as_ref(),
        mesh.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--planes".as_ref(),
        "4000000000".as_ref(),
    ]);
    assert!(line.contains("more than"), "{line}");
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

/// The rest of the text-reader catalogue through `delone info`: each input (file name,
/// bytes, the `file:line` the one stderr line must contain) ends with exit status 2 and one
/// line naming the file and the line of the defect.
#[test]
fn cli_catalogue_text_inputs() {
    let tri = "SLC 0\nS 2\nv 3 z 0\n{\n0 0\n4 0\n0 4\n}\n";
    let second = |z: &str, pts: &str| format!("{tri}v 3 z {z}\n{{\n{pts}\n}}\n");
    let cases: Vec<(&str, String, &str)> = vec![
        ("blank.slc", "\n\n  \n".into(), ":3"),
        ("header.slc", "SLC 0\n".into(), ":1"),
        (
            "cut.slc",
            "SLC 0\nS 1\nv 3 z 0\n{\n0 0\n1 0\n0".into(),
            ":7",
        ),
        (
            "vcount.slc",
            "S 1\nv 1000000000000 z 0\n{ 0 0 }\n".into(),
            ":2",
        ),
        ("u64.slc", "S 99999999999999999999999\n".into(), ":1"),
        ("neg.slc", "S -1\n".into(), ":1"),
        (
            "more.slc",
            "S 1\nv 3 z 0\n{ 0 0 4 0 0 4 4 4 }\n".into(),
            ":3",
        ),
        ("fewer.slc", "S 1\nv 4 z 0\n{ 0 0 4 0 0 4 }\n".into(), ":3"),
        ("mode2.slc", "SLC 2\nS 1\n".into(), ":1"),
        ("badnum.slc", second("1", "0 0\n4 x\n0 4"), ":12"),
        ("inf.slc", second("1", "0 0\ninf 0\n0 4"), ":12"),
        ("minf.slc", second("1", "0 0\n-inf 0\n0 4"), ":12"),
        ("big.slc", second("1", "0 0\n1e308 0\n0 4"), ":12"),
        ("sub.slc", second("1", "0 0\n5e-324 0\n0 4"), ":12"),
        // A NaN level z is refused at its line (before sorting, which put it last).
        (
            "nanz.slc",
            second("nan", "0 0\n4 0\n0 4"),
            ":9: coordinate NaN",
        ),
        ("two.slc", "S 1\nv 2 z 0\n{\n0 0\n4 0\n}\n".into(), ":"),
        (
            "collinear.slc",
            "S 1\nv 3 z 0\n{\n0 0\n1 0\n2 0\n}\n".into(),
            ":",
        ),
        ("contour_empty.contour", String::new(), ":1"),
        ("contour_planes.contour", "1000000000000\n".into(), ":1"),
    ];
    for (name, text, at) in cases {
        let l = info(name, text.as_bytes());
        assert!(l.contains(&format!("{name}{at}")), "{name}: {l}");
    }
}

/// The RT Structure Set catalogue through `delone info --roi`: exit 2, one line naming the
/// file and what is wrong.
#[test]
fn cli_catalogue_rtstruct_inputs() {
    use dicom_core::VR;
    let cases: Vec<(&str, Vec<Item>, &str)> = vec![
        (
            "point.dcm",
            vec![Item::closed(&square(0.0)).with_type("POINT")],
            "POINT",
        ),
        (
            "declared.dcm",
            vec![Item::closed(&square(0.0)).with_declared("5")],
            "contour 0",
        ),
        (
            "triples.dcm",
            vec![Item::closed(&square(0.0)).with_data(VR::DS, "0\\0\\0\\4")],
            "contour 0",
        ),
        (
            "vr.dcm",
            vec![Item::closed(&square(0.0)).with_data(VR::LO, "a\\b\\c")],
            "contour 0",
        ),
        (
            "zvary.dcm",
            vec![Item::closed(&[
                [0.0, 0.0, 0.0],
                [4.0, 0.0, 0.0],
                [4.0, 4.0, 1.0],
            ])],
            "contour 0",
        ),
        ("empty.dcm", vec![], "Body"),
    ];
    for (name, items, want) in cases {
        let p = tmp(name, &rtstruct(&[roi(1, "Body", items)]));
        let l = fails(&[
            "info".as_ref(),
            p.as_os_str(),
            "--roi".as_ref(),
            "Body".as_ref(),
        ]);
        assert!(l.contains(name) && l.contains(want), "{name}: {l}");
    }
    // A corrupted element length (fuzz regression): refused before allocating.
    let l = info(
        "length.dcm",
        &[
            0x08, 0x00, 0x16, 0x00, b'O', b'B', 0x00, 0x00, 0xF0, 0xFF, 0xFF, 0xFF,
        ],
    );
    assert!(l.contains("4294967280"), "{l}");
}

/// Standard output closed or full (`> /dev/full`) is a one-line error with exit status 2 for
/// `check` (text and `--json`) and `reconstruct`, not a panic; so is standard error full too
/// (the message is lost, the status stays).
#[test]
fn cli_stdout_full_is_an_error_not_a_panic() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        panic!("/dev/full is needed (Linux)");
    };
    let mesh = tmp(
        "tet.off",
        b"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
    );
    let out_dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("delone-hostile-cli-{}", std::process::id()));
    let runs: [Vec<&std::ffi::OsStr>; 3] = [
        vec!["check".as_ref(), mesh.as_os_str()],
        vec!["check".as_ref(), "--json".as_ref(), mesh.as_os_str()],
        vec!["reconstruct".as_ref(), "-o".as_ref(), "knot.ply".as_ref()],
    ];
    for args in &runs {
        let out = Command::new(env!("CARGO_BIN_EXE_delone"))
            .args(args)
            .current_dir(&out_dir)
            .stdout(full.try_clone().unwrap())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(
            stderr.contains("cannot write to standard output"),
            "{args:?}: {stderr}"
        );
        let both = Command::new(env!("CARGO_BIN_EXE_delone"))
            .args(args)
            .current_dir(&out_dir)
            .stdout(full.try_clone().unwrap())
            .stderr(full.try_clone().unwrap())
            .status()
            .unwrap();
        assert_eq!(both.code(), Some(2), "{args:?}");
    }
}

/// A coordinate written with a non-zero digit that rounds to 0 in f64 (`1e-400`) is refused
/// at its line, not read as 0; an exact `0e5` or `-0.0` is a zero like any other.
#[test]
fn cli_underflowing_coordinate_is_refused() {
    let line = info(
        "underflow.slc",
        b"S 2\nv 4 z 0\n{ 0 0 4 0 4 4 0 4 }\nv 4 z 1\n{ 0 0\n4 1e-400\n4 4 0 4 }\n",
    );
    assert!(
        line.contains("underflow.slc:6") && line.contains("too small for a double"),
        "{line}"
    );
    let p = tmp(
        "zeros.slc",
        b"S 2\nv 4 z 0\n{ 0e5 -0.0 4 0 4 4 0 4 }\nv 4 z 1\n{ 0 0 4 0 4 4 0 4 }\n",
    );
    succeeds(&["info".as_ref(), p.as_os_str()]);
    // A count that is not an integer is not a number for its grammar, not "too small".
    let line = info("count.slc", b"SLC 0\nS 0.0\n");
    assert!(
        line.contains("not a number") && !line.contains("too small"),
        "{line}"
    );
}

/// Two SLC 1 slices on one plane are not merged into one level (which made the small square a
/// hole of the large one without a word): the PSM refuses them as SLC 0 refuses equal z, and
/// the ISM, which takes sections as they are, still reads them.
#[test]
fn cli_two_slc1_slices_on_one_plane_are_not_merged() {
    let p = tmp(
        "same_plane.slc",
        b"SLC 1\nS 3\nv 4\no 0 0 0\nn 0 0 1\n{0 0 0 10 0 0 10 10 0 0 10 0}\n\
          v 4\no 0 0 0\nn 0 0 1\n{4 4 0 6 4 0 6 6 0 4 6 0}\n\
          v 4\no 0 0 1\nn 0 0 1\n{0 0 1 10 0 1 10 10 1 0 10 1}\n",
    );
    let line = fails(&["reconstruct".as_ref(), p.as_os_str(), "-q".as_ref()]);
    assert!(
        line.contains("same_plane.slc") && line.contains("two levels on the plane z = 0"),
        "{line}"
    );
    let out = p.with_file_name("same_plane_ism.ply");
    succeeds(&[
        "reconstruct".as_ref(),
        p.as_os_str(),
        "--method".as_ref(),
        "ism".as_ref(),
        "-q".as_ref(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
}

/// Files with lone CR line endings (old Mac) name the right line in errors (they all said
/// line 1): the second slice's contour has a stray number on line 6.
#[test]
fn cli_cr_only_line_endings_name_the_line() {
    let line = info(
        "cr.slc",
        b"SLC 0\rS 2\rv 4 z 0\r{0 0 1 0 1 1 0 1}\rv 4 z 1\r{0 0 1 0 1 1 1 0 1}\r",
    );
    assert!(line.contains("cr.slc:6:"), "{line}");
}

/// A keyhole contour (a square with a square hole as one polygon, on three levels): the run
/// refuses it in one line naming file, line, contour and the cut, and points to the option;
/// with `--fix-repeated` it is split, noted, and reconstructed as the torus it is.
#[test]
fn keyhole_contours_are_named_then_split_on_request() {
    let ring = "10 5 10 10 0 10 0 0 10 0 10 5 7 5 7 3 3 3 3 7 7 7 7 5";
    let slc = format!(
        "SLC 0\nS 3\nv 12 z 0\n{{ {ring} }}\nv 12 z 1\n{{ {ring} }}\nv 12 z 2\n{{ {ring} }}\n"
    );
    let p = tmp("keyhole.slc", slc.as_bytes());
    let out = p.with_extension("ply");
    let line = fails(&[
        "reconstruct".as_ref(),
        p.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert!(
        line.contains("keyhole.slc:4: contour 0: level 0:")
            && line.contains("edges 5 and 11 run along the same segment")
            && line.contains("fix-repeated"),
        "{line}"
    );
    let run = Command::new(env!("CARGO_BIN_EXE_delone"))
        .args([
            "reconstruct".as_ref(),
            p.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ])
        .arg("--fix-repeated")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert_eq!(
        stderr
            .matches("keyhole contour split at 1 zero-width cut(s)")
            .count(),
        3,
        "{stderr}"
    );
    let mesh = delone::io::mesh_formats::read_mesh(&out).unwrap();
    let report = delone::mesh::check(&mesh);
    assert!(report.is_ok(), "{report}");
    let genus: Vec<Option<u32>> = report.components.iter().map(|c| c.genus).collect();
    assert_eq!(genus, [Some(1)], "a square ring extruded is a torus");
}
