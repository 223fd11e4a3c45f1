//! `compare`: our triangulations against the peers (spade, CGAL) on the same inputs, in the
//! same run (issues 2 and 3; `benches/README.md` says how to run it and what it measured).
//!
//! ```text
//! cargo run --release --features cgal,compare --bin compare -- [CASE…] [--json] [--runs N]
//! ```
//!
//! Every (case, implementation) pair runs in its own child process (this binary re-executed
//! with the hidden `--child CASE IMPL` flag), which generates the input (deterministic, fixed
//! seed), builds the triangulation `N` times (default 3) and reports the median wall time of the
//! builds alone (input generation and conversion excluded) and its peak resident set
//! (`VmHWM` of `/proc/self/status`: the whole child, input included, so the same baseline for
//! every implementation of a case). The table gives times, peak memory and the ratios
//! ours / peer; `--json` prints one object per line instead,
//! `{"case": "dt2_uniform_1e6", "impl": "cgal_range", "seconds": 0.58, "peak_rss_kb": 184352}`.
//!
//! Cases: `dt2_uniform_1e5`, `dt2_uniform_1e6` (uniform random points in [−1, 1]²),
//! `dt2_grid_1000` (the 1000 × 1000 integer grid, in a shuffled order so that one-by-one
//! insertions see a random order), and `jvd_uniform_2x50k`, `jvd_uniform_2x250k`,
//! `jvd_uniform_2x500k`, `jvd_copy_2x500k` (two planes z = 0 and z = 1 with independent
//! uniform points in [−1, 1]², or the same points copied; 2x250k is there to measure one
//! doubling of the input directly), `jvd_torso_2x1250`, `jvd_torso_2x2500`, `jvd_torso_2x5000`
//! (two adjacent levels of the PSM benchmark's 200-level torso stack: N points each on smooth,
//! similar contours — the slab whose T12 count grows like N²). `ism_solve_*` is reserved for the implicit surface
//! method's solver.
//!
//! Implementations: `delone_tree` (`DeloneTree::from_points`: random order, history DAG),
//! `delone_bulk` (`DeloneTree::bulk_load`), `spade_insert` (spade 2 one by one in the input
//! order with its `HierarchyHintGenerator`), `spade_bulk` (spade's `bulk_load`), `cgal_range`
//! (CGAL `Delaunay_triangulation_2` range insertion: spatial sort), `cgal_hier_1by1` (CGAL
//! `Triangulation_hierarchy_2`, one by one in a random order); on the JVD cases `delone_jvd`
//! (`Jvd::build` from the two levels' Delone trees, built by `DeloneTree::bulk_load` before
//! the clock starts: the trees are **not** timed, as in the issue's "from the two Delone
//! trees"), `delone_jvd_total` (`build_jvd_from_points`: both trees and the JVD, timed from the
//! 2D points, the like-for-like figure against CGAL, which starts from the points too) and
//! `cgal_dt3` (`Delaunay_triangulation_3` range insertion of the lifted points, one thread).
//! The JVD uses rayon (both levels' walks run side by side): its wall time on the 2 cores
//! here can be up to half its CPU time, so the CPU ratio is the single-thread comparison.

use std::process::{Command, ExitCode};
use std::time::Instant;

use delone::delone_tree::DeloneTree;
use delone::predicates::{Point2, Point3};
use delone::psm::jvd::{Jvd, build_jvd_from_points};
use delone::reference::{self, Dt2Mode};
use rand::rngs::StdRng;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use spade::{DelaunayTriangulation, HierarchyHintGenerator, Triangulation};

const DT2_CASES: [&str; 3] = ["dt2_uniform_1e5", "dt2_uniform_1e6", "dt2_grid_1000"];
const JVD_CASES: [&str; 7] = [
    "jvd_uniform_2x50k",
    "jvd_uniform_2x250k",
    "jvd_uniform_2x500k",
    "jvd_copy_2x500k",
    "jvd_torso_2x1250",
    "jvd_torso_2x2500",
    "jvd_torso_2x5000",
];
const DT2_IMPLS: [&str; 6] = [
    "delone_tree",
    "delone_bulk",
    "spade_insert",
    "spade_bulk",
    "cgal_range",
    "cgal_hier_1by1",
];
const OURS: [&str; 4] = [
    "delone_tree",
    "delone_bulk",
    "delone_jvd",
    "delone_jvd_total",
];
const JVD_IMPLS: [&str; 3] = ["delone_jvd", "delone_jvd_total", "cgal_dt3"];

