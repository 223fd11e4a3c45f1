//! Small arbitrary contour stacks for the pipeline targets: star-shaped polygons and rectangles
//! (mostly simple, so that many stacks pass validation; nesting and touching arise when they
//! overlap) plus raw polygons (mostly refused by validation).
#![allow(dead_code)]

use arbitrary::Arbitrary;
use delone::contour::{Contour, ContourStack, Level, SourceRef};
use delone::predicates::Point2;

#[derive(Arbitrary, Debug)]
pub enum Shape {
    /// Vertices as given (quarter units).
    Raw(Vec<(i8, i8)>),
    /// A star-shaped polygon around (cx, cy): vertex k at angle 2π(k + phase/256)/n and radius
    /// 1 + r_k % 16, rounded to quarter units.
    Star {
        cx: i8,
        cy: i8,
        radii: Vec<u8>,
        phase: u8,
    },
    /// An axis-parallel rectangle.
    Rect { x: i8, y: i8, w: u8, h: u8 },
}

impl Shape {
    pub fn points(&self) -> Vec<Point2> {
        let q = |v: f64| (v * 4.0).round() / 4.0;
        match self {
            Shape::Raw(v) => v
                .iter()
                .take(16)
                .map(|&(x, y)| Point2::new(x as f64 / 4.0, y as f64 / 4.0))
                .collect(),
            Shape::Star {
                cx,
                cy,
                radii,
                phase,
            } => {
                let n = radii.len().clamp(3, 16);
                let (cx, cy) = ((cx % 24) as f64, (cy % 24) as f64);
                (0..n)
                    .map(|k| {
                        let r = 1.0 + (radii.get(k).copied().unwrap_or(0) % 16) as f64;
                        let a =
                            std::f64::consts::TAU * (k as f64 + *phase as f64 / 256.0) / n as f64;
                        Point2::new(q(cx + r * a.cos()), q(cy + r * a.sin()))
                    })
                    .collect()
            }
            Shape::Rect { x, y, w, h } => {
                let (x, y) = ((x % 24) as f64, (y % 24) as f64);
                let (w, h) = (1.0 + (w % 24) as f64, 1.0 + (h % 24) as f64);
                vec![
                    Point2::new(x, y),
                    Point2::new(x + w, y),
                    Point2::new(x + w, y + h),
                    Point2::new(x, y + h),
                ]
            }
        }
    }
}

#[derive(Arbitrary, Debug)]
pub struct LevelSpec {
    /// Gap to the previous level (1 + dz % 4), or, with `raw_z`, the level's z itself (equal
    /// and out-of-order levels).
    pub dz: i8,
    pub raw_z: bool,
    pub shapes: Vec<Shape>,
}

#[derive(Arbitrary, Debug)]
pub struct StackSpec {
    pub levels: Vec<LevelSpec>,
}

impl StackSpec {
    /// The stack (at most `max_levels` levels of at most `max_contours` contours), or `None`
    /// when the spec is too large.
    pub fn stack(&self, max_levels: usize, max_contours: usize) -> Option<ContourStack> {
        if self.levels.len() > max_levels
            || self.levels.iter().any(|l| l.shapes.len() > max_contours)
        {
            return None;
        }
        let mut z = 0.0;
        let mut index = 0;
        let levels = self
            .levels
            .iter()
            .map(|l| {
                z = if l.raw_z {
                    (l.dz % 8) as f64
                } else {
                    z + 1.0 + (l.dz.rem_euclid(4)) as f64
                };
                let contours = l
                    .shapes
                    .iter()
                    .map(|s| {
                        index += 1;
                        Contour {
                            points: s.points(),
                            source: SourceRef {
                                file: None,
                                line: None,
                                contour_index: index - 1,
                            },
                        }
                    })
                    .collect();
                Level { z, contours }
            })
            .collect();
        Some(ContourStack { levels })
    }
}
