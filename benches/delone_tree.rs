//! Criterion benchmarks of the Delone tree: the random-order (BRIO) Delone tree with its
//! history DAG, the uniform-order Delone tree, and the bulk path, on uniform random points and
//! an integer grid. (The side-by-side comparison with spade and CGAL, with peak memory, is the
//! `compare` binary's job.)

use criterion::{Criterion, criterion_group, criterion_main};
use delone::delone_tree::DeloneTree;
use delone::predicates::Point2;
use std::hint::black_box;

fn random_points(n: usize, s: u64) -> Vec<Point2> {
    let mut f = delone::mesh::unit_stream(s);
    (0..n).map(|_| Point2::new(f(), f())).collect()
}

fn grid(k: usize) -> Vec<Point2> {
    (0..k * k)
        .map(|i| Point2::new((i % k) as f64, (i / k) as f64))
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("delone_tree");
    g.sample_size(10);
    for (name, pts) in [
        ("random_1e5", random_points(100_000, 0x9E37_79B9)),
        ("grid_316x316", grid(316)),
    ] {
        g.bench_function(format!("from_points/{name}"), |b| {
            b.iter(|| {
                DeloneTree::from_points(black_box(&pts))
                    .unwrap()
                    .0
                    .num_triangles()
            })
        });
        g.bench_function(format!("from_points_uniform/{name}"), |b| {
            b.iter(|| {
                DeloneTree::from_points_uniform(black_box(&pts))
                    .unwrap()
                    .0
                    .num_triangles()
            })
        });
        g.bench_function(format!("bulk_load/{name}"), |b| {
            b.iter(|| {
                DeloneTree::bulk_load(black_box(&pts))
                    .unwrap()
                    .0
                    .num_triangles()
            })
        });
    }
    let pts = random_points(100_000, 7);
    let (t, _) = DeloneTree::bulk_load(&pts).unwrap();
    let pairs: Vec<_> = t.edges().into_iter().step_by(7).collect();
    g.bench_function("edge_lookup/random_1e5", |b| {
        b.iter(|| {
            pairs
                .iter()
                .filter(|&&(a, v)| t.edge(a, v).is_some())
                .count()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
