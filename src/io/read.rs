//! One entry point for every contour format: [`read_contours`] (by file extension) and
//! [`read_contours_from_bytes`] (no filesystem, for fuzzing).
//!
//! Formats: SLC / CNT (Nuages, as CGAL reads it; [`super::slc`]), `.contour` (Liu/Ju
//! cross-section networks; [`super::contour_file`]) and DICOM RT Structure Sets
//! ([`super::rtstruct`]).
//!
//! # Design: both views
//! A [`ContourInput`] always carries the arbitrary-plane view ([`CrossSections`], what the ISM
//! takes) and, when all planes are exactly parallel, the parallel view ([`ContourStack`], what
//! the PSM takes). Both are validated (SPEC.md §1) and oriented (outer walls counter-clockwise
//! seen from the +normal / +z side, holes clockwise), each with its nesting forests. Parallel
//! formats (SLC 0, CNT, RT) are read as a stack, levels sorted by z, and lifted exactly to the
//! section view; arbitrary-plane formats (SLC 1, `.contour`) are read as sections and turned
//! into a stack by [`CrossSections::to_stack`] when their planes are parallel (exactly kept for
//! z = const planes, rotated otherwise, and then validated again: if the rotated stack fails
//! validation, `stack` is `None` and `stack_refusal` says why).
//!
//! Errors carry the file, the 1-based line of the offending vertex (text formats) and the
//! contour's index in file order.

use super::error::{ReadError, ReadErrorKind};
use crate::contour::{
    ContourError, ContourStack, CrossSections, NestingForest, Planarity, Repair, StackConversion,
    ValidationOptions,
};
use std::path::Path;

/// The input formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// `.slc`: Nuages slices with an optional `SLC 0` / `SLC 1` header.
    Slc,
    /// `.cnt`: plain Nuages contours (no `SLC` line; a header is accepted too).
    Cnt,
    /// `.contour`: Liu/Ju cross-section networks.
    Contour,
    /// `.dcm`: DICOM RT Structure Set.
    RtStruct,
}

impl Format {
    /// The format of a path, by its extension (case-insensitive).
    pub fn of_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "slc" => Some(Format::Slc),
            "cnt" => Some(Format::Cnt),
            "contour" => Some(Format::Contour),
            "dcm" => Some(Format::RtStruct),
            _ => None,
        }
    }
    /// A short name.
    pub fn name(self) -> &'static str {
        match self {
            Format::Slc => "SLC",
            Format::Cnt => "CNT",
            Format::Contour => "contour",
            Format::RtStruct => "RTSTRUCT",
        }
    }
}

/// Options of the readers.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ReadOptions {
    /// RT Structure Sets: the ROI to read, by name or number (required for a `.dcm`).
    pub roi: Option<String>,
    /// Remove repeated consecutive points (each removal reported in [`ContourInput::repairs`])
    /// instead of refusing them.
    pub fix_repeated: bool,
    /// Oblique planes whose vertices are not exactly coplanar: report (default) or refuse.
    pub planarity: Planarity,
    /// `.contour` files: the material whose bounding curves are read (default: the smallest
    /// non-zero label present).
    pub material: Option<u32>,
}

impl ReadOptions {
    fn validation(&self) -> ValidationOptions {
        ValidationOptions {
            fix_repeated: self.fix_repeated,
            planarity: self.planarity,
        }
    }
}

/// Validated, oriented contours with both views (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct ContourInput {
    pub format: Format,
    /// Arbitrary-plane view (always).
    pub sections: CrossSections,
    /// Nesting forests of `sections`, one per section.
    pub section_forests: Vec<NestingForest>,
    /// Parallel view, when all planes are exactly parallel.
    pub stack: Option<ContourStack>,
    /// Nesting forests of `stack`, one per level.
    pub stack_forests: Vec<NestingForest>,
    /// How the stack was obtained from sections (`None` when the format is parallel).
    pub conversion: Option<StackConversion>,
    /// Why a parallel-plane input has no stack (its rotated stack failed validation).
    pub stack_refusal: Option<ReadError>,
    /// Consented repairs and accepted deviations, all reported.
    pub repairs: Vec<Repair>,
    /// `.contour` files: the material labels found, and the one read.
    pub materials: Vec<u32>,
    pub material: Option<u32>,
    /// RT files: the ROI read (name).
    pub roi: Option<String>,
}