/// Heights of the two planes of the JVD cases.
const JVD_Z: [f64; 2] = [0.0, 1.0];

/// One measured (case, implementation).
struct Measure {
    case: String,
    imp: String,
    seconds: f64,
    cpu_seconds: f64,
    peak_rss_kb: u64,
    /// Triangles (or tetrahedra) built, to check that all implementations agree.
    simplices: usize,
}

fn dt2_input(case: &str) -> Option<Vec<Point2>> {
    let mut rng = StdRng::seed_from_u64(0x00de_1011e);
    let uniform = |n: usize, rng: &mut StdRng| -> Vec<Point2> {
        (0..n)
            .map(|_| Point2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)))
            .collect()
    };
    match case {
        "dt2_uniform_1e5" => Some(uniform(100_000, &mut rng)),
        "dt2_uniform_1e6" => Some(uniform(1_000_000, &mut rng)),
        "dt2_grid_1000" => {
            let mut g: Vec<Point2> = (0..1000)
                .flat_map(|y| (0..1000).map(move |x| Point2::new(x as f64, y as f64)))
                .collect();
            g.shuffle(&mut rng);
            Some(g)
        }
        _ => None,
    }
}

/// Level `k` of the `levels`-level torso stack of the PSM benchmark (`benches/psm_stack.py
/// torso`): `n` points on r = √(1−z²)(1 + 0.1 cos(5φ + 3z) + 0.05 cos(11φ − 2z)), x
/// stretched by 1.8, golden-angle phase per level.
fn torso_level(levels: usize, k: usize, n: usize) -> Vec<Point2> {
    let golden = 2.399_963_229_728_653;
    let z = -1.0 + 2.0 * (k as f64 + 0.5) / levels as f64;
    let r = (1.0 - z * z).sqrt();
    (0..n)
        .map(|i| {
            let a = k as f64 * golden + std::f64::consts::TAU * i as f64 / n as f64;
            let s = r * (1.0 + 0.1 * (5.0 * a + 3.0 * z).cos() + 0.05 * (11.0 * a - 2.0 * z).cos());
            Point2::new(1.8 * s * a.cos(), s * a.sin())
        })
        .collect()
}

/// The two levels of a JVD case (planes z = 0 and z = 1).
fn jvd_input(case: &str) -> Option<[Vec<Point2>; 2]> {
    // Two adjacent levels (100 and 101 of 200) of the PSM benchmark's torso stack: smooth
    // contours whose slab has many more T12 than T1 (the count grows like N² at a fixed
    // level spacing; CGAL builds the same tetrahedra, the binary checks it).
    let torso = |n: usize| Some([torso_level(200, 100, n), torso_level(200, 101, n)]);
    match case {
        "jvd_torso_2x1250" => return torso(1250),
        "jvd_torso_2x2500" => return torso(2500),
        "jvd_torso_2x5000" => return torso(5000),
        _ => {}
    }
    let mut rng = StdRng::seed_from_u64(0x3d);
    let plane = |n: usize, rng: &mut StdRng| -> Vec<Point2> {
        (0..n)
            .map(|_| Point2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)))
            .collect()
    };
    let (n, copy) = match case {
        "jvd_uniform_2x50k" => (50_000, false),
        "jvd_uniform_2x250k" => (250_000, false),
        "jvd_uniform_2x500k" => (500_000, false),
        "jvd_copy_2x500k" => (500_000, true),
        _ => return None,
    };
    let bottom = plane(n, &mut rng);
    let top = if copy {
        bottom.clone()
    } else {
        plane(n, &mut rng)
    };
    Some([bottom, top])
}

/// Builds once with `imp` on a 2D input; returns the number of finite triangles.
type Build2 = Box<dyn FnMut() -> usize>;

