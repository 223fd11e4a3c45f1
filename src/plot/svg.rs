//! The SVG writer of `delone plot`, by hand (no dependency).
//!
//! # Picture
//! The drawing area is fitted to the level's contours (with a slab, also the other level's),
//! plus a margin of [`MARGIN`] of the larger side; the larger side is [`DRAW_SIZE`] user units
//! long. World `(x, y)` maps to `(PAD + s·(x − x_min), PAD + s·(y_max − y))`: +y is up. A
//! legend column of [`LEGEND_WIDTH`] units is on the right.
//!
//! # Elements (what the tests count)
//! Every element drawn for the data carries a class; legend elements carry `legend`.
//! * one `<polygon class="tri int|ext">` per Delone triangle of the drawn level;
//! * one `<path class="contour outer|inner">` per contour of the drawn level (even / odd
//!   depth), and with a slab one `<path class="contour other outer|inner">` per contour of the
//!   slab's other level, dashed;
//! * `<polyline class="arrow outer|inner">`: direction chevrons along the contours;
//! * `<line class="ivs">` (solid), `<line class="evs">` and `<line class="evs ray">` (dashed):
//!   the Voronoi skeletons, clipped to the drawing area (an edge entirely outside it is not
//!   drawn);
//! * `<circle class="pt input">`, `<circle class="pt c01">`, `<rect class="pt c2">` (square),
//!   `<rect class="pt ip">` (diamond): contour vertices, points added for condition 0/1 and 2,
//!   internal points;
//! * with a slab: `<polyline class="group gN">` halos (one per contour of a kept mapping
//!   group, both levels, colour per group) and `<line class="jvd">`, one per projected JVD
//!   tetrahedron edge joining the two levels (clipped; all are inside the drawing area since
//!   the area contains both levels' points); if the JVD could not be built, `<line
//!   class="vor">` edges of the two levels' Voronoi diagrams overlaid instead (said in the
//!   legend).

use super::{LevelPlot, PointKind, RefinedLevel, jvd_cross_edges};
use crate::delone_tree::{DeloneTree, VertexId};
use crate::predicates::Point2;
use crate::psm::skeleton::circumcenter;
use std::fmt::Write as _;

/// Length of the drawing area's larger side, in SVG user units.
pub const DRAW_SIZE: f64 = 900.0;
/// Padding around the drawing area.
pub const PAD: f64 = 10.0;
/// Width of the legend column.
pub const LEGEND_WIDTH: f64 = 360.0;
/// Margin around the fitted points, as a fraction of the larger side.
pub const MARGIN: f64 = 0.04;

const GROUP_COLOURS: [&str; 10] = [
    "#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d", "#17becf",
    "#bcbd22", "#8c564b",
];

const STYLE: &str = "\
.tri{stroke:#8c8c8c;stroke-width:0.5;stroke-linejoin:round}\
.tri.int{fill:#f5d9a0}.tri.ext{fill:#dfe9f4}\
.contour{fill:none;stroke-width:2.2;stroke-linejoin:round}\
.contour.outer{stroke:#1f4e9c}.contour.inner{stroke:#c0392b}\
.contour.other{stroke-width:1.4;stroke-dasharray:7 4;opacity:0.85}\
.arrow{fill:none;stroke-width:2;stroke-linecap:round;stroke-linejoin:round}\
.arrow.outer{stroke:#1f4e9c}.arrow.inner{stroke:#c0392b}\
.ivs{stroke:#7a3e00;stroke-width:1.3}\
.evs{stroke:#1d7a5a;stroke-width:1.3;stroke-dasharray:5 3}\
.jvd{stroke:#8a6fb0;stroke-width:0.5;opacity:0.7}\
.vor{stroke:#8a6fb0;stroke-width:0.7;stroke-dasharray:2 2}\
.group{fill:none;stroke-width:9;stroke-linejoin:round;opacity:0.35}\
.pt.input{fill:#222}\
.pt.c01{fill:#2ca02c;stroke:#fff;stroke-width:0.6}\
.pt.c2{fill:#e040c0;stroke:#fff;stroke-width:0.6}\
.pt.ip{fill:#ff7f0e;stroke:#000;stroke-width:0.6}\
text{font-family:DejaVu Sans,Arial,sans-serif;font-size:13px;fill:#111}\
text.title{font-size:15px;font-weight:bold}\
";

