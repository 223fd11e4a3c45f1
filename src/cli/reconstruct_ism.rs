//! `delone reconstruct INPUT --method ism [--cell SIZE] [-o OUT] [--stats FILE] [--quiet]`
//! (SPEC.md §5; thesis chapter 9).
//!
//! Stages: read → validate (`contour::CrossSections::validate`, repairs reported on stderr) →
//! constraints → solve → polygonise → `mesh::check` (a failed check is an error, nothing is
//! written) → write. A progress bar (indicatif) shows the stage; it is hidden when stderr is not
//! a terminal or with `--quiet`.
//!
//! * Default output path (no `-o`): next to the input, its file stem with `.ism.off`
//!   (`pipe.slc` → `pipe.ism.off`).
//! * `--stats FILE`: JSON with the input, the constraint counts (boundary, inner, outer,
//!   merged, dropped margins), the solver used, the residual max|f(c_i) − h_i|, the lattice,
//!   seconds per stage and the output size.
//! * Input formats: `.slc`/`.cnt` (SLC 0 or SLC 1) and `.contour`. Output: `.off`, `.obj`,
//!   `.ply` (ASCII), chosen by extension.
//!
//! The readers and writers used here are small local ones (module [`local_io`]) standing in
//! until the crate's `io` readers and writers are merged; they refuse malformed input with a
//! typed [`ReadError`] naming file and line.

use super::{CliResult, ReconstructArgs};
use crate::contour::validate::ValidationOptions;
use crate::contour::{CrossSections, Planarity};
use crate::io::ReadError;
use crate::ism::constraints::ConstraintKind;
use crate::ism::polygonise::PolygoniseOptions;
use crate::ism::{IsmOptions, Stage, reconstruct_with_progress};
use crate::mesh::check::require_ok;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// The default output path for `input` (see the module doc).
pub fn default_output(input: &Path) -> PathBuf {
    let stem = input
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "ism".into());
    input.with_file_name(format!("{stem}.ism.off"))
}

