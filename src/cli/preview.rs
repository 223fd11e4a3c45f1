//! Pictures of a mesh with its check result: `delone render`, and `--preview` of the
//! reconstruct commands (issue 9).
//!
//! The image is [`crate::render::render`]'s: one panel per view (front, side, top by
//! default), each captioned with its view's name; a header line across the top says the
//! file, the counts (V vertices, F faces), the components and their genus, and the check
//! result ("check OK" or "NOT OK:" and the first defect of [`MeshReport::defects`]). The header
//! is drawn in the top [`HEADER_HEIGHT`] rows, inside the renderer's framing margin for the
//! default sizes (5% of the panel height ≥ 16 pixels from a height of 344 up), so it does not
//! cover the mesh there.

use crate::mesh::{MeshReport, TriMesh};
use crate::render::{DEFAULT_VIEWS, RenderError, RenderOptions, render};
use std::path::Path;

/// Rows at the top of the image used by the header line.
pub const HEADER_HEIGHT: u32 = 13;

/// The header line's text: counts, components, genus and check result.
pub fn summary(report: &MeshReport) -> String {
    let comps = report.components.len();
    let genus: Vec<String> = report
        .components
        .iter()
        .map(|c| c.genus.map_or("?".to_string(), |g| g.to_string()))
        .collect();
    let genus = if genus.is_empty() {
        String::new()
    } else if genus.iter().all(|g| *g == genus[0]) {
        format!(", genus {}", genus[0])
    } else {
        format!(", genus {}", genus.join("/"))
    };
    let check = match report.defects().first() {
        None => "check OK".to_string(),
        Some(d) => format!("NOT OK: {d}"),
    };
    format!(
        "V {} F {}, {} component{}{}, {}",
        report.vertex_count,
        report.face_count,
        comps,
        if comps == 1 { "" } else { "s" },
        genus,
        check
    )
}

/// Renders `mesh` into a `width × height` image with `views` views (1 … 4 of
/// [`DEFAULT_VIEWS`]), the header being `label: summary(report)`.
pub fn picture(
    mesh: &TriMesh,
    report: &MeshReport,
    label: &str,
    views: usize,
    width: u32,
    height: u32,
) -> Result<crate::render::Image, RenderError> {
    if views == 0 || views > DEFAULT_VIEWS.len() {
        return Err(RenderError::BadViews {
            max: DEFAULT_VIEWS.len(),
        });
    }
    let opts = RenderOptions {
        width,
        height,
        views: DEFAULT_VIEWS[..views].to_vec(),
        outlines: false,
        caption: String::new(),
    };
    let mut img = render(mesh, &opts)?;
    let text = if label.is_empty() {
        summary(report)
    } else {
        format!("{label}: {}", summary(report))
    };
    let max_chars = (width as usize).saturating_sub(8) / 8;
    let text: String = text.chars().take(max_chars).collect();
    img.draw_text(4, 3, &text, [0, 0, 0]);
    Ok(img)
}

/// Writes the default picture of `mesh` (three views, 1200 × 400) to the PNG `path`: what
/// `delone reconstruct … --preview out.png` calls after writing the mesh.
pub fn write_preview(mesh: &TriMesh, report: &MeshReport, path: &Path) -> Result<(), RenderError> {
    let label = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let img = picture(mesh, report, &label, 3, 1200, 400)?;
    img.save_png(path)
}
