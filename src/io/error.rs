//! The one error type of every reader: what is wrong and where (file, line, contour index).

use std::fmt;
use std::path::PathBuf;

/// A reader's refusal. `Display` gives one line: `file:line: contour k: defect`.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadError {
    pub file: Option<PathBuf>,
    /// 1-based line (text formats) where the defect was found.
    pub line: Option<usize>,
    /// 0-based index of the contour (in file order) the defect belongs to.
    pub contour: Option<usize>,
    pub kind: ReadErrorKind,
}

/// What is wrong. New kinds are added at the end.
#[derive(Debug, Clone, PartialEq)]
pub enum ReadErrorKind {
    /// The file could not be opened or read.
    Io(String),
    /// The file ended while `expected` was still due.
    UnexpectedEof { expected: String },
    /// A token or structure that the grammar does not allow.
    Syntax(String),
    /// A token that should be a number and is not.
    BadNumber { token: String },
    /// A number written with a non-zero digit that rounds to 0 in f64 (`1e-400`).
    TooSmall { token: String },
    /// A declared count disagrees with the data.
    CountMismatch {
        what: String,
        declared: u64,
        found: u64,
    },
    /// A declared count too large to be believed (refused before allocating).
    CountTooLarge {
        what: String,
        count: u64,
        limit: u64,
    },
    /// A coordinate that is NaN or infinite.
    NonFinite { value: f64 },
    /// A coordinate outside `predicates::EXACT_RANGE`.
    OutOfRange { value: f64 },
    /// A contour that fails validation (see `contour::ContourDefect`).
    InvalidContour(String),
    /// DICOM-level problem (missing element, wrong value representation, not an RT Structure
    /// Set, …).
    Dicom(String),
    /// The requested ROI does not exist; lists the ones that do.
    NoSuchRoi {
        requested: String,
        available: Vec<String>,
    },
    /// Something valid in the format that this tool does not handle.
    Unsupported(String),
    /// A contour (or level) that fails validation, typed: `level` is the level's (section's)
    /// index after reading (levels sorted by z for parallel formats).
    Contour {
        level: usize,
        defect: crate::contour::ContourDefect,
    },
    /// `.contour` files: a vertex of the chosen material's boundary where the boundary does
    /// not pass exactly once (degree ≠ 2: a junction of several materials' curves, or an
    /// open curve end). `plane` is the 0-based plane index, `vertex` the plane-local index.
    Junction {
        plane: usize,
        vertex: usize,
        degree: usize,
    },
    /// DICOM RT: the ROI has contours of a geometric type that cannot bound a surface
    /// (OPEN_PLANAR, POINT, …), and a surface was asked for.
    /// `count` of its `total` contours have that type; the error's `contour` is the first.
    NotClosedPlanar {
        roi: String,
        geometric_type: String,
        count: u32,
        total: u32,
    },
    /// DICOM RT: the ROI has no contours.
    EmptyRoi { roi: String },
    /// DICOM RT: several ROIs of StructureSetROISequence have the same ROINumber, so the
    /// ROIContourSequence items referencing that number cannot be attributed to one of them.
    /// `rois` lists them as `number "name"`.
    DuplicateRoiNumber { number: i64, rois: Vec<String> },
    /// DICOM RT: the requested ROI matches several ROIs (the same name, several names equal
    /// up to case, or one ROI's name and another's number); `candidates` as `number "name"`.
    AmbiguousRoi {
        requested: String,
        candidates: Vec<String>,
    },
    /// A value that is not what its element requires (a decimal string for ContourData, a
    /// non-negative integer string for NumberOfContourPoints): the element, the 0-based index
    /// of the value in it, and the value as written.
    BadValue {
        element: &'static str,
        index: usize,
        text: String,
    },
    /// DICOM: the file's transfer syntax (its UID and name) is not one this reader decodes.
    UnsupportedTransferSyntax { uid: String, name: String },
    /// RT Structure Set: a contour lies on a plane of constant x or y (sagittal, coronal) while
    /// others do not: an ROI's contours must be all axial (z = const), all sagittal or all
    /// coronal.
    NotAxial { axis: char, value: f64 },
    /// Meshes: a polygon face (0-based `face`, of `vertices` vertices) that cannot be cut into
    /// triangles ([`crate::io::polygon_face`]): it names a vertex twice, or it is not a simple
    /// polygon.
    BadFace {
        face: usize,
        vertices: usize,
        reason: String,
    },
}

impl ReadError {
    pub fn new(kind: ReadErrorKind) -> Self {
        ReadError {
            file: None,
            line: None,
            contour: None,
            kind,
        }
    }
    pub fn at_line(mut self, line: usize) -> Self {
        self.line = Some(line);
        self
    }
    pub fn in_contour(mut self, contour: usize) -> Self {
        self.contour = Some(contour);
        self
    }
    pub fn in_file(mut self, file: impl Into<PathBuf>) -> Self {
        self.file = Some(file.into());
        self
    }
}