fn dt2_builder(imp: &str, pts: Vec<Point2>) -> Result<Build2, String> {
    Ok(match imp {
        "delone_tree" => Box::new(move || {
            let (t, _) = DeloneTree::from_points(&pts).expect("admissible input");
            t.num_triangles()
        }),
        "delone_bulk" => Box::new(move || {
            let (t, _) = DeloneTree::bulk_load(&pts).expect("admissible input");
            t.num_triangles()
        }),
        "spade_insert" => {
            let sp: Vec<spade::Point2<f64>> =
                pts.iter().map(|p| spade::Point2::new(p.x, p.y)).collect();
            Box::new(move || {
                let mut t: DelaunayTriangulation<
                    spade::Point2<f64>,
                    (),
                    (),
                    (),
                    HierarchyHintGenerator<f64>,
                > = DelaunayTriangulation::new();
                for p in &sp {
                    t.insert(*p).expect("spade insert");
                }
                t.num_inner_faces()
            })
        }
        "spade_bulk" => {
            let sp: Vec<spade::Point2<f64>> =
                pts.iter().map(|p| spade::Point2::new(p.x, p.y)).collect();
            // bulk_load consumes its input: each run gets a fresh copy, made before the clock
            // starts (see `time_runs`).
            Box::new(move || {
                let input = sp.clone();
                let c0 = process_cpu_seconds();
                let t0 = Instant::now();
                let t: DelaunayTriangulation<spade::Point2<f64>> =
                    DelaunayTriangulation::bulk_load(input).expect("spade bulk_load");
                CLONE_EXCLUDED.with(|c| c.set(Some(t0)));
                CPU_EXCLUDED.with(|c| c.set(Some(c0)));
                t.num_inner_faces()
            })
        }
        "cgal_range" | "cgal_hier_1by1" => {
            let xy = reference::flatten2(&pts);
            let mode = if imp == "cgal_range" {
                Dt2Mode::Range
            } else {
                Dt2Mode::HierarchyOneByOne { seed: 1 }
            };
            Box::new(move || reference::dt2_count_flat(&xy, mode).expect("CGAL dt2"))
        }
        _ => return Err(format!("implementation {imp} does not run 2D cases")),
    })
}

thread_local! {
    /// Set by a builder that must copy its input first: the instant its real work started.
    static CLONE_EXCLUDED: std::cell::Cell<Option<Instant>> = const { std::cell::Cell::new(None) };
    /// The process CPU time at that instant.
    static CPU_EXCLUDED: std::cell::Cell<Option<f64>> = const { std::cell::Cell::new(None) };
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

/// CPU time of the whole process (all threads, user + system), in seconds.
fn process_cpu_seconds() -> f64 {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    unsafe extern "C" {
        fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
    }
    const CLOCK_PROCESS_CPUTIME_ID: i32 = 2;
    let mut ts = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: Linux x86_64/aarch64 `clock_gettime` with a valid out-pointer to a `timespec`
    // (two 64-bit fields); the C library is linked by std.
    let rc = unsafe { clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return f64::NAN;
    }
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// Runs `build` `runs` times; median wall seconds, median CPU seconds and the simplex count
/// (equal in every run).
fn time_runs(mut build: impl FnMut() -> usize, runs: usize) -> (f64, f64, usize) {
    let mut times = Vec::with_capacity(runs);
    let mut cpu = Vec::with_capacity(runs);
    let mut count = None;
    for _ in 0..runs {
        CLONE_EXCLUDED.with(|c| c.set(None));
        CPU_EXCLUDED.with(|c| c.set(None));
        let c0 = process_cpu_seconds();
        let t0 = Instant::now();
        let n = build();
        let t1 = Instant::now();
        let c1 = process_cpu_seconds();
        let start = CLONE_EXCLUDED.with(|c| c.get()).unwrap_or(t0);
        let cstart = CPU_EXCLUDED.with(|c| c.get()).unwrap_or(c0);
        times.push((t1 - start).as_secs_f64());
        cpu.push(c1 - cstart);
        assert!(
            count.is_none_or(|c| c == n),
            "simplex count changed between runs"
        );
        count = Some(n);
    }
    (median(times), median(cpu), count.unwrap_or(0))
}

fn peak_rss_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse().ok())
        })
        .unwrap_or(0)
}