impl ContourInput {
    /// The stack, or an error saying why there is none (for the PSM).
    pub fn stack_or_err(&self) -> Result<&ContourStack, ReadError> {
        match (&self.stack, &self.stack_refusal) {
            (Some(s), _) => Ok(s),
            (None, Some(e)) => Err(e.clone()),
            (None, None) => Err(ReadError::new(ReadErrorKind::Unsupported(
                "the contours are not on parallel planes, which the PSM needs (--method ism or \
                 --method auto reconstruct them with the implicit method)"
                    .into(),
            ))),
        }
    }
}

/// Per-vertex 1-based lines, indexed by the contour's index in file order (text formats).
pub(crate) type LineTable = Vec<Vec<u32>>;

/// Turns a validation error into a [`ReadError`] with the offending vertex's line.
pub(crate) fn locate(e: ContourError, lines: Option<&LineTable>, file: Option<&Path>) -> ReadError {
    let line = e
        .contour
        .and(e.defect.vertex())
        .and_then(|v| {
            lines
                .and_then(|t| t.get(e.source.contour_index))
                .and_then(|l| l.get(v))
                .map(|&l| l as usize)
        })
        .or(e.source.line);
    let mut r = ReadError::from(e);
    r.line = line;
    if r.file.is_none() {
        r.file = file.map(Path::to_path_buf);
    }
    r
}

/// What a format reader produces before validation.
pub(crate) enum Raw {
    Stack(ContourStack),
    Sections(CrossSections),
}

/// A format reader's result: geometry plus the line table and format extras.
pub(crate) struct RawInput {
    pub raw: Raw,
    pub lines: Option<LineTable>,
    pub materials: Vec<u32>,
    pub material: Option<u32>,
    pub roi: Option<String>,
    /// What the reader itself left out or accepted, reported with the validation's repairs.
    pub notes: Vec<Repair>,
}

/// Validates and orients a reader's result into both views.
pub(crate) fn finish(
    format: Format,
    input: RawInput,
    options: &ReadOptions,
    file: Option<&Path>,
) -> Result<ContourInput, ReadError> {
    let vopts = options.validation();
    let lines = input.lines.as_ref();
    let loc = |e: ContourError| locate(e, lines, file);
    let mut repairs = input.notes;
    let (sections, section_forests, stack, stack_forests, conversion, stack_refusal);
    match input.raw {
        Raw::Stack(mut st) => {
            if let Some(i) = (1..st.levels.len()).find(|&i| st.levels[i].z < st.levels[i - 1].z) {
                repairs.push(Repair::LevelsSorted {
                    slice: i,
                    z: st.levels[i].z,
                });
            }
            st.levels.sort_by(|a, b| a.z.total_cmp(&b.z));
            let (forests, r) = st.prepare(&vopts).map_err(loc)?;
            repairs.extend(r);
            for (level, l) in st.levels.iter().enumerate() {
                if l.contours.is_empty() {
                    repairs.push(Repair::LevelWithoutContours { level, z: l.z });
                }
            }
            let mut cs = st.to_sections();
            section_forests = cs.orient();
            sections = cs;
            stack = Some(st);
            stack_forests = forests;
            conversion = None;
            stack_refusal = None;
        }
        Raw::Sections(mut cs) => {
            let (forests, r) = cs.prepare(&vopts).map_err(loc)?;
            repairs.extend(r);
            section_forests = forests;
            match cs.to_stack() {
                Some((mut st, conv)) => {
                    if let StackConversion::Rotated { max_offset, .. } = &conv {
                        repairs.push(Repair::Rotated {
                            levels: st.levels.len(),
                            max_offset: *max_offset,
                        });
                    }
                    // Repeats were already handled on the sections.
                    match st.prepare(&ValidationOptions {
                        fix_repeated: false,
                        ..vopts
                    }) {
                        Ok((f, _)) => {
                            stack = Some(st);
                            stack_forests = f;
                            stack_refusal = None;
                        }
                        Err(e) => {
                            stack = None;
                            stack_forests = Vec::new();
                            stack_refusal = Some(loc(e));
                        }
                    }
                    conversion = Some(conv);
                }
                None => {
                    stack = None;
                    stack_forests = Vec::new();
                    conversion = None;
                    stack_refusal = None;
                }
            }
            sections = cs;
        }
    }
    if let Some(st) = &stack {
        let zs: Vec<f64> = st.levels.iter().map(|l| l.z).collect();
        repairs.extend(crate::contour::close_levels(&zs));
    }
    // The notes name the place as the errors do: the file, and the removed vertex's own line.
    for r in &mut repairs {
        let (source, vertex) = match r {
            Repair::RemovedRepeated { source, vertex, .. }
            | Repair::RemovedClosingPoint { source, vertex, .. }
            | Repair::RemovedSpike { source, vertex, .. } => (source, Some(*vertex)),
            Repair::NotExactlyPlanar { source, .. }
            | Repair::PlaneWithoutMaterial { source, .. }
            | Repair::SplitKeyhole { source, .. } => (source, None),
            Repair::Rotated { .. }
            | Repair::LevelWithoutContours { .. }
            | Repair::LevelsSorted { .. }
            | Repair::CloseLevels { .. } => continue,
        };
        if source.file.is_none() {
            source.file = file.map(Path::to_path_buf);
        }
        if let Some(l) = vertex.and_then(|v| {
            lines
                .and_then(|t| t.get(source.contour_index))
                .and_then(|l| l.get(v))
        }) {
            source.line = Some(*l as usize);
        }
    }
    Ok(ContourInput {
        format,
        sections,
        section_forests,
        stack,
        stack_forests,
        conversion,
        stack_refusal,
        repairs,
        materials: input.materials,
        material: input.material,
        roi: input.roi,
    })
}

