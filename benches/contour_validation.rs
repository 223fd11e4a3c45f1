//! Validation and nesting-forest cost on large contours (the issue asks that a 10⁶-vertex
//! contour validate in seconds). Run: `cargo bench --bench contour_validation`.

use criterion::{Criterion, criterion_group, criterion_main};
use delone::contour::{Contour, ContourStack, Level, SourceRef, ValidationOptions};
use delone::predicates::Point2;
use std::hint::black_box;

/// A wavy circle with `n` vertices (radius r0 + sin 50t), and a second one (a hole) inside it.
fn star_level(n: usize) -> Level {
    let ring = |n: usize, r0: f64, _r1: f64, index: usize| Contour {
        points: (0..n)
            .map(|i| {
                let t = i as f64 * std::f64::consts::TAU / n as f64;
                let r = r0 + (50.0 * t).sin();
                Point2::new(r * t.cos(), r * t.sin())
            })
            .collect(),
        source: SourceRef {
            contour_index: index,
            ..Default::default()
        },
    };
    Level {
        z: 0.0,
        contours: vec![ring(n, 100.0, 99.0, 0), ring(n / 10, 50.0, 49.0, 1)],
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("contour");
    g.sample_size(10);
    for n in [10_000usize, 1_000_000] {
        let level = star_level(n);
        g.bench_function(format!("validate_{n}"), |b| {
            b.iter(|| {
                let mut s = ContourStack {
                    levels: vec![level.clone()],
                };
                black_box(s.validate(&ValidationOptions::default()).unwrap());
            })
        });
        g.bench_function(format!("forest_{n}"), |b| {
            b.iter(|| black_box(level.forest()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