/// What was written (for the command's summary line; the tests count the SVG itself).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SvgSummary {
    pub contours: usize,
    pub triangles: usize,
    pub internal_triangles: usize,
    pub external_triangles: usize,
    pub ivs_edges: usize,
    pub evs_edges: usize,
    pub evs_rays: usize,
    pub condition01_points: usize,
    pub condition2_points: usize,
    pub internal_points: usize,
    pub groups: usize,
    pub jvd_edges: usize,
}

/// The world → SVG mapping and the world clip rectangle.
struct Frame {
    xmin: f64,
    xmax: f64,
    ymin: f64,
    ymax: f64,
    s: f64,
}

impl Frame {
    fn fit(points: impl Iterator<Item = Point2>) -> Frame {
        let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in points {
            xmin = xmin.min(p.x);
            xmax = xmax.max(p.x);
            ymin = ymin.min(p.y);
            ymax = ymax.max(p.y);
        }
        if xmin > xmax {
            (xmin, xmax, ymin, ymax) = (0.0, 1.0, 0.0, 1.0);
        }
        let side = (xmax - xmin).max(ymax - ymin);
        let side = if side > 0.0 && side.is_finite() {
            side
        } else {
            1.0
        };
        let m = MARGIN * side;
        let (xmin, xmax, ymin, ymax) = (xmin - m, xmax + m, ymin - m, ymax + m);
        let s = DRAW_SIZE / (xmax - xmin).max(ymax - ymin);
        Frame {
            xmin,
            xmax,
            ymin,
            ymax,
            s,
        }
    }
    fn width(&self) -> f64 {
        (self.xmax - self.xmin) * self.s
    }
    fn height(&self) -> f64 {
        (self.ymax - self.ymin) * self.s
    }
    fn map(&self, p: Point2) -> (f64, f64) {
        (
            PAD + self.s * (p.x - self.xmin),
            PAD + self.s * (self.ymax - p.y),
        )
    }
    /// Liang–Barsky clipping of the world segment `a → b` to the frame.
    fn clip(&self, a: Point2, b: Point2) -> Option<(Point2, Point2)> {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-dx, a.x - self.xmin),
            (dx, self.xmax - a.x),
            (-dy, a.y - self.ymin),
            (dy, self.ymax - a.y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        if t0 > t1 || !t0.is_finite() || !t1.is_finite() {
            return None;
        }
        Some((
            Point2::new(a.x + t0 * dx, a.y + t0 * dy),
            Point2::new(a.x + t1 * dx, a.y + t1 * dy),
        ))
    }
    /// The ray from `c` along `d`, as a segment long enough to leave the frame.
    fn ray(&self, c: Point2, d: (f64, f64)) -> Option<(Point2, Point2)> {
        let len = (d.0 * d.0 + d.1 * d.1).sqrt();
        if len == 0.0 || !len.is_finite() {
            return None;
        }
        let (cx, cy) = (0.5 * (self.xmin + self.xmax), 0.5 * (self.ymin + self.ymax));
        let reach = 2.0 * ((self.xmax - self.xmin) + (self.ymax - self.ymin))
            + (c.x - cx).abs()
            + (c.y - cy).abs();
        let k = reach / len;
        self.clip(c, Point2::new(c.x + k * d.0, c.y + k * d.1))
    }
}

fn f(v: f64) -> String {
    format!("{v:.2}")
}

/// Escapes text for XML content and attribute values.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' => o.push(' '),
            c => o.push(c),
        }
    }
    o
}

fn line(out: &mut String, fr: &Frame, class: &str, a: Point2, b: Point2) -> bool {
    let Some((a, b)) = fr.clip(a, b) else {
        return false;
    };
    let (x1, y1) = fr.map(a);
    let (x2, y2) = fr.map(b);
    let _ = writeln!(
        out,
        r#"<line class="{class}" x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
        f(x1),
        f(y1),
        f(x2),
        f(y2)
    );
    true
}

fn tri_center(tree: &DeloneTree, t: crate::delone_tree::TriangleId) -> Point2 {
    let [a, b, c] = tree.triangle(t).map(|v| tree.point(v));
    circumcenter(a, b, c)
}

