//! SLC / CNT contour files (Nuages, as CGAL's `Reconstruction_from_slices_3` reads them), and
//! the SLC writer used by `delone slice`.
//!
//! Grammar (keywords case-insensitive, tokens separated by any whitespace, `{` and `}` may be
//! glued to numbers):
//!
//! ```text
//! [SLC 0|1]  S <slices>
//! per slice:  v <vertices in slice>  then  z <z>           (SLC 0, or no header: plain CNT)
//!                                    or    o x y z  n x y z   (SLC 1: plane origin and normal,
//!                                                              in either order)
//!             then { x y [z] … } blocks, one closed contour each, until the slice's vertex
//!             count is reached (the first point is not repeated)
//! ```
//!
//! Counts are checked against the data (`CountMismatch`) and refused before any allocation
//! when they could not fit in the rest of the file (`CountTooLarge`). `SLC 0` and CNT give a
//! [`ContourStack`]; `SLC 1` gives [`CrossSections`].

use super::error::{ReadError, ReadErrorKind};
use super::read::{LineTable, Raw, RawInput, Tokens, check_count};
use crate::contour::{
    Contour, ContourStack, CrossSections, Level, PlanarContour, Plane, Section, SourceRef,
};
use crate::predicates::{Point2, Point3};
use std::io::{self, Write};

/// Parses SLC/CNT text (no validation: see [`super::read::read_contours`]).
pub(crate) fn parse(text: &str) -> Result<RawInput, ReadError> {
    let mut t = Tokens::new(text);
    let mut mode = 0u64;
    if let Some((w, _)) = t.peek()
        && w.eq_ignore_ascii_case("SLC")
    {
        t.next("SLC")?;
        let (m, l) = t.count("SLC mode (0 or 1)")?;
        if m > 1 {
            return Err(ReadError::new(ReadErrorKind::Syntax(format!(
                "SLC mode must be 0 or 1, found {m}"
            )))
            .at_line(l as usize));
        }
        mode = m;
    }
    let dim: u64 = if mode == 0 { 2 } else { 3 };
    let l = t.keyword("S")?;
    let (slices, _) = t.count("number of slices")?;
    // A slice takes at least `v n z value` (4 tokens) or `v n o x y z n x y z` (10).
    let slices = check_count(
        "slices",
        slices,
        if mode == 0 { 4 } else { 10 },
        t.remaining(),
        l,
    )?;
    let mut lines: LineTable = Vec::new();
    let mut levels: Vec<Level> = Vec::with_capacity(slices);
    let mut sections: Vec<Section> = Vec::with_capacity(if mode == 1 { slices } else { 0 });
    let mut contour_index = 0usize;
    for _ in 0..slices {
        let vl = t.keyword("v")?;
        let (nv, nl) = t.count("number of vertices in the slice")?;
        let nv = check_count("vertices in a slice", nv, dim, t.remaining(), nl)?;
        let mut z = 0.0;
        let mut plane = Plane {
            origin: Point3::default(),
            normal: Point3::new(0.0, 0.0, 1.0),
        };
        if mode == 0 {
            t.keyword("z")?;
            let (value, zl) = t.number("slice z")?;
            if !value.is_finite() {
                return Err(ReadError::new(ReadErrorKind::NonFinite { value }).at_line(zl as usize));
            }
            z = value;
        } else {
            let mut seen_o = false;
            let mut seen_n = false;
            while !(seen_o && seen_n) {
                let (k, kl) = t.next("\"o\" or \"n\"")?;
                let mut xyz = [0.0; 3];
                for (c, what) in xyz.iter_mut().zip(["x", "y", "z"]) {
                    let (value, l) = t.number(what)?;
                    if !value.is_finite() {
                        return Err(
                            ReadError::new(ReadErrorKind::NonFinite { value }).at_line(l as usize)
                        );
                    }
                    *c = value;
                }
                let [x, y, zz] = xyz;
                if k.eq_ignore_ascii_case("o") && !seen_o {
                    plane.origin = Point3::new(x, y, zz);
                    seen_o = true;
                } else if k.eq_ignore_ascii_case("n") && !seen_n {
                    plane.normal = Point3::new(x, y, zz);
                    seen_n = true;
                } else {
                    return Err(ReadError::new(ReadErrorKind::Syntax(format!(
                        "expected \"o\" or \"n\" once each, found {k:?}"
                    )))
                    .at_line(kl as usize));
                }
            }
        }
        let mut consumed = 0usize;
        let mut contours2: Vec<Contour> = Vec::new();
        let mut contours3: Vec<PlanarContour> = Vec::new();
        while consumed < nv {
            let (b, bl) = t.next("\"{\"")?;
            if b != "{" {
                return Err(ReadError::new(ReadErrorKind::Syntax(format!(
                    "expected \"{{\" to open a contour, found {b:?}"
                )))
                .at_line(bl as usize));
            }
            let mut pts2 = Vec::new();
            let mut pts3 = Vec::new();
            let mut plines = Vec::new();
            loop {
                match t.peek() {
                    Some(("}", _)) => {
                        t.next("}")?;
                        break;
                    }
                    Some(_) => {
                        let (x, xl) = t.number("x")?;
                        let y = t.number("y")?.0;
                        if mode == 0 {
                            pts2.push(Point2::new(x, y));
                        } else {
                            let zz = t.number("z")?.0;
                            pts3.push(Point3::new(x, y, zz));
                        }
                        plines.push(xl);
                        if consumed + plines.len() > nv {
                            return Err(ReadError::new(ReadErrorKind::CountMismatch {
                                what: "vertices in slice (sum of contour sizes)".into(),
                                declared: nv as u64,
                                found: (consumed + plines.len()) as u64,
                            })
                            .at_line(xl as usize)
                            .in_contour(contour_index));
                        }
                    }
                    None => {
                        return Err(ReadError::new(ReadErrorKind::UnexpectedEof {
                            expected: "\"}\" closing the contour".into(),
                        })
                        .at_line(t.line())
                        .in_contour(contour_index));
                    }
                }
            }
            consumed += plines.len();
            let source = SourceRef {
                file: None,
                line: plines.first().map(|&l| l as usize).or(Some(bl as usize)),
                contour_index,
            };
            if mode == 0 {
                contours2.push(Contour {
                    points: pts2,
                    source,
                });
            } else {
                contours3.push(PlanarContour {
                    plane,
                    points: pts3,
                    source,
                });
            }
            lines.push(plines);
            contour_index += 1;
            if consumed == nv {
                break;
            }
        }
        let _ = vl;
        if mode == 0 {
            levels.push(Level {
                z,
                contours: contours2,
            });
        } else {
            sections.push(Section {
                plane,
                contours: contours3,
            });
        }
    }
    if let Some((w, l)) = t.peek() {
        return Err(ReadError::new(ReadErrorKind::Syntax(format!(
            "unexpected {w:?} after the last slice"
        )))
        .at_line(l as usize));
    }
    let raw = if mode == 0 {
        Raw::Stack(ContourStack { levels })
    } else {
        Raw::Sections(CrossSections { sections })
    };
    Ok(RawInput {
        raw,
        lines: Some(lines),
        materials: Vec::new(),
        material: None,
        roi: None,
        notes: Vec::new(),
    })
}

