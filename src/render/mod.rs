//! Pictures of meshes: a small software renderer (issue 9).
//!
//! Orthographic views, a z-buffer, flat (per-face Lambert) shading, optional outlines, and a
//! caption drawn with an 8×8 bitmap font (`font8x8`). Pure Rust, no GPU, no window; PNG through
//! the `png` crate. The renderer draws; it decides nothing about the mesh, so its arithmetic is
//! plain f64.
//!
//! Front faces are shaded in a warm grey-blue, back faces (seen from behind: a hole or a flipped
//! face shows through) in red, so orientation defects are visible at a glance.
//!
//! # Framing
//! Each view is a `width / views × height` panel. The mesh's bounding box, projected, is scaled
//! uniformly to fit the panel minus a caption strip of [`CAPTION_HEIGHT`] pixels at the bottom
//! and a margin of [`MARGIN`] of the remaining size on every side, and centred. This rule is
//! what the tests use to predict the pixel coverage of a sphere.

use crate::mesh::TriMesh;
use crate::predicates::Point3;
use std::io::Write;
use std::path::Path;

/// Height of the caption strip at the bottom of each panel, in pixels.
pub const CAPTION_HEIGHT: u32 = 24;
/// Fraction of the drawable panel left empty on each side.
pub const MARGIN: f64 = 0.05;
/// Background colour.
pub const BACKGROUND: [u8; 3] = [255, 255, 255];

/// A view direction. The camera looks along `dir` (from the viewer into the scene), with `up`
/// pointing up on the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub name: &'static str,
    pub dir: [f64; 3],
    pub up: [f64; 3],
}

/// The default views: front (looking along +y), side (along −x), top (along −z), then an
/// oblique one.
pub const DEFAULT_VIEWS: [View; 4] = [
    View {
        name: "front",
        dir: [0.0, 1.0, 0.0],
        up: [0.0, 0.0, 1.0],
    },
    View {
        name: "side",
        dir: [-1.0, 0.0, 0.0],
        up: [0.0, 0.0, 1.0],
    },
    View {
        name: "top",
        dir: [0.0, 0.0, -1.0],
        up: [0.0, 1.0, 0.0],
    },
    View {
        name: "oblique",
        dir: [-0.57735, 0.57735, -0.57735],
        up: [0.0, 0.0, 1.0],
    },
];

/// Rendering options.
#[derive(Clone, Debug)]
pub struct RenderOptions {
    pub width: u32,
    pub height: u32,
    pub views: Vec<View>,
    pub outlines: bool,
    /// Text written at the bottom of every panel (after the view's name).
    pub caption: String,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            width: 1200,
            height: 400,
            views: DEFAULT_VIEWS[..3].to_vec(),
            outlines: false,
            caption: String::new(),
        }
    }
}

/// An RGB image, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[u8; 3]>,
}

/// A refused rendering request.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "image size {width}×{height} is not usable (each side 16 … 16384, at least 16 pixels per view)"
    )]
    BadSize { width: u32, height: u32 },
    #[error("at least one view is needed (at most {max})")]
    BadViews { max: usize },
    #[error("cannot write {path}: {message}")]
    Write { path: String, message: String },
}

impl Image {
    pub fn new(width: u32, height: u32) -> Self {
        Image {
            width,
            height,
            pixels: vec![BACKGROUND; width as usize * height as usize],
        }
    }

    #[inline]
    fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as u32) < self.width && (y as u32) < self.height {
            self.pixels[y as usize * self.width as usize + x as usize] = c;
        }
    }

    /// Number of pixels that differ from the background.
    pub fn covered_pixels(&self) -> usize {
        self.pixels.iter().filter(|p| **p != BACKGROUND).count()
    }

    /// Encodes as PNG (8-bit RGB).
    pub fn write_png(&self, out: impl Write) -> Result<(), png::EncodingError> {
        let mut enc = png::Encoder::new(out, self.width, self.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header()?;
        let data: Vec<u8> = self.pixels.iter().flat_map(|p| p.iter().copied()).collect();
        w.write_image_data(&data)?;
        w.finish()
    }

    /// Writes a PNG file.
    pub fn save_png(&self, path: &Path) -> Result<(), RenderError> {
        let err = |m: String| RenderError::Write {
            path: path.display().to_string(),
            message: m,
        };
        let f = std::fs::File::create(path).map_err(|e| err(e.to_string()))?;
        self.write_png(std::io::BufWriter::new(f))
            .map_err(|e| err(e.to_string()))
    }

    /// Draws `text` with the 8×8 font, top-left corner at (x, y); characters outside basic
    /// Latin are drawn as '?'.
    pub fn draw_text(&mut self, x: i64, y: i64, text: &str, color: [u8; 3]) {
        use font8x8::UnicodeFonts;
        let mut cx = x;
        for ch in text.chars() {
            let glyph = font8x8::BASIC_FONTS
                .get(ch)
                .or_else(|| font8x8::BASIC_FONTS.get('?'))
                .unwrap_or([0; 8]);
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    if bits & (1 << col) != 0 {
                        self.put(cx + col, y + row as i64, color);
                    }
                }
            }
            cx += 8;
        }
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn normalize(a: [f64; 3]) -> [f64; 3] {
    let l = dot(a, a).sqrt();
    if l > 0.0 {
        [a[0] / l, a[1] / l, a[2] / l]
    } else {
        a
    }
}
fn arr(p: Point3) -> [f64; 3] {
    [p.x, p.y, p.z]
}