pub fn run(args: ReconstructArgs) -> CliResult {
    let Some(input) = args.input.clone() else {
        return Err("'delone reconstruct --method ism' needs an INPUT file".into());
    };
    let output = args.output.clone().unwrap_or_else(|| default_output(&input));
    let t_start = Instant::now();
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(Some(4), ProgressDrawTarget::hidden())
    } else {
        let b = ProgressBar::new(4);
        if let Ok(style) = ProgressStyle::with_template("{spinner} [{pos}/{len}] {msg}") {
            b.set_style(style);
        }
        b.enable_steady_tick(std::time::Duration::from_millis(120));
        b
    };
    bar.set_message("reading");
    let mut sections = local_io::read_sections(&input)?;
    let repairs = sections
        .validate(&ValidationOptions {
            fix_repeated: args.fix_repeated,
            planarity: Planarity::Report,
        })
        .map_err(|e| format!("{}: {e}", input.display()))?;
    if !args.quiet {
        for r in &repairs {
            bar.suspend(|| eprintln!("{}: note: {r:?}", input.display()));
        }
    }
    let t_read = t_start.elapsed().as_secs_f64();
    let opts = IsmOptions {
        polygonise: PolygoniseOptions {
            cell: args.cell,
            ..PolygoniseOptions::default()
        },
        ..IsmOptions::default()
    };
    let result = reconstruct_with_progress(&sections, &opts, &mut |s| {
        bar.inc(1);
        bar.set_message(match s {
            Stage::Constraints => "constraints",
            Stage::Solve => "solving (8.4)",
            Stage::Polygonise => "polygonising",
        });
    })
    .map_err(|e| format!("{}: {e}", input.display()))?;
    bar.set_message("checking the mesh");
    let t_check = Instant::now();
    let report = require_ok(&result.mesh).map_err(|e| format!("ISM output refused: {e}"))?;
    let check_s = t_check.elapsed().as_secs_f64();
    bar.set_message("writing");
    let t_write = Instant::now();
    let bytes = local_io::write_mesh(&output, &result.mesh)?;
    let write_s = t_write.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let cs = &result.constraints;
    let count = |k: ConstraintKind| cs.constraints.iter().filter(|c| c.kind == k).count();
    if let Some(stats) = &args.stats {
        let json = serde_json::json!({
            "method": "ism",
            "input": input.display().to_string(),
            "output": output.display().to_string(),
            "sections": sections.sections.len(),
            "contours": sections.sections.iter().map(|s| s.contours.len()).sum::<usize>(),
            "input_vertices": cs.input_vertices,
            "constraints": {
                "total": cs.constraints.len(),
                "boundary": count(ConstraintKind::Boundary),
                "inner": count(ConstraintKind::Inner),
                "outer": count(ConstraintKind::Outer),
                "merged_points": cs.merged_points,
                "merged_groups": cs.merged_groups,
                "dropped_margins": cs.dropped_margins,
            },
            "solver": result.fit.implicit.solver().name(),
            "residual": result.fit.residual,
            "lattice": {
                "cell": result.polygonise.cell,
                "dims": result.polygonise.dims,
                "evaluations": result.polygonise.evaluations,
                "surface_cells": result.polygonise.surface_cells,
            },
            "seconds": {
                "read": t_read,
                "constraints": result.timings.constraints,
                "solve": result.timings.solve,
                "polygonise": result.timings.polygonise,
                "check": check_s,
                "write": write_s,
                "total": t_start.elapsed().as_secs_f64(),
            },
            "output_size": {
                "vertices": result.mesh.vertices.len(),
                "triangles": result.mesh.triangles.len(),
                "components": report.components.len(),
                "bytes": bytes,
            },
        });
        std::fs::write(stats, serde_json::to_string_pretty(&json)? + "\n")
            .map_err(|e| format!("{}: {e}", stats.display()))?;
    }
    if !args.quiet {
        eprintln!(
            "{}: {} constraints, {} solver, residual {:.2e}, {} triangles in {} shell(s) → {}",
            input.display(),
            cs.constraints.len(),
            result.fit.implicit.solver().name(),
            result.fit.residual,
            result.mesh.triangles.len(),
            report.components.len(),
            output.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// Minimal readers and writers used by this command until the crate's `io` ones land.
pub mod local_io {
    use super::*;
    use crate::contour::{PlanarContour, Plane, Section, SourceRef};
    use crate::io::ReadErrorKind;
    use crate::mesh::TriMesh;
    use crate::predicates::Point3;
    use std::collections::HashMap;
    use std::io::Write;

    /// Refuse counts above this before allocating.
    const MAX_COUNT: u64 = 50_000_000;

    struct Tokens<'a> {
        toks: Vec<(usize, &'a str)>,
        pos: usize,
        file: &'a Path,
    }

    impl<'a> Tokens<'a> {
        fn new(text: &'a str, file: &'a Path) -> Self {
            let toks = text
                .lines()
                .enumerate()
                .flat_map(|(i, l)| {
                    l.split('#')
                        .next()
                        .unwrap_or("")
                        .split_whitespace()
                        .map(move |t| (i + 1, t))
                })
                .collect();
            Tokens { toks, pos: 0, file }
        }
        fn err(&self, kind: ReadErrorKind) -> ReadError {
            let line = self
                .toks
                .get(self.pos.min(self.toks.len().saturating_sub(1)))
                .map(|t| t.0)
                .unwrap_or(1);
            ReadError::new(kind).in_file(self.file).at_line(line)
        }
        fn peek(&self) -> Option<&'a str> {
            self.toks.get(self.pos).map(|t| t.1)
        }
        fn line(&self) -> usize {
            self.toks.get(self.pos).map(|t| t.0).unwrap_or(0)
        }
        fn next(&mut self, what: &str) -> Result<&'a str, ReadError> {
            match self.toks.get(self.pos) {
                Some(t) => {
                    self.pos += 1;
                    Ok(t.1)
                }
                None => Err(self.err(ReadErrorKind::UnexpectedEof {
                    expected: what.into(),
                })),
            }
        }
        fn num(&mut self, what: &str) -> Result<f64, ReadError> {
            let t = self.next(what)?;
            let v: f64 = t.parse().map_err(|_| {
                self.pos -= 1;
                self.err(ReadErrorKind::BadNumber { token: t.into() })
            })?;
            if !v.is_finite() {
                return Err(self.err(ReadErrorKind::NonFinite { value: v }));
            }
            if !crate::predicates::EXACT_RANGE.contains(v) {
                return Err(self.err(ReadErrorKind::OutOfRange { value: v }));
            }
            Ok(v)
        }
        fn count(&mut self, what: &str) -> Result<usize, ReadError> {
            let t = self.next(what)?;
            let v: u64 = t.parse().map_err(|_| {
                self.pos -= 1;
                self.err(ReadErrorKind::BadNumber { token: t.into() })
            })?;
            if v > MAX_COUNT {
                return Err(self.err(ReadErrorKind::CountTooLarge {
                    what: what.into(),
                    count: v,
                    limit: MAX_COUNT,
                }));
            }
            Ok(v as usize)
        }
        fn keyword(&mut self, k: &str) -> Result<(), ReadError> {
            let t = self.next(k)?;
            if t.eq_ignore_ascii_case(k) {
                Ok(())
            } else {
                self.pos -= 1;
                Err(self.err(ReadErrorKind::Syntax(format!("expected '{k}', found '{t}'"))))
            }
        }
    }

    /// Reads `.slc`/`.cnt` (SLC 0 / SLC 1 / plain Nuages) or `.contour`.
    pub fn read_sections(path: &Path) -> Result<CrossSections, ReadError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ReadError::new(ReadErrorKind::Io(e.to_string())).in_file(path))?;
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
        {
            Some("contour") => read_contour(&text, path),
            Some("slc") | Some("cnt") => read_slc(&text, path),
            _ => Err(ReadError::new(ReadErrorKind::Unsupported(
                "input format (use .slc, .cnt or .contour)".into(),
            ))
            .in_file(path)),
        }
    }

    fn read_slc(text: &str, path: &Path) -> Result<CrossSections, ReadError> {
        let mut t = Tokens::new(text, path);
        let mut arbitrary = false;
        if t.peek().is_some_and(|s| s.eq_ignore_ascii_case("SLC")) {
            t.next("SLC")?;
            arbitrary = match t.next("SLC kind")? {
                "0" => false,
                "1" => true,
                k => {
                    t.pos -= 1;
                    return Err(t.err(ReadErrorKind::Syntax(format!("unknown SLC kind '{k}'"))));
                }
            };
        }
        t.keyword("S")?;
        let slices = t.count("slice count")?;
        let mut sections = Vec::new();
        let mut index = 0usize;
        for _ in 0..slices {
            t.keyword("v")?;
            let nv = t.count("vertex count")?;
            let (origin, normal) = if arbitrary {
                t.keyword("o")?;
                let o = Point3::new(t.num("o x")?, t.num("o y")?, t.num("o z")?);
                t.keyword("n")?;
                let n = Point3::new(t.num("n x")?, t.num("n y")?, t.num("n z")?);
                (o, n)
            } else {
                t.keyword("z")?;
                let z = t.num("z")?;
                (Point3::new(0.0, 0.0, z), Point3::new(0.0, 0.0, 1.0))
            };
            let plane = Plane { origin, normal };
            let mut contours = Vec::new();
            let mut got = 0usize;
            while t.peek() == Some("{") {
                let line = t.line();
                t.next("{")?;
                let mut pts = Vec::new();
                while t.peek() != Some("}") {
                    if got >= nv {
                        return Err(t.err(ReadErrorKind::CountMismatch {
                            what: "slice vertices".into(),
                            declared: nv as u64,
                            found: got as u64 + 1,
                        }));
                    }
                    let x = t.num("x")?;
                    let y = t.num("y")?;
                    let p = if arbitrary {
                        Point3::new(x, y, t.num("z")?)
                    } else {
                        Point3::new(x, y, origin.z)
                    };
                    pts.push(p);
                    got += 1;
                }
                t.next("}")?;
                contours.push(PlanarContour {
                    plane,
                    points: pts,
                    source: SourceRef {
                        file: Some(path.to_path_buf()),
                        line: Some(line),
                        contour_index: index,
                    },
                });
                index += 1;
            }
            if got != nv {
                return Err(t.err(ReadErrorKind::CountMismatch {
                    what: "slice vertices".into(),
                    declared: nv as u64,
                    found: got as u64,
                }));
            }
            if !contours.is_empty() {
                sections.push(Section { plane, contours });
            }
        }
        Ok(CrossSections { sections })
    }

    /// `.contour`: per plane `a b c d`, `nV nE`, nV vertices, nE edges `i j m1 m2`; the edges are
    /// chained into closed loops. The plane passes through the vertices (its `d` sign
    /// convention varies between files): the origin is the first vertex.
    fn read_contour(text: &str, path: &Path) -> Result<CrossSections, ReadError> {
        let mut t = Tokens::new(text, path);
        let planes = t.count("plane count")?;
        let mut sections = Vec::new();
        let mut index = 0usize;
        for _ in 0..planes {
            let line = t.line();
            let normal = Point3::new(t.num("a")?, t.num("b")?, t.num("c")?);
            let _d = t.num("d")?;
            let nv = t.count("vertex count")?;
            let ne = t.count("edge count")?;
            let mut verts = Vec::with_capacity(nv.min(1 << 20));
            for _ in 0..nv {
                verts.push(Point3::new(t.num("x")?, t.num("y")?, t.num("z")?));
            }
            let mut next: HashMap<usize, usize> = HashMap::new();
            let mut degree: HashMap<usize, usize> = HashMap::new();
            let mut order = Vec::new();
            for _ in 0..ne {
                let i = t.count("edge start")?;
                let j = t.count("edge end")?;
                t.num("material")?;
                t.num("material")?;
                if i >= nv || j >= nv {
                    return Err(t.err(ReadErrorKind::Syntax(format!(
                        "edge ({i}, {j}) refers to a vertex ≥ {nv}"
                    ))));
                }
                *degree.entry(i).or_default() += 1;
                *degree.entry(j).or_default() += 1;
                if next.insert(i, j).is_some() {
                    return Err(t.err(ReadErrorKind::Unsupported(format!(
                        "vertex {i} starts two edges (junction curves are not supported)"
                    ))));
                }
                order.push(i);
            }
            if let Some((&v, _)) = degree.iter().find(|(_, d)| **d != 2) {
                return Err(ReadError::new(ReadErrorKind::Unsupported(format!(
                    "vertex {v} of the plane starting at line {line} is not on one closed curve"
                )))
                .in_file(path)
                .at_line(line));
            }
            let Some(&origin) = verts.first() else {
                continue;
            };
            let plane = Plane { origin, normal };
            let mut used = vec![false; nv];
            let mut contours = Vec::new();
            for &s in &order {
                if used[s] {
                    continue;
                }
                let mut pts = Vec::new();
                let mut v = s;
                while !used[v] {
                    used[v] = true;
                    pts.push(verts[v]);
                    v = match next.get(&v) {
                        Some(&w) => w,
                        None => break,
                    };
                }
                contours.push(PlanarContour {
                    plane,
                    points: pts,
                    source: SourceRef {
                        file: Some(path.to_path_buf()),
                        line: Some(line),
                        contour_index: index,
                    },
                });
                index += 1;
            }
            if !contours.is_empty() {
                sections.push(Section { plane, contours });
            }
        }
        Ok(CrossSections { sections })
    }

    /// Writes `.off`, `.obj` or ASCII `.ply` by extension; returns the bytes written.
    pub fn write_mesh(path: &Path, m: &TriMesh) -> Result<u64, Box<dyn std::error::Error + Send + Sync>> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .unwrap_or_default();
        let mut s = String::new();
        use std::fmt::Write as _;
        match ext.as_str() {
            "off" => {
                writeln!(s, "OFF\n{} {} 0", m.vertices.len(), m.triangles.len())?;
                for p in &m.vertices {
                    writeln!(s, "{:?} {:?} {:?}", p.x, p.y, p.z)?;
                }
                for t in &m.triangles {
                    writeln!(s, "3 {} {} {}", t[0], t[1], t[2])?;
                }
            }
            "obj" => {
                for p in &m.vertices {
                    writeln!(s, "v {:?} {:?} {:?}", p.x, p.y, p.z)?;
                }
                for t in &m.triangles {
                    writeln!(s, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
                }
            }
            "ply" => {
                writeln!(
                    s,
                    "ply\nformat ascii 1.0\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nelement face {}\nproperty list uchar int vertex_indices\nend_header",
                    m.vertices.len(),
                    m.triangles.len()
                )?;
                for p in &m.vertices {
                    writeln!(s, "{:?} {:?} {:?}", p.x, p.y, p.z)?;
                }
                for t in &m.triangles {
                    writeln!(s, "3 {} {} {}", t[0], t[1], t[2])?;
                }
            }
            _ => {
                return Err(format!(
                    "{}: unsupported output format (use .off, .obj or .ply)",
                    path.display()
                )
                .into());
            }
        }
        let mut f = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
        f.write_all(s.as_bytes())
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(s.len() as u64)
    }
}
