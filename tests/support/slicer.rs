//! A small analytic slicer for the PSM tests: shapes whose cross-sections at z = const are known
//! in closed form (circles, annuli) or by exact ray casting of an implicit function from a star
//! centre (bisection to the last f64). Contour vertices lie on the analytic surface up to one
//! rounding; the angular phase of each level is turned by the golden angle so that successive
//! levels do not repeat each other's directions (no accidental co-spherical sets).

#![allow(dead_code)]

use delone::contour::{Contour, ContourStack, Level, SourceRef};
use delone::predicates::Point2;
use std::f64::consts::PI;

pub const GOLDEN: f64 = 2.399_963_229_728_653;

/// A circle of `n` vertices, counter-clockwise, phase `phase`.
pub fn circle(cx: f64, cy: f64, r: f64, n: usize, phase: f64) -> Vec<Point2> {
    (0..n)
        .map(|k| {
            let a = phase + 2.0 * PI * k as f64 / n as f64;
            Point2::new(cx + r * a.cos(), cy + r * a.sin())
        })
        .collect()
}

/// Star-shaped contour of the region `{f < 0}` around `c`, `n` rays, crossing number `k`
/// (0 = first boundary met going out from `c`), searched up to radius `rmax`.
pub fn ray_cast(
    f: &dyn Fn(f64, f64) -> f64,
    c: Point2,
    k: usize,
    rmax: f64,
    n: usize,
    phase: f64,
) -> Vec<Point2> {
    let steps = 2000;
    (0..n)
        .map(|i| {
            let a = phase + 2.0 * PI * i as f64 / n as f64;
            let (dx, dy) = (a.cos(), a.sin());
            let g = |t: f64| f(c.x + t * dx, c.y + t * dy);
            let mut found = 0;
            let mut prev = 0.0;
            let mut gp = g(0.0);
            let mut hit = rmax;
            for s in 1..=steps {
                let t = rmax * s as f64 / steps as f64;
                let gt = g(t);
                if (gp < 0.0) != (gt < 0.0) {
                    if found == k {
                        let (mut lo, mut hi) = (prev, t);
                        for _ in 0..200 {
                            let m = 0.5 * (lo + hi);
                            if m <= lo || m >= hi {
                                break;
                            }
                            if (g(m) < 0.0) == (gp < 0.0) {
                                lo = m;
                            } else {
                                hi = m;
                            }
                        }
                        hit = 0.5 * (lo + hi);
                        break;
                    }
                    found += 1;
                }
                prev = t;
                gp = gt;
            }
            Point2::new(c.x + hit * dx, c.y + hit * dy)
        })
        .collect()
}

pub fn level(z: f64, contours: Vec<Vec<Point2>>) -> Level {
    Level {
        z,
        contours: contours
            .into_iter()
            .enumerate()
            .map(|(i, points)| Contour {
                points,
                source: SourceRef {
                    file: None,
                    line: None,
                    contour_index: i,
                },
            })
            .collect(),
    }
}

/// `m` levels evenly spaced strictly inside (z0, z1).
pub fn zs(z0: f64, z1: f64, m: usize) -> Vec<f64> {
    (0..m)
        .map(|k| z0 + (z1 - z0) * (k as f64 + 0.5) / m as f64)
        .collect()
}

pub fn sphere(r: f64, m: usize, n: usize) -> ContourStack {
    ContourStack {
        levels: zs(-r, r, m)
            .into_iter()
            .enumerate()
            .map(|(k, z)| {
                level(
                    z,
                    vec![circle(
                        0.0,
                        0.0,
                        (r * r - z * z).sqrt(),
                        n,
                        k as f64 * GOLDEN,
                    )],
                )
            })
            .collect(),
    }
}

/// Torus with axis z (lying flat): every level an annulus.
pub fn torus_flat(big: f64, small: f64, m: usize, n: usize) -> ContourStack {
    ContourStack {
        levels: zs(-small, small, m)
            .into_iter()
            .enumerate()
            .map(|(k, z)| {
                let w = (small * small - z * z).sqrt();
                let ph = k as f64 * GOLDEN;
                level(
                    z,
                    vec![
                        circle(0.0, 0.0, big + w, n, ph),
                        circle(0.0, 0.0, big - w, n, ph + 0.1),
                    ],
                )
            })
            .collect(),
    }
}

/// Torus with axis y (standing): levels with |z| < R − r hold two blobs, above one.
pub fn torus_standing(big: f64, small: f64, zlist: &[f64], n: usize) -> ContourStack {
    ContourStack {
        levels: zlist
            .iter()
            .enumerate()
            .map(|(k, &z)| {
                let f = move |x: f64, y: f64| {
                    let rho = (x * x + z * z).sqrt();
                    (rho - big).powi(2) + y * y - small * small
                };
                let ph = k as f64 * GOLDEN;
                let rmax = 2.0 * (big + small);
                let cs = if z.abs() < big - small {
                    let xc = (big * big - z * z).sqrt();
                    vec![
                        ray_cast(&f, Point2::new(xc, 0.0), 0, rmax, n, ph),
                        ray_cast(&f, Point2::new(-xc, 0.0), 0, rmax, n, ph),
                    ]
                } else {
                    vec![ray_cast(&f, Point2::new(0.0, 0.0), 0, rmax, 2 * n, ph)]
                };
                level(z, cs)
            })
            .collect(),
    }
}