/// Reads, validates and orients a contour file, choosing the format by extension
/// (`.slc .cnt .contour .dcm`, case-insensitive).
pub fn read_contours(path: &Path, options: &ReadOptions) -> Result<ContourInput, ReadError> {
    let format = Format::of_path(path).ok_or_else(|| {
        ReadError::new(ReadErrorKind::Unsupported(
            "unknown contour file extension (expected .slc, .cnt, .contour or .dcm)".into(),
        ))
        .in_file(path)
    })?;
    let bytes = std::fs::read(path)
        .map_err(|e| ReadError::new(ReadErrorKind::Io(e.to_string())).in_file(path))?;
    read_contours_from_bytes_in(&bytes, format, options, Some(path))
}

/// [`read_contours`] on bytes already in memory, with the format given (no filesystem).
pub fn read_contours_from_bytes(
    bytes: &[u8],
    format: Format,
    options: &ReadOptions,
) -> Result<ContourInput, ReadError> {
    read_contours_from_bytes_in(bytes, format, options, None)
}

fn read_contours_from_bytes_in(
    bytes: &[u8],
    format: Format,
    options: &ReadOptions,
    file: Option<&Path>,
) -> Result<ContourInput, ReadError> {
    let with_file = |e: ReadError| match file {
        Some(f) if e.file.is_none() => e.in_file(f),
        _ => e,
    };
    // An ROI choice that the format cannot honour would be ignored: refuse it instead.
    if options.roi.is_some() && format != Format::RtStruct {
        return Err(with_file(ReadError::new(ReadErrorKind::Unsupported(
            format!(
                "an ROI is chosen in RT Structure Sets (.dcm) only, and this is a {} file",
                format.name()
            ),
        ))));
    }
    let raw = match format {
        Format::Slc | Format::Cnt => {
            let text = text_of(bytes).map_err(with_file)?;
            super::slc::parse(text).map_err(with_file)?
        }
        Format::Contour => {
            let text = text_of(bytes).map_err(with_file)?;
            super::contour_file::parse(text, options.material).map_err(with_file)?
        }
        Format::RtStruct => {
            super::rtstruct::parse_for_surface(bytes, options.roi.as_deref()).map_err(with_file)?
        }
    };
    // Stamp the file into every SourceRef so later errors (PSM/ISM) can name it.
    let mut raw = raw;
    if let Some(f) = file {
        match &mut raw.raw {
            Raw::Stack(st) => {
                for c in st.levels.iter_mut().flat_map(|l| l.contours.iter_mut()) {
                    c.source.file = Some(f.to_path_buf());
                }
            }
            Raw::Sections(cs) => {
                for c in cs.sections.iter_mut().flat_map(|s| s.contours.iter_mut()) {
                    c.source.file = Some(f.to_path_buf());
                }
            }
        }
    }
    finish(format, raw, options, file).map_err(with_file)
}

fn text_of(bytes: &[u8]) -> Result<&str, ReadError> {
    std::str::from_utf8(bytes).map_err(|e| {
        // Line of the first invalid byte.
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        ReadError::new(ReadErrorKind::Syntax("not UTF-8 text".into())).at_line(line)
    })
}

/// Whitespace tokens with their 1-based lines; `{` and `}` are tokens of their own even when
/// glued to a number.
pub(crate) struct Tokens<'a> {
    toks: Vec<(&'a str, u32)>,
    pos: usize,
    last_line: u32,
}

