//! ISM benchmark, one measured run per case (the large cases take seconds to minutes, too long
//! for criterion's repeated sampling): solve + evaluation for n = 1k, 4k, 10k constraints
//! (dense LBLᵀ), 10k and 1e5 (scalable: partition of unity, `ism::pou`), and the
//! polygonisation of the bunny cut by 3 × 4 planes at the default resolution.
//!
//! `cargo bench --bench ism` runs every case but the FMM ones; `ISM_BENCH=1k,4k` selects cases
//! (1k, 4k, 10k dense; 10k-scalable, 100k, 100k-surface; 10k-fmm and 100k-fmm with
//! `--features ferreus`; bunny). Each line
//! gives wall seconds and the process's CPU seconds (user + system, from /proc/self/stat) for
//! the stage: the machine is shared, CPU time is the steadier figure. Results:
//! `benches/README.md`.

use delone::contour::{CrossSections, PlanarContour, Plane, Section, SourceRef};
use delone::ism::constraints::{ConstraintOptions, build_constraints};
use delone::ism::slice::slice_mesh;
use delone::ism::solve::Solver;
use delone::ism::{IsmOptions, fit_constraints, reconstruct};
use delone::mesh::TriMesh;
use delone::predicates::Point3;
use std::time::Instant;

/// Sections of a unit sphere by `planes` z-planes with `per` points each: 3·planes·per
/// constraints.
fn sphere_sections(planes: usize, per: usize) -> CrossSections {
    let mut sections = Vec::new();
    for k in 0..planes {
        let z = -0.9 + 1.8 * (k as f64 + 0.5) / planes as f64;
        let r = (1.0 - z * z).sqrt();
        let plane = Plane {
            origin: Point3::new(0.0, 0.0, z),
            normal: Point3::new(0.0, 0.0, 1.0),
        };
        let points = (0..per)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / per as f64;
                Point3::new(r * t.cos(), r * t.sin(), z)
            })
            .collect();
        sections.push(Section {
            plane,
            contours: vec![PlanarContour {
                plane,
                points,
                source: SourceRef::default(),
            }],
        });
    }
    CrossSections { sections }
}

/// CPU seconds (user + system) of this process so far; 0 where /proc is missing.
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // Fields after the parenthesised command name: state is field 3, utime 14, stime 15.
    let Some(rest) = stat.rsplit_once(')').map(|(_, r)| r) else {
        return 0.0;
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    // Clock ticks per second: 100 on Linux (USER_HZ).
    (ticks(11) + ticks(12)) / 100.0
}

fn bench_solve(label: &str, n_target: usize, solver: Solver) {
    let m = n_target / 3;
    let planes = ((m as f64).sqrt() / 3.0).max(3.0) as usize;
    let cs = sphere_sections(planes, m / planes);
    let set = build_constraints(
        &cs,
        &ConstraintOptions {
            crowding_fraction: 0.0,
            ..ConstraintOptions::default()
        },
    )
    .expect("constraints");
    let n = set.constraints.len();
    let (t0, c0) = (Instant::now(), cpu_seconds());
    let mut fit = match fit_constraints(&set.constraints, solver) {
        Ok(f) => f,
        Err(e) => {
            println!("{label:>6}  n = {n:>6}  {}: {e}", solver.name());
            return;
        }
    };
    let solve = t0.elapsed().as_secs_f64();
    let solve_cpu = cpu_seconds() - c0;
    // Evaluation: 100k points in the unit cube.
    let pts: Vec<Point3> = (0..100_000)
        .map(|i| {
            let f = |k: u64| ((i as u64 * k) % 1000) as f64 / 500.0 - 1.0;
            Point3::new(f(7919), f(104_729), f(1_299_709))
        })
        .collect();
    fit.implicit
        .prepare(Point3::new(-1.0, -1.0, -1.0), Point3::new(1.0, 1.0, 1.0));
    let (t1, c1) = (Instant::now(), cpu_seconds());
    let v = fit.implicit.eval_many(&pts);
    let eval = t1.elapsed().as_secs_f64();
    let eval_cpu = cpu_seconds() - c1;
    assert_eq!(v.len(), pts.len());
    println!(
        "{label:>6}  n = {n:>6}  {:<22} fit+residual {solve:>8.2} s ({solve_cpu:>7.1} CPU-s)   100k evaluations {eval:>7.2} s ({eval_cpu:>6.1} CPU-s)   residual {:.2e}",
        fit.implicit.solver().name(),
        fit.residual
    );
}