/// Writes a stack as `SLC 0` (coordinates in Rust's shortest round-trip notation, so reading
/// the file back gives the same f64 values).
pub fn write_slc(stack: &ContourStack, w: &mut impl Write) -> io::Result<()> {
    writeln!(w, "SLC 0")?;
    writeln!(w, "S {}", stack.levels.len())?;
    for l in &stack.levels {
        let n: usize = l.contours.iter().map(|c| c.points.len()).sum();
        writeln!(w, "v {n} z {:?}", l.z)?;
        for c in &l.contours {
            writeln!(w, "{{")?;
            for p in &c.points {
                writeln!(w, "{:?} {:?}", p.x, p.y)?;
            }
            writeln!(w, "}}")?;
        }
    }
    Ok(())
}

/// Writes cross sections as `SLC 1`.
pub fn write_slc_sections(cs: &CrossSections, w: &mut impl Write) -> io::Result<()> {
    writeln!(w, "SLC 1")?;
    writeln!(w, "S {}", cs.sections.len())?;
    for s in &cs.sections {
        let n: usize = s.contours.iter().map(|c| c.points.len()).sum();
        let (o, nn) = (s.plane.origin, s.plane.normal);
        writeln!(w, "v {n}")?;
        writeln!(w, "o {:?} {:?} {:?}", o.x, o.y, o.z)?;
        writeln!(w, "n {:?} {:?} {:?}", nn.x, nn.y, nn.z)?;
        for c in &s.contours {
            writeln!(w, "{{")?;
            for p in &c.points {
                writeln!(w, "{:?} {:?} {:?}", p.x, p.y, p.z)?;
            }
            writeln!(w, "}}")?;
        }
    }
    Ok(())
}