/// Two unit spheres centred at (±d, 0, 0): 2 → 1 → 2.
pub fn two_spheres(d: f64, m: usize, n: usize) -> ContourStack {
    ContourStack {
        levels: zs(-1.0, 1.0, m)
            .into_iter()
            .enumerate()
            .map(|(k, z)| {
                let r = (1.0 - z * z).sqrt();
                let ph = k as f64 * GOLDEN;
                let cs = if r > d {
                    let f = move |x: f64, y: f64| {
                        ((x - d).powi(2) + y * y - r * r).min((x + d).powi(2) + y * y - r * r)
                    };
                    vec![ray_cast(&f, Point2::new(0.0, 0.0), 0, 4.0, 2 * n, ph)]
                } else {
                    vec![circle(d, 0.0, r, n, ph), circle(-d, 0.0, r, n, ph)]
                };
                level(z, cs)
            })
            .collect(),
    }
}

/// A cup: cylinder of radius 1 on z ∈ [0, 2] with a cavity of radius `inner` open at the top
/// from z = `floor`.
pub fn cup(inner: f64, floor: f64, m: usize, n: usize) -> ContourStack {
    ContourStack {
        levels: zs(0.0, 2.0, m)
            .into_iter()
            .enumerate()
            .map(|(k, z)| {
                let ph = k as f64 * GOLDEN;
                let mut cs = vec![circle(0.0, 0.0, 1.0, n, ph)];
                if z > floor {
                    cs.push(circle(0.0, 0.0, inner, n, ph + 0.2));
                }
                level(z, cs)
            })
            .collect(),
    }
}

/// A hollow sphere (radii `outer`, `cavity`) holding a concentric solid ball (radius `ball`).
pub fn hollow_with_ball(outer: f64, cavity: f64, ball: f64, m: usize, n: usize) -> ContourStack {
    ContourStack {
        levels: zs(-outer, outer, m)
            .into_iter()
            .enumerate()
            .map(|(k, z)| {
                let ph = k as f64 * GOLDEN;
                let mut cs = vec![circle(0.0, 0.0, (outer * outer - z * z).sqrt(), n, ph)];
                if z.abs() < cavity {
                    cs.push(circle(
                        0.0,
                        0.0,
                        (cavity * cavity - z * z).sqrt(),
                        n,
                        ph + 0.1,
                    ));
                }
                if z.abs() < ball {
                    cs.push(circle(0.0, 0.0, (ball * ball - z * z).sqrt(), n, ph + 0.2));
                }
                level(z, cs)
            })
            .collect(),
    }
}

/// A star-shaped blob: radius `(1 − z²)^½ · (1 + Σ a_k cos(kφ + b_k))` (|Σ a_k| < 1).
pub fn star_blob(coef: &[(f64, f64)], m: usize, n: usize) -> ContourStack {
    ContourStack {
        levels: zs(-1.0, 1.0, m)
            .into_iter()
            .enumerate()
            .map(|(lk, z)| {
                let base = (1.0 - z * z).sqrt();
                let ph = lk as f64 * GOLDEN;
                let pts = (0..n)
                    .map(|i| {
                        let a = ph + 2.0 * PI * i as f64 / n as f64;
                        let mut s = 1.0;
                        for (k, &(ak, bk)) in coef.iter().enumerate() {
                            s += ak * ((k as f64 + 2.0) * a + bk + z).cos();
                        }
                        Point2::new(base * s * a.cos(), base * s * a.sin())
                    })
                    .collect();
                level(z, vec![pts])
            })
            .collect(),
    }
}

/// A sphere of radius `big_r` as an RT structure set at 0.001 mm might hold it: `levels`
/// circles at the mid-heights of equal slabs, `n` points each, every coordinate (z included)
/// rounded to 0.001. Returns `(z, ring)` per level, bottom to top.
pub fn rounded_sphere_rings(big_r: f64, levels: usize, n: usize) -> Vec<(f64, Vec<Point2>)> {
    let dz = 2.0 * big_r / levels as f64;
    let q = |v: f64| (v * 1000.0).round() / 1000.0;
    (0..levels)
        .map(|i| {
            let z = -big_r + dz * (i as f64 + 0.5);
            let r = (big_r * big_r - z * z).sqrt();
            let ring = (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    Point2::new(q(r * a.cos()), q(r * a.sin()))
                })
                .collect();
            (q(z), ring)
        })
        .collect()
}

/// A C: the sector of the annulus 6 < r < 10 from angle `a0` to `a1` (radians, counter-clockwise),
/// points about one unit apart along both arcs.
pub fn c_shape(a0: f64, a1: f64) -> Vec<Point2> {
    let arc = |r: f64, from: f64, to: f64| -> Vec<Point2> {
        let n = ((to - from).abs() * r) as usize;
        (0..=n)
            .map(|i| {
                let t = from + (to - from) * i as f64 / n as f64;
                Point2::new(r * t.cos(), r * t.sin())
            })
            .collect()
    };
    let mut pts = arc(10.0, a0, a1);
    pts.extend(arc(6.0, a1, a0));
    pts
}