/// The Voronoi segment dual to the Delone edge `(a, b)`: between the circumcenters of its two
/// triangles, or the ray from the one triangle's circumcenter away from it (hull edge).
fn voronoi_edge(
    out: &mut String,
    fr: &Frame,
    class: &str,
    tree: &DeloneTree,
    a: VertexId,
    b: VertexId,
) -> bool {
    let Some(e) = tree.edge(a, b) else {
        return false;
    };
    match (e.left, e.right) {
        (Some(l), Some(r)) => line(out, fr, class, tri_center(tree, l), tri_center(tree, r)),
        (Some(t), None) | (None, Some(t)) => {
            let (pa, pb) = (tree.point(a), tree.point(b));
            let (dx, dy) = (pb.x - pa.x, pb.y - pa.y);
            // Away from the triangle: to the right of a → b when the triangle is on the left.
            let d = if e.left.is_some() {
                (dy, -dx)
            } else {
                (-dy, dx)
            };
            match fr.ray(tri_center(tree, t), d) {
                Some((p, q)) => line(out, fr, class, p, q),
                None => false,
            }
        }
        (None, None) => false,
    }
}

fn contour_points(lv: &RefinedLevel, k: usize) -> Vec<Point2> {
    lv.contours[k].iter().map(|v| lv.tree.point(*v)).collect()
}

fn wall(lv: &RefinedLevel, k: usize) -> &'static str {
    if lv.depth.get(k).copied().unwrap_or(0) % 2 == 0 {
        "outer"
    } else {
        "inner"
    }
}

fn path_d(fr: &Frame, pts: &[Point2]) -> String {
    let mut d = String::new();
    for (i, p) in pts.iter().enumerate() {
        let (x, y) = fr.map(*p);
        let _ = write!(d, "{}{} {}", if i == 0 { "M" } else { " L" }, f(x), f(y));
    }
    d.push_str(" Z");
    d
}

/// An SVG `points` attribute; `close` repeats the first point at the end (for polylines).
fn points_attr(fr: &Frame, pts: &[Point2], close: bool) -> String {
    let mut s = String::new();
    let first = if close { pts.first() } else { None };
    for p in pts.iter().chain(first) {
        let (x, y) = fr.map(*p);
        let _ = write!(s, "{},{} ", f(x), f(y));
    }
    s.trim_end().to_string()
}

/// Direction chevrons along a contour: about one per 90 units of drawn length, 3 … 24 (one on
/// a contour shorter than 60 units), each at the middle of an edge, pointing along the
/// contour's direction.
fn arrows(out: &mut String, fr: &Frame, pts: &[Point2], class: &str) {
    let n = pts.len();
    if n < 2 {
        return;
    }
    let scr: Vec<(f64, f64)> = pts.iter().map(|p| fr.map(*p)).collect();
    let lens: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b) = (scr[i], scr[(i + 1) % n]);
            ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt()
        })
        .collect();
    let total: f64 = lens.iter().sum();
    if total <= 0.0 {
        return;
    }
    // Short contours (small holes) get one chevron, so as not to hide them.
    let m = if total < 60.0 {
        1
    } else {
        ((total / 90.0).round() as usize).clamp(3, 24).min(n)
    };
    let mut next = 0.5 * total / m as f64;
    let mut acc = 0.0;
    let size = 6.0;
    for i in 0..n {
        acc += lens[i];
        if acc < next || lens[i] == 0.0 {
            continue;
        }
        while next <= acc {
            next += total / m as f64;
        }
        let (a, b) = (scr[i], scr[(i + 1) % n]);
        let (ux, uy) = ((b.0 - a.0) / lens[i], (b.1 - a.1) / lens[i]);
        let (nx, ny) = (-uy, ux);
        let (mx, my) = (
            0.5 * (a.0 + b.0) + 0.5 * size * ux,
            0.5 * (a.1 + b.1) + 0.5 * size * uy,
        );
        let _ = writeln!(
            out,
            r#"<polyline class="arrow {class}" points="{},{} {},{} {},{}"/>"#,
            f(mx - size * ux + 0.7 * size * nx),
            f(my - size * uy + 0.7 * size * ny),
            f(mx),
            f(my),
            f(mx - size * ux - 0.7 * size * nx),
            f(my - size * uy - 0.7 * size * ny),
        );
    }
}

/// A legend being laid out, one row after another.
struct Legend {
    out: String,
    x: f64,
    y: f64,
}

impl Legend {
    const ROW: f64 = 19.0;
    fn text(&mut self, class: &str, s: &str) {
        let _ = writeln!(
            self.out,
            r#"<text class="legend {class}" x="{}" y="{}">{}</text>"#,
            f(self.x),
            f(self.y + 4.0),
            escape(s)
        );
        self.y += Self::ROW;
    }
    /// A row with a sample element (already written by `sample` at the row's swatch position).
    fn row(&mut self, sample: impl FnOnce(&mut String, f64, f64), label: &str) {
        sample(&mut self.out, self.x, self.y);
        let _ = writeln!(
            self.out,
            r#"<text class="legend" x="{}" y="{}">{}</text>"#,
            f(self.x + 34.0),
            f(self.y + 4.0),
            escape(label)
        );
        self.y += Self::ROW;
    }
}