/// The camera frame of a view: right, up, forward (unit vectors).
fn frame(v: &View) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let f = normalize(v.dir);
    let mut up = v.up;
    // Make `up` orthogonal to `f` (Gram–Schmidt).
    let k = dot(up, f);
    up = normalize([up[0] - k * f[0], up[1] - k * f[1], up[2] - k * f[2]]);
    let right = cross(f, up);
    (right, up, f)
}

/// Renders the mesh from each view side by side, with the caption under each panel.
pub fn render(mesh: &TriMesh, opts: &RenderOptions) -> Result<Image, RenderError> {
    let nviews = opts.views.len();
    if nviews == 0 || nviews > 16 {
        return Err(RenderError::BadViews { max: 16 });
    }
    let (w, h) = (opts.width, opts.height);
    let panel_w = w / nviews as u32;
    if !(16..=16384).contains(&w)
        || !(16..=16384).contains(&h)
        || panel_w < 16
        || h <= CAPTION_HEIGHT + 8
    {
        return Err(RenderError::BadSize {
            width: w,
            height: h,
        });
    }
    let mut img = Image::new(w, h);
    for (i, view) in opts.views.iter().enumerate() {
        let x0 = i as u32 * panel_w;
        render_panel(mesh, view, opts.outlines, &mut img, x0, panel_w, h);
        let label = if opts.caption.is_empty() {
            view.name.to_string()
        } else {
            format!("{}: {}", view.name, opts.caption)
        };
        // Clip the caption to the panel.
        let max_chars = (panel_w as usize).saturating_sub(8) / 8;
        let label: String = label.chars().take(max_chars).collect();
        img.draw_text(
            x0 as i64 + 4,
            (h - CAPTION_HEIGHT) as i64 + 8,
            &label,
            [0, 0, 0],
        );
    }
    Ok(img)
}

/// Projection of the mesh into one panel: (scale, offset) such that panel pixel
/// = offset + scale · (right·p, −up·p).
struct Fit {
    scale: f64,
    cx: f64,
    cy: f64,
    px: f64,
    py: f64,
}

