//! Criterion benchmark of the whole PSM (`psm::reconstruct`): the RT Structure Set ROIs
//! "Lt Lung" and "BODY" (tests/data/rtstruct/dicompyler_rtss.dcm) and the synthetic stacks of
//! `benches/psm_stack.py` (`L` levels × `N` vertices, golden-angle phase per level): the
//! wobbly sphere and the torso, at sizes that double the levels and the points. Run with
//! `cargo bench --bench psm`; per-stage seconds are in `Stats::seconds` (`delone reconstruct
//! --stats`). The 1e6-vertex torso (200 × 5000) is measured with the CLI (benches/README.md):
//! ten criterion samples of it would take minutes.

use criterion::{Criterion, criterion_group, criterion_main};
use delone::contour::{Contour, ContourStack, Level, SourceRef};
use delone::io::read::{ReadOptions, read_contours};
use delone::predicates::Point2;
use delone::psm::reconstruct;
use std::hint::black_box;
use std::path::Path;

fn rt(roi: &str) -> ContourStack {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/rtstruct/dicompyler_rtss.dcm");
    let opts = ReadOptions {
        roi: Some(roi.to_string()),
        ..ReadOptions::default()
    };
    let input = read_contours(&p, &opts).expect("RT file");
    input.stack_or_err().expect("stack").clone()
}

#[derive(Clone, Copy)]
enum Shape {
    Wobbly,
    Torso,
}

fn synthetic(shape: Shape, levels: usize, n: usize) -> ContourStack {
    let golden = 2.399_963_229_728_653;
    ContourStack {
        levels: (0..levels)
            .map(|k| {
                let z = -1.0 + 2.0 * (k as f64 + 0.5) / levels as f64;
                let r = (1.0 - z * z).sqrt();
                let pts = (0..n)
                    .map(|i| {
                        let a = k as f64 * golden + std::f64::consts::TAU * i as f64 / n as f64;
                        match shape {
                            Shape::Wobbly => {
                                let s = r * (1.0 + 0.1 * (5.0 * a + 3.0 * z).cos());
                                Point2::new(s * a.cos(), s * a.sin())
                            }
                            Shape::Torso => {
                                let s = r
                                    * (1.0
                                        + 0.1 * (5.0 * a + 3.0 * z).cos()
                                        + 0.05 * (11.0 * a - 2.0 * z).cos());
                                Point2::new(1.8 * s * a.cos(), s * a.sin())
                            }
                        }
                    })
                    .collect();
                Level {
                    z,
                    contours: vec![Contour {
                        points: pts,
                        source: SourceRef::default(),
                    }],
                }
            })
            .collect(),
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("psm");
    g.sample_size(10);
    for roi in ["Lt Lung", "BODY"] {
        let s = rt(roi);
        g.bench_function(roi, |b| {
            b.iter(|| black_box(reconstruct(&s, None).expect("psm")))
        });
    }
    for (shape, name, l, n) in [
        (Shape::Wobbly, "wobbly", 50, 1000),
        (Shape::Wobbly, "wobbly", 100, 1000),
        (Shape::Wobbly, "wobbly", 100, 2000),
        (Shape::Torso, "torso", 100, 1250),
        (Shape::Torso, "torso", 200, 1250),
        (Shape::Torso, "torso", 200, 2500),
    ] {
        let s = synthetic(shape, l, n);
        g.bench_function(format!("{name}_{l}x{n}"), |b| {
            b.iter(|| black_box(reconstruct(&s, None).expect("psm")))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