/// The child: measure one (case, implementation) and print
/// `RESULT seconds cpu_seconds peak_kb simplices`.
fn child(case: &str, imp: &str, runs: usize) -> Result<(), String> {
    let (seconds, cpu, simplices) = if let Some(pts) = dt2_input(case) {
        let b = dt2_builder(imp, pts)?;
        time_runs(b, runs)
    } else if let Some([p0, p1]) = jvd_input(case) {
        let [z0, z1] = JVD_Z;
        match imp {
            "delone_jvd" => {
                let (t0, _) = DeloneTree::bulk_load(&p0).map_err(|e| e.to_string())?;
                let (t1, _) = DeloneTree::bulk_load(&p1).map_err(|e| e.to_string())?;
                drop((p0, p1));
                time_runs(
                    || Jvd::build(&t0, z0, &t1, z1).expect("JVD").tets.len(),
                    runs,
                )
            }
            "delone_jvd_total" => time_runs(
                || {
                    build_jvd_from_points(&p0, z0, &p1, z1)
                        .expect("JVD")
                        .tets
                        .len()
                },
                runs,
            ),
            "cgal_dt3" => {
                let mut pts: Vec<Point3> = p0.iter().map(|p| p.lift(z0)).collect();
                pts.extend(p1.iter().map(|p| p.lift(z1)));
                let xyz = reference::flatten3(&pts);
                drop((p0, p1, pts));
                time_runs(|| reference::dt3_count_flat(&xyz).expect("CGAL dt3"), runs)
            }
            _ => return Err(format!("implementation {imp} does not run JVD cases")),
        }
    } else {
        return Err(format!("unknown case {case}"));
    };
    println!("RESULT {seconds} {cpu} {} {simplices}", peak_rss_kb());
    Ok(())
}

fn run_child(case: &str, imp: &str, runs: usize) -> Result<Measure, String> {
    let exe = std::env::current_exe().map_err(|e| format!("current_exe: {e}"))?;
    let out = Command::new(exe)
        .args(["--child", case, imp, "--runs", &runs.to_string()])
        .output()
        .map_err(|e| format!("spawning child: {e}"))?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(format!(
            "{case} {imp}: child failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let line = stdout
        .lines()
        .find_map(|l| l.strip_prefix("RESULT "))
        .ok_or_else(|| format!("{case} {imp}: no RESULT line in {stdout:?}"))?;
    let f: Vec<&str> = line.split_whitespace().collect();
    let parse_err = |what: &str| format!("{case} {imp}: bad {what} in {line:?}");
    Ok(Measure {
        case: case.to_string(),
        imp: imp.to_string(),
        seconds: f
            .first()
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| parse_err("seconds"))?,
        cpu_seconds: f
            .get(1)
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| parse_err("cpu seconds"))?,
        peak_rss_kb: f
            .get(2)
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| parse_err("peak"))?,
        simplices: f
            .get(3)
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| parse_err("count"))?,
    })
}

fn impls_of(case: &str) -> Option<&'static [&'static str]> {
    if DT2_CASES.contains(&case) {
        Some(&DT2_IMPLS)
    } else if JVD_CASES.contains(&case) {
        Some(&JVD_IMPLS)
    } else {
        None
    }
}