fn swatch_line(class: &str, style: &str) -> impl FnOnce(&mut String, f64, f64) {
    let (class, style) = (class.to_string(), style.to_string());
    move |o: &mut String, x: f64, y: f64| {
        let _ = writeln!(
            o,
            r#"<line class="legend {class}" style="{style}" x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
            f(x),
            f(y),
            f(x + 26.0),
            f(y)
        );
    }
}

fn swatch_rect(class: &str, w: f64, h: f64, rot: bool) -> impl FnOnce(&mut String, f64, f64) {
    let class = class.to_string();
    move |o: &mut String, x: f64, y: f64| {
        let (cx, cy) = (x + 13.0, y);
        let tr = if rot {
            format!(r#" transform="rotate(45 {} {})""#, f(cx), f(cy))
        } else {
            String::new()
        };
        let _ = writeln!(
            o,
            r#"<rect class="legend {class}" x="{}" y="{}" width="{}" height="{}"{tr}/>"#,
            f(cx - w / 2.0),
            f(cy - h / 2.0),
            f(w),
            f(h)
        );
    }
}

fn swatch_circle(class: &str, r: f64) -> impl FnOnce(&mut String, f64, f64) {
    let class = class.to_string();
    move |o: &mut String, x: f64, y: f64| {
        let _ = writeln!(
            o,
            r#"<circle class="legend {class}" cx="{}" cy="{}" r="{}"/>"#,
            f(x + 13.0),
            f(y),
            f(r)
        );
    }
}

fn list(v: &[usize]) -> String {
    if v.is_empty() {
        "Φ".to_string()
    } else {
        let s: Vec<String> = v.iter().map(|k| k.to_string()).collect();
        s.join(",")
    }
}

/// Writes the picture of `plot` as an SVG document; `title` names the input (escaped here).
pub fn write_svg(plot: &LevelPlot, title: &str) -> (String, SvgSummary) {
    let lv = &plot.level;
    let slab = plot.slab.as_ref();
    let mut fit_points: Vec<Point2> = (0..lv.contours.len())
        .flat_map(|k| contour_points(lv, k))
        .collect();
    if let Some(s) = slab {
        fit_points.extend((0..s.other.contours.len()).flat_map(|k| contour_points(&s.other, k)));
    }
    let fr = Frame::fit(fit_points.into_iter());
    let mut sum = SvgSummary::default();
    let mut body = String::new();

    // Triangles.
    let tree = &lv.tree;
    for t in tree.triangles() {
        let cls = match plot.classification.side(t) {
            Some(crate::psm::skeleton::Side::Internal) => {
                sum.internal_triangles += 1;
                "int"
            }
            _ => {
                sum.external_triangles += 1;
                "ext"
            }
        };
        sum.triangles += 1;
        let pts: Vec<Point2> = tree.triangle(t).iter().map(|v| tree.point(*v)).collect();
        let _ = writeln!(
            body,
            r#"<polygon class="tri {cls}" points="{}"/>"#,
            points_attr(&fr, &pts, false)
        );
    }

    // Slab: JVD (or the overlaid Voronoi diagrams), mapping-group halos, the other level.
    let mut jvd_note = String::new();
    if let Some(s) = slab {
        match &s.jvd {
            Ok(jvd) => {
                let edges = jvd_cross_edges(jvd);
                for (a, b) in &edges {
                    let (pa, pb) = (jvd.points[0][a.idx()], jvd.points[1][b.idx()]);
                    if line(&mut body, &fr, "jvd", pa, pb) {
                        sum.jvd_edges += 1;
                    }
                }
                let (mut t1, mut t2, mut t12) = (0, 0, 0);
                for n in &jvd.nodes {
                    match n.kind() {
                        crate::psm::jvd::NodeKind::T1 => t1 += 1,
                        crate::psm::jvd::NodeKind::T2 => t2 += 1,
                        crate::psm::jvd::NodeKind::T12 => t12 += 1,
                    }
                }
                jvd_note = format!(
                    "JVD projected: {} tetrahedra edges between the levels ({} tetrahedra: T1 {t1}, T2 {t2}, T12 {t12})",
                    sum.jvd_edges,
                    jvd.tets.len()
                );
            }
            Err(e) => {
                let mut n = 0;
                for l in [lv, &s.other] {
                    for (a, b) in l.tree.edges() {
                        if voronoi_edge(&mut body, &fr, "vor", &l.tree, a, b) {
                            n += 1;
                        }
                    }
                }
                jvd_note = format!(
                    "JVD not built ({e}); the two levels' Voronoi diagrams overlaid instead: {n} edges"
                );
            }
        }
        let (lower, upper) = if s.drawn_is_lower {
            (lv, &s.other)
        } else {
            (&s.other, lv)
        };
        for (g, grp) in s.similarity.groups.iter().enumerate() {
            let col = GROUP_COLOURS[g % GROUP_COLOURS.len()];
            for (l, ks) in [(lower, &grp.lower), (upper, &grp.upper)] {
                for &k in ks {
                    if k < l.contours.len() {
                        let _ = writeln!(
                            body,
                            r#"<polyline class="group g{g}" style="stroke:{col}" points="{}"/>"#,
                            points_attr(&fr, &contour_points(l, k), true)
                        );
                    }
                }
            }
        }
        sum.groups = s.similarity.groups.len();
        for k in 0..s.other.contours.len() {
            let _ = writeln!(
                body,
                r#"<path class="contour other {}" d="{}"/>"#,
                wall(&s.other, k),
                path_d(&fr, &contour_points(&s.other, k))
            );
        }
    }

    // Skeletons.
    let sk = &plot.skeletons;
    for &(a, b) in &sk.ivs_edges {
        if voronoi_edge(&mut body, &fr, "ivs", tree, a, b) {
            sum.ivs_edges += 1;
        }
    }
    for &(a, b) in &sk.evs_edges {
        if voronoi_edge(&mut body, &fr, "evs", tree, a, b) {
            sum.evs_edges += 1;
        }
    }
    for &(a, b) in &sk.evs_rays {
        if voronoi_edge(&mut body, &fr, "evs ray", tree, a, b) {
            sum.evs_rays += 1;
        }
    }

    // Contours and their directions.
    for k in 0..lv.contours.len() {
        let pts = contour_points(lv, k);
        let w = wall(lv, k);
        let _ = writeln!(
            body,
            r#"<path class="contour {w}" d="{}"/>"#,
            path_d(&fr, &pts)
        );
        arrows(&mut body, &fr, &pts, w);
        sum.contours += 1;
    }

    // Points.
    for (i, p) in tree.points().iter().enumerate() {
        let (x, y) = fr.map(*p);
        let kind = lv.kinds.get(i).copied().unwrap_or(PointKind::Input);
        match kind {
            PointKind::Input => {
                let _ = writeln!(
                    body,
                    r#"<circle class="pt input" cx="{}" cy="{}" r="1.6"/>"#,
                    f(x),
                    f(y)
                );
            }
            PointKind::Condition01 => {
                sum.condition01_points += 1;
                let _ = writeln!(
                    body,
                    r#"<circle class="pt c01" cx="{}" cy="{}" r="3.6"/>"#,
                    f(x),
                    f(y)
                );
            }
            PointKind::Condition2 => {
                sum.condition2_points += 1;
                let _ = writeln!(
                    body,
                    r#"<rect class="pt c2" x="{}" y="{}" width="6.4" height="6.4"/>"#,
                    f(x - 3.2),
                    f(y - 3.2)
                );
            }
            PointKind::Internal => {
                sum.internal_points += 1;
                let _ = writeln!(
                    body,
                    r#"<rect class="pt ip" x="{}" y="{}" width="6" height="6" transform="rotate(45 {} {})"/>"#,
                    f(x - 3.0),
                    f(y - 3.0),
                    f(x),
                    f(y)
                );
            }
        }
    }

    // Legend.
    let mut lg = Legend {
        out: String::new(),
        x: PAD + fr.width() + 24.0,
        y: PAD + 12.0,
    };
    lg.text("title", title);
    lg.text("", &format!("level {} (z = {})", lv.index, lv.z));
    lg.y += 6.0;
    let outer = (0..lv.contours.len())
        .filter(|&k| wall(lv, k) == "outer")
        .count();
    lg.row(
        swatch_line("contour outer", "stroke-width:2.2"),
        &format!("outer wall, counter-clockwise ({outer})"),
    );
    lg.row(
        swatch_line("contour inner", "stroke-width:2.2"),
        &format!("inner wall, clockwise ({})", lv.contours.len() - outer),
    );
    lg.row(
        swatch_rect("tri int", 22.0, 12.0, false),
        &format!("internal triangle ({})", sum.internal_triangles),
    );
    lg.row(
        swatch_rect("tri ext", 22.0, 12.0, false),
        &format!("external triangle ({})", sum.external_triangles),
    );
    lg.row(
        swatch_line("ivs", ""),
        &format!("IVS edge, solid ({})", sum.ivs_edges),
    );
    lg.row(
        swatch_line("evs", ""),
        &format!(
            "EVS edge / ray, dashed ({} + {})",
            sum.evs_edges, sum.evs_rays
        ),
    );
    lg.row(
        swatch_circle("pt input", 1.6),
        &format!("contour vertex ({})", lv.count(PointKind::Input)),
    );
    lg.row(
        swatch_circle("pt c01", 3.6),
        &format!("added for condition 0/1 ({})", sum.condition01_points),
    );
    lg.row(
        swatch_rect("pt c2", 6.4, 6.4, false),
        &format!("added for condition 2 ({})", sum.condition2_points),
    );
    let ip_label = match plot.internal_slab {
        Some(s) => format!(
            "internal point, slab {s}-{} ({})",
            s + 1,
            sum.internal_points
        ),
        None => "internal points: none (one level)".to_string(),
    };
    lg.row(swatch_rect("pt ip", 6.0, 6.0, true), &ip_label);
    if let Some(s) = slab {
        lg.y += 6.0;
        lg.text(
            "title",
            &format!("slab {} (levels {} and {})", s.slab, s.slab, s.slab + 1),
        );
        lg.row(
            swatch_line(
                "contour other outer",
                "stroke-width:1.4;stroke-dasharray:7 4",
            ),
            &format!(
                "level {} contours, dashed ({})",
                s.other.index,
                s.other.contours.len()
            ),
        );
        if s.jvd.is_ok() {
            lg.row(
                swatch_line("jvd", "stroke-width:1"),
                "JVD tetrahedra edges, projected",
            );
        } else {
            lg.row(
                swatch_line("vor", "stroke-width:1"),
                "Voronoi edges, both levels",
            );
        }
        for chunk in wrap(&jvd_note, 44) {
            lg.text("", &chunk);
        }
        lg.text(
            "",
            &format!(
                "mapping groups (lower | upper contours): {}",
                s.similarity.groups.len()
            ),
        );
        const MAX_GROUPS: usize = 16;
        for (g, grp) in s.similarity.groups.iter().enumerate().take(MAX_GROUPS) {
            let col = GROUP_COLOURS[g % GROUP_COLOURS.len()];
            let kind = match grp.kind {
                crate::psm::similarity::RegionKind::Solid => "solid",
                crate::psm::similarity::RegionKind::NonSolid => "non-solid",
            };
            lg.row(
                swatch_line("group", &format!("stroke:{col};stroke-width:8;opacity:0.5")),
                &format!("g{g} {kind}: {} | {}", list(&grp.lower), list(&grp.upper)),
            );
        }
        if s.similarity.groups.len() > MAX_GROUPS {
            lg.text(
                "",
                &format!("… and {} more", s.similarity.groups.len() - MAX_GROUPS),
            );
        }
        lg.text(
            "",
            &format!("filtered groups: {}", s.similarity.filtered.len()),
        );
    }

    let width = PAD * 2.0 + fr.width() + LEGEND_WIDTH;
    let height = (PAD * 2.0 + fr.height()).max(lg.y + PAD);
    let mut out = String::new();
    let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#,
        w = f(width),
        h = f(height)
    );
    let _ = writeln!(out, "<defs><style>{STYLE}</style></defs>");
    let _ = writeln!(
        out,
        r##"<rect class="legend background" x="0" y="0" width="{}" height="{}" fill="#ffffff"/>"##,
        f(width),
        f(height)
    );
    let _ = writeln!(out, r#"<g class="drawing">"#);
    out.push_str(&body);
    let _ = writeln!(out, "</g>");
    let _ = writeln!(out, r#"<g class="legend">"#);
    out.push_str(&lg.out);
    let _ = writeln!(out, "</g>");
    let _ = writeln!(out, "</svg>");
    (out, sum)
}

/// Splits `s` into lines of at most about `n` characters at spaces.
fn wrap(s: &str, n: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    for w in s.split(' ') {
        if !cur.is_empty() && cur.chars().count() + 1 + w.chars().count() > n {
            lines.push(std::mem::take(&mut cur));
        }
        if !cur.is_empty() {
            cur.push(' ');
        }
        cur.push_str(w);
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}