/// Text from a file (a DICOM string, a token) inside a message: control characters escaped,
/// so that every error stays one line (the CLI prints one line per error).
fn one_line(s: &str) -> std::borrow::Cow<'_, str> {
    if !s.chars().any(char::is_control) {
        return s.into();
    }
    s.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect::<String>()
        .into()
}

impl fmt::Display for ReadErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use ReadErrorKind::*;
        match self {
            Io(m) => write!(f, "cannot read: {}", one_line(m)),
            UnexpectedEof { expected } => write!(f, "unexpected end of file: expected {expected}"),
            Syntax(m) => write!(f, "syntax error: {}", one_line(m)),
            BadNumber { token } => write!(f, "not a number: {token:?}"),
            TooSmall { token } => write!(
                f,
                "{token:?} is too small for a double (it would be read as 0)"
            ),
            CountMismatch {
                what,
                declared,
                found,
            } => write!(f, "{what}: declared {declared}, found {found}"),
            CountTooLarge { what, count, limit } => {
                write!(
                    f,
                    "{what}: count {count} exceeds the limit {limit}: the rest of the file holds \
                     at most {limit} (is it truncated, or the count wrong?)"
                )
            }
            NonFinite { value } => write!(f, "coordinate {value} is not finite"),
            OutOfRange { value } => write!(
                f,
                "coordinate {value:e} is outside the exact range (zero or magnitude in [{:e}, {:e}])",
                crate::predicates::EXACT_RANGE.min_abs,
                crate::predicates::EXACT_RANGE.max_abs
            ),
            InvalidContour(m) => write!(f, "invalid contour: {}", one_line(m)),
            Dicom(m) => write!(f, "DICOM: {}", one_line(m)),
            NoSuchRoi {
                requested,
                available,
            } => write!(
                f,
                "no ROI {requested:?}; available: {}",
                one_line(&available.join(", "))
            ),
            Unsupported(m) => write!(f, "unsupported: {}", one_line(m)),
            Contour { level, defect } => write!(f, "level {level}: {defect}"),
            Junction {
                plane,
                vertex,
                degree,
            } => write!(
                f,
                "plane {plane}: vertex {vertex} has degree {degree} on the material's boundary (junction or open curve)"
            ),
            NotClosedPlanar {
                roi,
                geometric_type,
                count,
                total,
            } => write!(
                f,
                "ROI {roi:?}: {count} of its {total} contours {} {} (this one is the first), \
                 which cannot bound a surface (a surface needs CLOSED_PLANAR contours)",
                if *count == 1 { "is" } else { "are" },
                one_line(geometric_type)
            ),
            EmptyRoi { roi } => write!(f, "ROI {roi:?} has no contours"),
            DuplicateRoiNumber { number, rois } => write!(
                f,
                "ROI number {number} is shared by {} in StructureSetROISequence: the \
                 ROIContourSequence items referencing {number} cannot be attributed to one of them",
                one_line(&rois.join(", "))
            ),
            AmbiguousRoi {
                requested,
                candidates,
            } => write!(
                f,
                "ROI {:?} is ambiguous: it matches {}; choose one by number",
                one_line(requested),
                one_line(&candidates.join(", "))
            ),
            BadFace {
                face,
                vertices,
                reason,
            } => write!(
                f,
                "face {face} ({vertices} vertices) cannot be cut into triangles: {}",
                one_line(reason)
            ),
            NotAxial { axis, value } => write!(
                f,
                "the contour lies on the plane {axis} = {value} ({}) while others do not: an \
                 ROI's contours must be all axial (z = const), all sagittal or all coronal",
                if *axis == 'x' { "sagittal" } else { "coronal" }
            ),
            BadValue {
                element,
                index,
                text,
            } => write!(
                f,
                "{element} value {index} is {:?}, not {}",
                one_line(text),
                match *element {
                    "ContourData" => "a decimal string (DS)",
                    "NumberOfContourPoints" => "a non-negative integer string (IS)",
                    _ => "a valid value",
                }
            ),
            UnsupportedTransferSyntax { uid, name } => write!(
                f,
                "unsupported transfer syntax {} ({})",
                one_line(uid),
                one_line(name)
            ),
        }
    }
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{}", file.display())?;
            if let Some(line) = self.line {
                write!(f, ":{line}")?;
            }
            write!(f, ": ")?;
        } else if let Some(line) = self.line {
            write!(f, "line {line}: ")?;
        }
        if let Some(c) = self.contour {
            write!(f, "contour {c}: ")?;
        }
        write!(f, "{}", self.kind)
    }
}

impl std::error::Error for ReadError {}

impl From<crate::contour::ContourError> for ReadError {
    /// File and line from the contour's [`crate::contour::SourceRef`] (the line of its first
    /// point: readers that know each vertex's line refine it), contour index in file order.
    fn from(e: crate::contour::ContourError) -> Self {
        ReadError {
            file: e.source.file.clone(),
            line: e.source.line,
            contour: e.contour.map(|_| e.source.contour_index),
            kind: ReadErrorKind::Contour {
                level: e.level,
                defect: e.defect,
            },
        }
    }
}
