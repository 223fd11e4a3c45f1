//! The renderer: PNG output decodes with the requested size, and a rendered sphere covers the
//! fraction of the pixels that the framing rule (src/render docs) predicts.

use delone::mesh::TriMesh;
use delone::predicates::Point3;
use delone::render::{CAPTION_HEIGHT, MARGIN, RenderOptions, render};
use std::f64::consts::PI;

/// A UV sphere of radius `r` (rings × segments), outward oriented.
fn uv_sphere(r: f64, rings: usize, segs: usize) -> TriMesh {
    let mut m = TriMesh::default();
    m.vertices.push(Point3::new(0.0, 0.0, r));
    for i in 1..rings {
        let th = PI * i as f64 / rings as f64;
        for j in 0..segs {
            let ph = 2.0 * PI * j as f64 / segs as f64;
            m.vertices.push(Point3::new(
                r * th.sin() * ph.cos(),
                r * th.sin() * ph.sin(),
                r * th.cos(),
            ));
        }
    }
    m.vertices.push(Point3::new(0.0, 0.0, -r));
    let south = (m.vertices.len() - 1) as u32;
    let id = |i: usize, j: usize| (1 + (i - 1) * segs + j % segs) as u32;
    for j in 0..segs {
        m.triangles.push([0, id(1, j), id(1, j + 1)]);
        m.triangles
            .push([south, id(rings - 1, j + 1), id(rings - 1, j)]);
    }
    for i in 1..rings - 1 {
        for j in 0..segs {
            let (a, b, c, d) = (id(i, j), id(i, j + 1), id(i + 1, j), id(i + 1, j + 1));
            m.triangles.push([a, c, d]);
            m.triangles.push([a, d, b]);
        }
    }
    m
}

#[test]
fn sphere_covers_the_predicted_fraction() {
    let mesh = uv_sphere(3.0, 64, 128);
    for views in [1usize, 3] {
        let opts = RenderOptions {
            width: 300 * views as u32,
            height: 300 + CAPTION_HEIGHT,
            views: delone::render::DEFAULT_VIEWS[..views].to_vec(),
            outlines: false,
            caption: String::new(),
        };
        let img = render(&mesh, &opts).unwrap();
        // Count only the drawing area (not the caption strip).
        let mut covered = 0usize;
        for y in 0..(img.height - CAPTION_HEIGHT) {
            for x in 0..img.width {
                if img.pixels[(y * img.width + x) as usize] != delone::render::BACKGROUND {
                    covered += 1;
                }
            }
        }
        // Framing rule: the projected bounding box (side 2r) is scaled to the panel minus the
        // margins, so the disc's radius in pixels is (1 - 2·MARGIN)·300 / 2.
        let radius = (1.0 - 2.0 * MARGIN) * 300.0 / 2.0;
        let expected = views as f64 * PI * radius * radius;
        let ratio = covered as f64 / expected;
        assert!(
            (ratio - 1.0).abs() < 0.03,
            "views {views}: covered {covered}, expected {expected:.0} (ratio {ratio:.4})"
        );
    }
}

#[test]
fn png_decodes_with_requested_size() {
    let mesh = uv_sphere(1.0, 8, 16);
    let opts = RenderOptions {
        width: 450,
        height: 200,
        caption: "V 114 F 224".into(),
        outlines: true,
        ..RenderOptions::default()
    };
    let img = render(&mesh, &opts).unwrap();
    let mut bytes = Vec::new();
    img.write_png(&mut bytes).unwrap();
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (450, 200));
    assert_eq!(info.color_type, png::ColorType::Rgb);
    // Decoded pixels are the rendered ones.
    assert_eq!(&buf[..3], &img.pixels[0]);
    let n = (450 * 200 * 3) as usize;
    let decoded: Vec<[u8; 3]> = buf[..n].chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    assert_eq!(decoded, img.pixels);
}

#[test]
fn flipped_faces_show_red() {
    let mut mesh = uv_sphere(1.0, 16, 32);
    for t in &mut mesh.triangles {
        t.swap(1, 2);
    }
    let img = render(&mesh, &RenderOptions::default()).unwrap();
    let red = img
        .pixels
        .iter()
        .filter(|p| p[0] > p[2] && p[0] > 100)
        .count();
    assert!(
        red > img.covered_pixels() / 2,
        "inside-out sphere must render red"
    );
}

#[test]
fn refuses_bad_sizes() {
    let mesh = uv_sphere(1.0, 8, 16);
    let opts = RenderOptions {
        width: 10,
        ..RenderOptions::default()
    };
    assert!(render(&mesh, &opts).is_err());
    let opts = RenderOptions {
        views: vec![],
        ..RenderOptions::default()
    };
    assert!(render(&mesh, &opts).is_err());
}