fn read_obj(path: &str) -> TriMesh {
    let text = std::fs::read_to_string(path).expect("bunny.obj");
    let mut m = TriMesh::default();
    for line in text.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        match t.first().copied() {
            Some("v") => m.vertices.push(Point3::new(
                t[1].parse().unwrap(),
                t[2].parse().unwrap(),
                t[3].parse().unwrap(),
            )),
            Some("f") => m.triangles.push([
                t[1].parse::<u32>().unwrap() - 1,
                t[2].parse::<u32>().unwrap() - 1,
                t[3].parse::<u32>().unwrap() - 1,
            ]),
            _ => {}
        }
    }
    m
}

/// The whole method at n ≈ 1e5 on the scalable path: sphere sections (60 planes × 555 points),
/// constraints, fit, polygonisation at the default resolution, and the mesh check.
fn bench_surface_100k() {
    let cs = sphere_sections(60, 555);
    let (t0, c0) = (Instant::now(), cpu_seconds());
    let r = match reconstruct(&cs, &IsmOptions::default()) {
        Ok(r) => r,
        Err(e) => {
            println!("100k-surface: {e}");
            return;
        }
    };
    let total = t0.elapsed().as_secs_f64();
    let total_cpu = cpu_seconds() - c0;
    println!(
        "100k-surface  n = {:>6}  {} ({:?}): constraints {:.2} s, fit {:.2} s, polygonise {:.2} s ({} evaluations, {} triangles, checked), total {total:.2} s ({total_cpu:.1} CPU-s), residual {:.2e}",
        r.constraints.constraints.len(),
        r.fit.implicit.solver().name(),
        r.fit.pou,
        r.timings.constraints,
        r.timings.solve,
        r.timings.polygonise,
        r.polygonise.evaluations,
        r.mesh.triangles.len(),
        r.fit.residual
    );
}

fn bench_bunny() {
    let m = read_obj(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/ism/bunny.obj"
    ));
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in &m.vertices {
        for (k, v) in [p.x, p.y, p.z].into_iter().enumerate() {
            lo[k] = lo[k].min(v);
            hi[k] = hi[k].max(v);
        }
    }
    let mut sections = Vec::new();
    for axis in 0..3 {
        for f in [0.2, 0.4, 0.6, 0.8] {
            let mut o = [0.0; 3];
            o[axis] = lo[axis] + f * (hi[axis] - lo[axis]);
            let mut n = [0.0; 3];
            n[axis] = 1.0;
            let plane = Plane {
                origin: Point3::new(o[0], o[1], o[2]),
                normal: Point3::new(n[0], n[1], n[2]),
            };
            let contours: Vec<PlanarContour> = slice_mesh(&m, &plane)
                .expect("closed")
                .into_iter()
                .map(|points| PlanarContour {
                    plane,
                    points,
                    source: SourceRef::default(),
                })
                .collect();
            sections.push(Section { plane, contours });
        }
    }
    let cs = CrossSections { sections };
    let (t0, c0) = (Instant::now(), cpu_seconds());
    let r = reconstruct(&cs, &IsmOptions::default()).expect("bunny");
    let total = t0.elapsed().as_secs_f64();
    let total_cpu = cpu_seconds() - c0;
    let t1 = Instant::now();
    let rep = delone::mesh::check::check(&r.mesh);
    let check = t1.elapsed().as_secs_f64();
    println!(
        " bunny  n = {:>6}  constraints {:.3} s, solve {:.3} s, polygonise {:.3} s ({} cells {:?}, {} evaluations, {} triangles), total {total:.2} s ({total_cpu:.1} CPU-s), residual {:.2e}, mesh check {check:.2} s ok = {}",
        r.constraints.constraints.len(),
        r.timings.constraints,
        r.timings.solve,
        r.timings.polygonise,
        r.polygonise.surface_cells,
        r.polygonise.dims,
        r.polygonise.evaluations,
        r.mesh.triangles.len(),
        r.fit.residual,
        rep.is_ok()
    );
}

fn main() {
    let sel = std::env::var("ISM_BENCH")
        .unwrap_or_else(|_| "1k,4k,10k,10k-scalable,100k,100k-surface,bunny".into());
    // `cargo bench` passes --bench; nothing else is parsed.
    for case in sel.split(',') {
        match case.trim() {
            "1k" => bench_solve("1k", 1_000, Solver::Dense),
            "4k" => bench_solve("4k", 4_000, Solver::Dense),
            "10k" => bench_solve("10k", 10_000, Solver::Dense),
            "10k-scalable" => bench_solve("10k", 10_000, Solver::Scalable),
            "100k" => bench_solve("100k", 100_000, Solver::Scalable),
            "100k-surface" => bench_surface_100k(),
            "10k-fmm" => bench_solve("10k", 10_000, Solver::Fmm),
            "100k-fmm" => bench_solve("100k", 100_000, Solver::Fmm),
            "bunny" => bench_bunny(),
            other => eprintln!("unknown case {other}"),
        }
    }
}