fn fit(mesh: &TriMesh, right: [f64; 3], up: [f64; 3], panel_w: u32, panel_h: u32) -> Fit {
    let (mut umin, mut umax, mut vmin, mut vmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in &mesh.vertices {
        let q = arr(*p);
        let (u, v) = (dot(q, right), dot(q, up));
        umin = umin.min(u);
        umax = umax.max(u);
        vmin = vmin.min(v);
        vmax = vmax.max(v);
    }
    if mesh.vertices.is_empty() {
        (umin, umax, vmin, vmax) = (0.0, 1.0, 0.0, 1.0);
    }
    let avail_w = panel_w as f64 * (1.0 - 2.0 * MARGIN);
    let avail_h = panel_h as f64 * (1.0 - 2.0 * MARGIN);
    let du = (umax - umin).max(f64::MIN_POSITIVE);
    let dv = (vmax - vmin).max(f64::MIN_POSITIVE);
    let scale = (avail_w / du).min(avail_h / dv);
    Fit {
        scale,
        cx: 0.5 * (umin + umax),
        cy: 0.5 * (vmin + vmax),
        px: panel_w as f64 / 2.0,
        py: panel_h as f64 / 2.0,
    }
}

fn render_panel(
    mesh: &TriMesh,
    view: &View,
    outlines: bool,
    img: &mut Image,
    x0: u32,
    panel_w: u32,
    h: u32,
) {
    let panel_h = h - CAPTION_HEIGHT;
    let (right, up, fwd) = frame(view);
    let f = fit(mesh, right, up, panel_w, panel_h);
    let project = |p: Point3| -> (f64, f64, f64) {
        let q = arr(p);
        (
            f.px + f.scale * (dot(q, right) - f.cx),
            f.py - f.scale * (dot(q, up) - f.cy),
            dot(q, fwd),
        )
    };
    let light = normalize([
        -fwd[0] + 0.4 * up[0] - 0.3 * right[0],
        -fwd[1] + 0.4 * up[1] - 0.3 * right[1],
        -fwd[2] + 0.4 * up[2] - 0.3 * right[2],
    ]);
    let mut zbuf = vec![f64::INFINITY; panel_w as usize * panel_h as usize];
    let nv = mesh.vertices.len();
    for t in &mesh.triangles {
        if t.iter().any(|&i| i as usize >= nv) {
            continue;
        }
        let p = [
            mesh.vertices[t[0] as usize],
            mesh.vertices[t[1] as usize],
            mesh.vertices[t[2] as usize],
        ];
        let n = normalize(cross(
            [p[1].x - p[0].x, p[1].y - p[0].y, p[1].z - p[0].z],
            [p[2].x - p[0].x, p[2].y - p[0].y, p[2].z - p[0].z],
        ));
        let facing = -dot(n, fwd);
        let lambert = dot(n, light).abs();
        let shade = 0.25 + 0.75 * lambert;
        let base = if facing >= 0.0 {
            [150.0, 170.0, 210.0]
        } else {
            [220.0, 60.0, 60.0]
        };
        let color = [
            (base[0] * shade) as u8,
            (base[1] * shade) as u8,
            (base[2] * shade) as u8,
        ];
        let s = [project(p[0]), project(p[1]), project(p[2])];
        raster_triangle(&s, color, img, &mut zbuf, x0, panel_w, panel_h);
        if outlines {
            for k in 0..3 {
                let (a, b) = (s[k], s[(k + 1) % 3]);
                draw_line(img, &mut zbuf, x0, panel_w, panel_h, a, b, [40, 40, 40]);
            }
        }
    }
}

/// Fills a projected triangle (pixel centres inside or on its edges), keeping the nearest
/// depth per pixel.
fn raster_triangle(
    s: &[(f64, f64, f64); 3],
    color: [u8; 3],
    img: &mut Image,
    zbuf: &mut [f64],
    x0: u32,
    panel_w: u32,
    panel_h: u32,
) {
    let area = (s[1].0 - s[0].0) * (s[2].1 - s[0].1) - (s[1].1 - s[0].1) * (s[2].0 - s[0].0);
    if area == 0.0 || !area.is_finite() {
        return;
    }
    let xmin = s
        .iter()
        .map(|p| p.0)
        .fold(f64::MAX, f64::min)
        .floor()
        .max(0.0) as i64;
    let xmax = s
        .iter()
        .map(|p| p.0)
        .fold(f64::MIN, f64::max)
        .ceil()
        .min(panel_w as f64 - 1.0) as i64;
    let ymin = s
        .iter()
        .map(|p| p.1)
        .fold(f64::MAX, f64::min)
        .floor()
        .max(0.0) as i64;
    let ymax = s
        .iter()
        .map(|p| p.1)
        .fold(f64::MIN, f64::max)
        .ceil()
        .min(panel_h as f64 - 1.0) as i64;
    for y in ymin..=ymax {
        for x in xmin..=xmax {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            let w0 = ((s[1].0 - px) * (s[2].1 - py) - (s[1].1 - py) * (s[2].0 - px)) / area;
            let w1 = ((s[2].0 - px) * (s[0].1 - py) - (s[2].1 - py) * (s[0].0 - px)) / area;
            let w2 = 1.0 - w0 - w1;
            if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                continue;
            }
            let z = w0 * s[0].2 + w1 * s[1].2 + w2 * s[2].2;
            let k = y as usize * panel_w as usize + x as usize;
            if z < zbuf[k] {
                zbuf[k] = z;
                img.put(x0 as i64 + x, y, color);
            }
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn draw_line(
    img: &mut Image,
    zbuf: &mut [f64],
    x0: u32,
    panel_w: u32,
    panel_h: u32,
    a: (f64, f64, f64),
    b: (f64, f64, f64),
    color: [u8; 3],
) {
    let steps = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).clamp(1, 1 << 15);
    for i in 0..=steps {
        let t = i as f64 / steps as f64;
        let (x, y, z) = (
            a.0 + t * (b.0 - a.0),
            a.1 + t * (b.1 - a.1),
            a.2 + t * (b.2 - a.2),
        );
        let (xi, yi) = (x.floor() as i64, y.floor() as i64);
        if xi < 0 || yi < 0 || xi >= panel_w as i64 || yi >= panel_h as i64 {
            continue;
        }
        let k = yi as usize * panel_w as usize + xi as usize;
        // Draw an edge when it is not hidden behind a nearer face (small depth tolerance: a
        // picture, not a decision).
        if z <= zbuf[k] + 1e-9 * (1.0 + z.abs()) {
            img.put(x0 as i64 + xi, yi, color);
        }
    }
}