impl<'a> Tokens<'a> {
    pub(crate) fn new(text: &'a str) -> Self {
        let mut toks = Vec::new();
        let mut last_line = 1;
        // Lines end with LF, CR LF or a lone CR (old Mac files), so that errors name the
        // right line whatever the file's line endings.
        // (`lines` takes LF and CR LF, dropping a final one; a final lone CR is dropped here.)
        let lines = text
            .strip_suffix('\r')
            .unwrap_or(text)
            .lines()
            .flat_map(|l| l.split('\r'));
        for (i, line) in lines.enumerate() {
            let ln = (i + 1) as u32;
            last_line = ln;
            // `#` comments are not part of SLC/CNT or .contour; none are accepted.
            for w in line.split_whitespace() {
                let mut rest = w;
                while !rest.is_empty() {
                    match rest.find(['{', '}']) {
                        Some(0) => {
                            toks.push((&rest[..1], ln));
                            rest = &rest[1..];
                        }
                        Some(k) => {
                            toks.push((&rest[..k], ln));
                            rest = &rest[k..];
                        }
                        None => {
                            toks.push((rest, ln));
                            rest = "";
                        }
                    }
                }
            }
        }
        Tokens {
            toks,
            pos: 0,
            last_line,
        }
    }
    pub(crate) fn remaining(&self) -> usize {
        self.toks.len() - self.pos
    }
    pub(crate) fn peek(&self) -> Option<(&'a str, u32)> {
        self.toks.get(self.pos).copied()
    }
    /// Line of the next token (or of the end of the text).
    pub(crate) fn line(&self) -> usize {
        self.peek().map_or(self.last_line, |t| t.1) as usize
    }
    pub(crate) fn next(&mut self, expected: &str) -> Result<(&'a str, u32), ReadError> {
        match self.toks.get(self.pos) {
            Some(&t) => {
                self.pos += 1;
                Ok(t)
            }
            None => Err(ReadError::new(ReadErrorKind::UnexpectedEof {
                expected: expected.into(),
            })
            .at_line(self.last_line as usize)),
        }
    }
    pub(crate) fn keyword(&mut self, kw: &str) -> Result<u32, ReadError> {
        let (t, l) = self.next(&format!("keyword {kw:?}"))?;
        if t.eq_ignore_ascii_case(kw) {
            Ok(l)
        } else {
            Err(ReadError::new(ReadErrorKind::Syntax(format!(
                "expected {kw:?}, found {t:?}"
            )))
            .at_line(l as usize))
        }
    }
    pub(crate) fn count(&mut self, what: &str) -> Result<(u64, u32), ReadError> {
        let (t, l) = self.next(what)?;
        t.parse::<u64>().map(|v| (v, l)).map_err(|_| {
            ReadError::new(ReadErrorKind::BadNumber { token: t.into() }).at_line(l as usize)
        })
    }
    pub(crate) fn number(&mut self, what: &str) -> Result<(f64, u32), ReadError> {
        let (t, l) = self.next(what)?;
        parse_f64(t)
            .map(|v| (v, l))
            .map_err(|kind| ReadError::new(kind).at_line(l as usize))
    }
}

/// A decimal number (Rust's correctly rounded parse; `inf`/`nan` spellings parse and are then
/// refused by validation as non-finite): `BadNumber` if it is not one. A number written with a
/// non-zero digit that rounds to zero (`1e-400`: below the smallest subnormal) is refused as
/// `TooSmall` rather than read as 0 without a word.
pub(crate) fn parse_f64(t: &str) -> Result<f64, ReadErrorKind> {
    let v = t
        .parse::<f64>()
        .map_err(|_| ReadErrorKind::BadNumber { token: t.into() })?;
    let mantissa = t.split(['e', 'E']).next().unwrap_or("");
    if v == 0.0 && mantissa.bytes().any(|c| (b'1'..=b'9').contains(&c)) {
        return Err(ReadErrorKind::TooSmall { token: t.into() });
    }
    Ok(v)
}

/// Refuses a declared count before allocating: `count` items of at least `min_tokens` tokens
/// each must fit in the `remaining` tokens.
pub(crate) fn check_count(
    what: &str,
    count: u64,
    min_tokens: u64,
    remaining: usize,
    line: u32,
) -> Result<usize, ReadError> {
    let limit = remaining as u64 / min_tokens.max(1);
    if count > limit {
        return Err(ReadError::new(ReadErrorKind::CountTooLarge {
            what: what.into(),
            count,
            limit,
        })
        .at_line(line as usize));
    }
    Ok(count as usize)
}
