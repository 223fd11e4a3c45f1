//! The Voronoi dual of the Delone triangulation (thesis Table 4.1): a Voronoi vertex VV_ijk per
//! Delone triangle DT_ijk (the centre of its circumcircle), a Voronoi edge VE_ij per Delone edge
//! DE_ij (perpendicular to it: a segment between the two flanking triangles' VVs, a ray for a
//! hull edge, a line while all points are collinear), and a Voronoi region VR_i per Delone
//! vertex DV_i. Elements are tied to their Delone elements by id; the coordinates (circumcentres,
//! directions) are f64 constructions for output only, never used in a decision.

use super::{DeloneTree, TriangleId, VertexId};
use crate::predicates::Point2;
use std::collections::HashMap;

/// A Voronoi vertex: the circumcentre of a finite Delone triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoronoiVertex {
    pub triangle: TriangleId,
    /// f64 circumcentre (output only).
    pub center: Point2,
}

/// The shape of a Voronoi edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VoronoiEdgeKind {
    /// Between the VVs of the triangles left (`from`) and right (`to`) of the directed Delone
    /// edge `a → b` (indices into [`Voronoi::vertices`]).
    Segment { from: usize, to: usize },
    /// A hull edge `a → b` (hull counter-clockwise, the triangle on its left): from the VV of
    /// that triangle towards `direction`, the outward normal `(b − a)` turned clockwise.
    Ray { from: usize, direction: (f64, f64) },
    /// All points collinear: the perpendicular bisector of `a, b` through `point`, along
    /// `direction` (`(b − a)` turned counter-clockwise).
    Line {
        point: Point2,
        direction: (f64, f64),
    },
}

/// A Voronoi edge VE_ab, dual of the Delone edge DE_ab.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoronoiEdge {
    /// The Delone edge, with `a < b` except for rays, where `a → b` is the hull edge in
    /// counter-clockwise order.
    pub a: VertexId,
    pub b: VertexId,
    pub kind: VoronoiEdgeKind,
}

/// The Voronoi region VR_i of a Delone vertex (site).
#[derive(Clone, Debug, PartialEq)]
pub struct VoronoiRegion {
    pub site: VertexId,
    /// Its Voronoi vertices, counter-clockwise (dual of the triangles around the site).
    pub vertices: Vec<usize>,
    /// Its Voronoi edges, counter-clockwise (dual of the Delone edges at the site).
    pub edges: Vec<usize>,
    /// False for the sites on the convex hull (their regions are unbounded).
    pub bounded: bool,
}

/// The Voronoi diagram, dual of a [`DeloneTree`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Voronoi {
    pub vertices: Vec<VoronoiVertex>,
    pub edges: Vec<VoronoiEdge>,
    /// Indexed by vertex id.
    pub regions: Vec<VoronoiRegion>,
    vertex_of_triangle: HashMap<TriangleId, usize>,
    edge_of: HashMap<(VertexId, VertexId), usize>,
}

impl Voronoi {
    /// The Voronoi vertex of a Delone triangle.
    pub fn vertex_of(&self, t: TriangleId) -> Option<usize> {
        self.vertex_of_triangle.get(&t).copied()
    }
    /// The Voronoi edge of the Delone edge `(a, b)` (either order).
    pub fn edge_of(&self, a: VertexId, b: VertexId) -> Option<usize> {
        self.edge_of.get(&(a.min(b), a.max(b))).copied()
    }
}

/// f64 circumcentre (output only).
pub fn circumcenter(a: Point2, b: Point2, c: Point2) -> Point2 {
    let (bx, by) = (b.x - a.x, b.y - a.y);
    let (cx, cy) = (c.x - a.x, c.y - a.y);
    let d = 2.0 * (bx * cy - by * cx);
    let b2 = bx * bx + by * by;
    let c2 = cx * cx + cy * cy;
    Point2::new(a.x + (cy * b2 - by * c2) / d, a.y + (bx * c2 - cx * b2) / d)
}

pub(super) fn build(dt: &DeloneTree) -> Voronoi {
    let mut vor = Voronoi::default();
    let n = dt.num_vertices();
    if dt.is_collinear() {
        for e in dt.edges() {
            let (a, b) = (dt.point(e.0), dt.point(e.1));
            let mid = Point2::new(0.5 * (a.x + b.x), 0.5 * (a.y + b.y));
            vor.edge_of.insert(e, vor.edges.len());
            vor.edges.push(VoronoiEdge {
                a: e.0,
                b: e.1,
                kind: VoronoiEdgeKind::Line {
                    point: mid,
                    direction: (-(b.y - a.y), b.x - a.x),
                },
            });
        }
        for v in 0..n as u32 {
            let edges = dt
                .vertex_neighbors(VertexId(v))
                .into_iter()
                .filter_map(|w| vor.edge_of(VertexId(v), w))
                .collect();
            vor.regions.push(VoronoiRegion {
                site: VertexId(v),
                vertices: Vec::new(),
                edges,
                bounded: false,
            });
        }
        return vor;
    }
    for t in dt.triangles() {
        let [a, b, c] = dt.triangle(t);
        vor.vertex_of_triangle.insert(t, vor.vertices.len());
        vor.vertices.push(VoronoiVertex {
            triangle: t,
            center: circumcenter(dt.point(a), dt.point(b), dt.point(c)),
        });
    }
    for (a, b) in dt.edges() {
        let Some(e) = dt.edge(a, b) else { continue };
        let kind = match (e.left, e.right) {
            (Some(l), Some(r)) => VoronoiEdgeKind::Segment {
                from: vor.vertex_of_triangle[&l],
                to: vor.vertex_of_triangle[&r],
            },
            (Some(l), None) => {
                let (pa, pb) = (dt.point(a), dt.point(b));
                VoronoiEdgeKind::Ray {
                    from: vor.vertex_of_triangle[&l],
                    direction: (pb.y - pa.y, -(pb.x - pa.x)),
                }
            }
            (None, Some(r)) => {
                // The hull runs b → a: the ray leaves the right triangle.
                let (pa, pb) = (dt.point(b), dt.point(a));
                vor.edge_of.insert((a, b), vor.edges.len());
                vor.edges.push(VoronoiEdge {
                    a: b,
                    b: a,
                    kind: VoronoiEdgeKind::Ray {
                        from: vor.vertex_of_triangle[&r],
                        direction: (pb.y - pa.y, -(pb.x - pa.x)),
                    },
                });
                continue;
            }
            (None, None) => continue,
        };
        vor.edge_of.insert((a, b), vor.edges.len());
        vor.edges.push(VoronoiEdge { a, b, kind });
    }
    let hull: std::collections::HashSet<VertexId> = dt.convex_hull().into_iter().collect();
    for v in 0..n as u32 {
        let v = VertexId(v);
        let vertices = dt
            .vertex_triangles(v)
            .into_iter()
            .filter_map(|t| vor.vertex_of(t))
            .collect();
        let edges = dt
            .vertex_neighbors(v)
            .into_iter()
            .filter_map(|w| vor.edge_of(v, w))
            .collect();
        vor.regions.push(VoronoiRegion {
            site: v,
            vertices,
            edges,
            bounded: !hull.contains(&v),
        });
    }
    vor
}