fn print_table(ms: &[Measure]) {
    let mut cases: Vec<&str> = ms.iter().map(|m| m.case.as_str()).collect();
    cases.dedup();
    for case in cases {
        let rows: Vec<&Measure> = ms.iter().filter(|m| m.case == case).collect();
        println!("\n{case}");
        println!(
            "  {:<18} {:>10} {:>10} {:>12} {:>12}",
            "impl", "wall s", "cpu s", "peak MiB", "simplices"
        );
        for m in &rows {
            println!(
                "  {:<18} {:>10.3} {:>10.3} {:>12.1} {:>12}",
                m.imp,
                m.seconds,
                m.cpu_seconds,
                m.peak_rss_kb as f64 / 1024.0,
                m.simplices
            );
        }
        let ours: Vec<&&Measure> = rows
            .iter()
            .filter(|m| OURS.contains(&m.imp.as_str()))
            .collect();
        let peers: Vec<&&Measure> = rows
            .iter()
            .filter(|m| !OURS.contains(&m.imp.as_str()))
            .collect();
        if ours.is_empty() || peers.is_empty() {
            continue;
        }
        println!("  ratio ours/peer, wall time / cpu time (memory):");
        print!("  {:<18}", "");
        for p in &peers {
            print!(" {:>22}", p.imp);
        }
        println!();
        for o in &ours {
            print!("  {:<18}", o.imp);
            for p in &peers {
                let cell = format!(
                    "{:.2} / {:.2} ({:.2})",
                    o.seconds / p.seconds,
                    o.cpu_seconds / p.cpu_seconds,
                    o.peak_rss_kb as f64 / p.peak_rss_kb as f64
                );
                print!(" {cell:>22}");
            }
            println!();
        }
    }
}

fn usage() -> String {
    format!(
        "usage: compare [CASE…] [--json] [--runs N]\ncases: {} {} (ism_solve_*: not yet)",
        DT2_CASES.join(" "),
        JVD_CASES.join(" ")
    )
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut json = false;
    let mut runs = 3usize;
    let mut cases = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--json" => json = true,
            "--runs" => match it.next().and_then(|v| v.parse().ok()) {
                Some(n) if n >= 1 => runs = n,
                _ => {
                    eprintln!("compare: --runs needs a positive integer\n{}", usage());
                    return ExitCode::from(2);
                }
            },
            "--child" => {
                let (Some(case), Some(imp)) = (it.next(), it.next()) else {
                    eprintln!("compare: --child CASE IMPL");
                    return ExitCode::from(2);
                };
                // Remaining flags (--runs) follow.
                let rest: Vec<&String> = it.by_ref().collect();
                if let [flag, n] = rest.as_slice()
                    && flag.as_str() == "--runs"
                {
                    runs = n.parse().unwrap_or(3);
                }
                return match child(case, imp, runs) {
                    Ok(()) => ExitCode::SUCCESS,
                    Err(e) => {
                        eprintln!("compare: {e}");
                        ExitCode::from(2)
                    }
                };
            }
            "-h" | "--help" => {
                println!("{}", usage());
                return ExitCode::SUCCESS;
            }
            c if c.starts_with("--") => {
                eprintln!("compare: unknown flag {c}\n{}", usage());
                return ExitCode::from(2);
            }
            c => cases.push(c.to_string()),
        }
    }
    if cases.is_empty() {
        cases = DT2_CASES.iter().map(|s| s.to_string()).collect();
    }
    if runs < 3 {
        eprintln!("compare: note: {runs} run(s) per figure (the reported figures use ≥ 3)");
    }
    let mut measures = Vec::new();
    let mut failed = false;
    for case in &cases {
        let Some(impls) = impls_of(case) else {
            eprintln!("compare: case {case} is not available (yet)\n{}", usage());
            failed = true;
            continue;
        };
        for imp in impls {
            match run_child(case, imp, runs) {
                Ok(m) => {
                    if json {
                        println!(
                            "{}",
                            serde_json::json!({
                                "case": m.case,
                                "impl": m.imp,
                                "seconds": m.seconds,
                                "cpu_seconds": m.cpu_seconds,
                                "peak_rss_kb": m.peak_rss_kb,
                            })
                        );
                    } else {
                        eprintln!(
                            "  {case} {imp}: {:.3} s wall, {:.3} s cpu",
                            m.seconds, m.cpu_seconds
                        );
                    }
                    measures.push(m);
                }
                Err(e) => {
                    eprintln!("compare: {e}");
                    failed = true;
                }
            }
        }
        // Every implementation of a case must build the same number of simplices.
        let counts: Vec<(String, usize)> = measures
            .iter()
            .filter(|m| &m.case == case)
            .map(|m| (m.imp.clone(), m.simplices))
            .collect();
        if counts.windows(2).any(|w| w[0].1 != w[1].1) {
            eprintln!("compare: {case}: simplex counts differ: {counts:?}");
            failed = true;
        }
    }
    if !json {
        print_table(&measures);
    }
    if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
