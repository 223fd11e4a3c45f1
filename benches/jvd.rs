//! Criterion benchmark of the Joint Voronoi Diagram (`psm::jvd`): two levels of 50k uniform
//! random points each (and one level a copy of the other), the whole `build_jvd_from_points`
//! (both Delone trees + JVD) and the JVD alone from prebuilt trees. Run with
//! `cargo bench --bench jvd`. The CGAL comparison (3D Delaunay of the same lifted points) is in
//! the `compare` binary (cases `jvd_uniform_2x50k`, `jvd_uniform_2x500k`, `jvd_copy_2x500k`).

use criterion::{Criterion, criterion_group, criterion_main};
use delone::delone_tree::DeloneTree;
use delone::predicates::Point2;
use delone::psm::jvd::{Jvd, build_jvd_from_points};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::hint::black_box;

fn uniform(n: usize, seed: u64) -> Vec<Point2> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..n)
        .map(|_| Point2::new(rng.random::<f64>(), rng.random::<f64>()))
        .collect()
}

fn bench(c: &mut Criterion) {
    let a = uniform(50_000, 1);
    let b = uniform(50_000, 2);
    let mut g = c.benchmark_group("jvd");
    g.sample_size(10);
    g.bench_function("uniform_2x50k_with_trees", |bn| {
        bn.iter(|| black_box(build_jvd_from_points(&a, 0.0, &b, 0.1).unwrap()))
    });
    g.bench_function("copy_2x50k_with_trees", |bn| {
        bn.iter(|| black_box(build_jvd_from_points(&a, 0.0, &a, 0.1).unwrap()))
    });
    let (ta, _) = DeloneTree::bulk_load(&a).unwrap();
    let (tb, _) = DeloneTree::bulk_load(&b).unwrap();
    g.bench_function("uniform_2x50k_jvd_only", |bn| {
        bn.iter(|| black_box(Jvd::build(&ta, 0.0, &tb, 0.1).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
