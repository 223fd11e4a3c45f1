//! `delone render` and the reconstruct preview: the PNG decodes (png crate) with the requested
//! size; the bundled sphere (tests/data/meshes/sphere966.off, radius 10, provenance in the
//! README there) covers the fraction of the pixels that the renderer's framing rule predicts
//! (src/render docs, as in tests/render.rs); the header reports the check; errors are one line
//! with exit status 2.

use delone::cli::preview::{HEADER_HEIGHT, write_preview};
use delone::io::mesh_formats::read_mesh;
use delone::mesh::check;
use delone::render::{BACKGROUND, CAPTION_HEIGHT, MARGIN};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::Command;

const SPHERE: &str = "tests/data/meshes/sphere966.off";

fn tmp(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join(name)
}

fn delone(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_delone"))
        .args(args)
        .output()
        .expect("run delone")
}

/// Decodes an 8-bit RGB PNG: (width, height, pixels).
fn decode(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let f = std::fs::File::open(path).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(f))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let n = (info.width * info.height) as usize;
    let px = buf[..3 * n].chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    (info.width, info.height, px)
}

/// The number of (V, F) declared in an OFF file's header, read here without the crate.
fn off_counts(path: &str) -> (usize, usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'));
    assert_eq!(lines.next(), Some("OFF"));
    let c: Vec<usize> = lines
        .next()
        .unwrap()
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    (c[0], c[1])
}

#[test]
fn sphere_covers_the_predicted_fraction() {
    for (views, panel) in [(3u32, 300u32), (1, 320)] {
        let out = tmp(&format!("sphere{views}.png"));
        let (w, h) = (views * panel, panel + CAPTION_HEIGHT);
        let o = delone(&[
            "render",
            SPHERE,
            "-o",
            out.to_str().unwrap(),
            "--views",
            &views.to_string(),
            "--width",
            &w.to_string(),
            "--height",
            &h.to_string(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (dw, dh, px) = decode(&out);
        assert_eq!((dw, dh), (w, h));
        // Count the drawing area only: not the header rows, not the caption strip.
        let mut covered = 0usize;
        for y in HEADER_HEIGHT..(h - CAPTION_HEIGHT) {
            for x in 0..w {
                if px[(y * w + x) as usize] != BACKGROUND {
                    covered += 1;
                }
            }
        }
        // Framing rule: the projected bounding box (the sphere's extent, 20 in every
        // direction) is scaled to the square panel minus the margins: a disc of radius
        // (1 − 2·MARGIN)·panel / 2 per view. The header rows lie in the top margin.
        let radius = (1.0 - 2.0 * MARGIN) * panel as f64 / 2.0;
        assert!((panel as f64 / 2.0 - radius) > HEADER_HEIGHT as f64);
        let expected = views as f64 * PI * radius * radius;
        let ratio = covered as f64 / expected;
        assert!(
            (ratio - 1.0).abs() < 0.03,
            "views {views}: covered {covered}, expected {expected:.0} (ratio {ratio:.4})"
        );
        // The header and the captions are written.
        let header = (0..HEADER_HEIGHT * w)
            .filter(|&i| px[i as usize] != BACKGROUND)
            .count();
        assert!(header > 100, "header text drawn");
        let caption = ((h - CAPTION_HEIGHT) * w..h * w)
            .filter(|&i| px[i as usize] != BACKGROUND)
            .count();
        assert!(caption > 50 * views as usize, "captions drawn");
    }
}

#[test]
fn default_size_and_summary_line() {
    let out = tmp("sphere_default.png");
    let o = delone(&["render", SPHERE, "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (w, h, _) = decode(&out);
    assert_eq!((w, h), (1200, 400));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let (v, f) = off_counts(SPHERE);
    assert!(stdout.contains(&format!("V {v} F {f}")), "{stdout}");
    assert!(stdout.contains("1 component, genus 0"), "{stdout}");
    assert!(stdout.contains("check OK"), "{stdout}");
}

#[test]
fn an_open_mesh_is_drawn_with_its_defect() {
    // A tetrahedron with one face missing: three boundary edges.
    let input = tmp("open_tet.off");
    std::fs::write(
        &input,
        "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n",
    )
    .unwrap();
    let out = tmp("open_tet.png");
    let o = delone(&[
        "render",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--views",
        "4",
        "--width",
        "800",
        "--height",
        "240",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("NOT OK: 3 boundary edges"), "{stdout}");
    let (w, h, px) = decode(&out);
    assert_eq!((w, h), (800, 240));
    // Seen through the hole, back faces are red somewhere.
    assert!(px.iter().any(|p| p[0] > 150 && p[1] < 100 && p[2] < 100));
}

#[test]
fn errors_are_one_line_with_exit_status_2() {
    let out = tmp("err.png");
    let out = out.to_str().unwrap();
    let bad = tmp("bad.off");
    std::fs::write(&bad, "OFF\n3 1 0\n0 0 0\n1 0 0\n").unwrap();
    for args in [
        vec!["render", "tests/data/meshes/no_such.off", "-o", out],
        vec!["render", bad.to_str().unwrap(), "-o", out],
        vec!["render", SPHERE, "-o", out, "--views", "0"],
        vec!["render", SPHERE, "-o", out, "--views", "9"],
        vec!["render", SPHERE, "-o", out, "--width", "8"],
        vec!["render", SPHERE, "-o", "/nonexistent_dir/x.png"],
    ] {
        let o = delone(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("delone: error:"), "{err}");
    }
}

#[test]
fn preview_writes_the_default_picture() {
    let mesh = read_mesh(SPHERE).unwrap();
    let report = check(&mesh);
    let out = tmp("preview.png");
    write_preview(&mesh, &report, &out).unwrap();
    let (w, h, px) = decode(&out);
    assert_eq!((w, h), (1200, 400));
    // Three discs of radius (1 − 2·MARGIN)·376/2 (the panels are 400 × 376).
    let r = (1.0 - 2.0 * MARGIN) * (400 - CAPTION_HEIGHT) as f64 / 2.0;
    let covered = (HEADER_HEIGHT * w..(h - CAPTION_HEIGHT) * w)
        .filter(|&i| px[i as usize] != BACKGROUND)
        .count();
    let ratio = covered as f64 / (3.0 * PI * r * r);
    assert!((ratio - 1.0).abs() < 0.03, "ratio {ratio:.4}");
    assert!(write_preview(&mesh, &report, Path::new("/nonexistent_dir/p.png")).is_err());
}
