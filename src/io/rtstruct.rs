//! DICOM RT Structure Set (RTSTRUCT) contours, read with `dicom-object`.
//!
//! Structure: StructureSetROISequence (3006,0020) items give ROINumber (3006,0022) and
//! ROIName (3006,0026); ROIContourSequence (3006,0039) items give ReferencedROINumber
//! (3006,0084) and a ContourSequence (3006,0040) whose items carry ContourGeometricType
//! (3006,0042), NumberOfContourPoints (3006,0046) and ContourData (3006,0050), a flat
//! x\y\z list in patient millimetres. Closure is implicit.
//!
//! * The file may have the 128-byte preamble and `DICM` magic, only the magic, or neither (a
//!   bare data set, as pydicom writes with `write_like_original`). With the magic, the file
//!   meta group's TransferSyntaxUID decides: implicit VR little endian, explicit VR little or
//!   big endian, deflated explicit VR little endian (inflated here, at most 256 MiB, then
//!   read as explicit little endian), and the encapsulated-pixel-data syntaxes the DICOM
//!   registry knows (their data set is explicit VR little endian); any other UID is refused
//!   with [`ReadErrorKind::UnsupportedTransferSyntax`]. A bare data set is read in explicit VR
//!   little endian when its first element header carries a VR, in implicit VR little endian
//!   otherwise.
//! * Element lengths are trusted by `dicom-parser` (it reserves and zero-fills what a length
//!   declares before reading): a corrupted length in a 12-byte file would cost 4 GiB. Before
//!   any layout is handed to the parser, [`lengths`] walks its element headers the way the
//!   parser does (file meta group, then the data set in its transfer syntax, the inflated one
//!   for a deflated file; sequences, items and encapsulated pixel fragments) and refuses a
//!   defined length larger than the bytes left with a [`ReadErrorKind::Dicom`] error naming
//!   the element, its byte offset and both sizes (a truncated file or a corrupted length).
//! * ROIs: every item of StructureSetROISequence (ROINumber must be an integer), then every
//!   number that ROIContourSequence references and StructureSetROISequence lacks (listed with
//!   an empty name and `in_structure_set: false`, selected by number). An ROIContourSequence
//!   item without ReferencedROINumber is refused (its contours belong to no ROI). All the
//!   ROIContourSequence items that reference an ROI are read, in file order.
//! * The ROI is chosen by exact name or number; when neither matches, by case-insensitive
//!   name. A request matching several ROIs (two ROIs of that name, one ROI's name and another's
//!   number, several names equal up to case) is [`ReadErrorKind::AmbiguousRoi`]; an ROI whose
//!   number another ROI of StructureSetROISequence shares is refused with
//!   [`ReadErrorKind::DuplicateRoiNumber`] (its contours cannot be attributed). Without a
//!   request, the only ROI with contours is read; with several the refusal lists them.
//! * A surface needs closed contours: CLOSED_PLANAR, or CLOSEDPLANAR_XOR (a later type of the
//!   standard: the contours of one plane combined by exclusive or). Both are read the same way,
//!   since the nesting forest already takes a plane's region as the exclusive or of its
//!   contours' interiors (a contour inside another bounds a hole; SPEC.md §1), and both may be
//!   mixed in one ROI. An ROI with any other geometric type (OPEN_PLANAR,
//!   POINT, …) is refused with [`ReadErrorKind::NotClosedPlanar`] at its first such contour
//!   (with how many there are), a contour without ContourGeometricType with a
//!   [`ReadErrorKind::Dicom`] error naming it, an ROI without contours with
//!   [`ReadErrorKind::EmptyRoi`].
//! * ContourData values are decimal strings (DS; padding spaces and NULs allowed); a value
//!   that is not is [`ReadErrorKind::BadValue`] with its index and text. NumberOfContourPoints
//!   must agree with ContourData when present, and be a non-negative integer
//!   ([`ReadErrorKind::BadValue`] otherwise); when absent the data counts itself.
//! * Contours are grouped into levels by their z, exactly (equal f64 values after the DS
//!   decimal strings are parsed); every point of a contour must have its first point's z.
//!   Holes are separate contours on the same slice, whatever their winding: the nesting forest
//!   decides (SPEC.md §1).
//! * An ROI whose contours all lie on planes of constant x (sagittal), or all of constant y
//!   (coronal), is read as sections on those planes (exact values, one section per value);
//!   the reader's `CrossSections::to_stack` rotates them to z = const exactly (a signed
//!   permutation). One such contour among axial ones is [`ReadErrorKind::NotAxial`].
//! * Contour indices in errors are 0-based over the ROI's ContourSequence items, counted on
//!   across its ROIContourSequence items in file order (the second item's first contour
//!   follows the first item's last).

use super::error::{ReadError, ReadErrorKind};
use super::read::{Raw, RawInput};
use crate::contour::{
    Contour, ContourStack, CrossSections, Level, PlanarContour, Plane, Section, SourceRef,
};
use crate::predicates::{Point2, Point3};
use dicom_core::Tag;
use dicom_object::{InMemDicomObject, OpenFileOptions};

const STRUCTURE_SET_ROI_SEQUENCE: Tag = Tag(0x3006, 0x0020);
const ROI_NUMBER: Tag = Tag(0x3006, 0x0022);
const ROI_NAME: Tag = Tag(0x3006, 0x0026);
const ROI_CONTOUR_SEQUENCE: Tag = Tag(0x3006, 0x0039);
const REFERENCED_ROI_NUMBER: Tag = Tag(0x3006, 0x0084);
const CONTOUR_SEQUENCE: Tag = Tag(0x3006, 0x0040);
const CONTOUR_GEOMETRIC_TYPE: Tag = Tag(0x3006, 0x0042);
const NUMBER_OF_CONTOUR_POINTS: Tag = Tag(0x3006, 0x0046);
const CONTOUR_DATA: Tag = Tag(0x3006, 0x0050);

/// One ROI of a structure set, as listed by [`list_rois`]: every ROI of
/// StructureSetROISequence in file order, then every number referenced in ROIContourSequence
/// that StructureSetROISequence lacks (in the order of first reference).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RoiInfo {
    pub number: i64,
    /// ROIName (empty when the ROI is not in StructureSetROISequence).
    pub name: String,
    /// `false`: ROIContourSequence items reference this number but StructureSetROISequence has
    /// no ROI of it (the ROI has no name; it is selected by number).
    pub in_structure_set: bool,
    /// Another ROI of StructureSetROISequence has the same number: the ROIContourSequence items
    /// of that number cannot be attributed, selecting either ROI is refused
    /// ([`ReadErrorKind::DuplicateRoiNumber`]), and the counts below are those of all the items
    /// of the number.
    pub number_shared: bool,
    /// Number of ROIContourSequence items referencing the ROI's number (normally 1).
    pub roi_contour_items: usize,
    /// Number of ContourSequence items, over all those ROIContourSequence items.
    pub contours: usize,
    /// Number of points in ContourData (its values / 3, rounded down, summed over the
    /// contours), whatever NumberOfContourPoints declares.
    pub points: usize,
    /// Each geometric type present with its number of contours, sorted by type (`(none)` for
    /// contours without ContourGeometricType).
    pub geometric_types: Vec<(String, usize)>,
}

/// Whether contours of this ContourGeometricType bound a region: CLOSED_PLANAR and
/// CLOSEDPLANAR_XOR (read alike, see the module docs).
pub fn bounds_surface(geometric_type: &str) -> bool {
    matches!(geometric_type, "CLOSED_PLANAR" | "CLOSEDPLANAR_XOR")
}

fn dicom_err(m: impl Into<String>) -> ReadError {
    ReadError::new(ReadErrorKind::Dicom(m.into()))
}

/// The deflated data set is inflated in memory, up to this many bytes (256 MiB; larger is
/// refused, as a decompression bomb would be).
const MAX_INFLATED: u64 = 256 << 20;

/// Parses the bytes of a DICOM file in any of the layouts of the module docs.
pub fn open_bytes(bytes: &[u8]) -> Result<InMemDicomObject, ReadError> {
    if bytes.len() >= 132 && &bytes[128..132] == b"DICM" {
        return open_file(bytes, 128);
    }
    if bytes.len() >= 4 && &bytes[..4] == b"DICM" {
        return open_file(bytes, 0);
    }
    use dicom_transfer_syntax_registry::entries::{
        EXPLICIT_VR_LITTLE_ENDIAN, IMPLICIT_VR_LITTLE_ENDIAN,
    };
    // A bare data set: explicit VR when the first element's bytes 4..6 are a VR (two upper
    // case letters), implicit otherwise. Only the sniffed one is tried: decoding with the wrong
    // one reads garbage lengths (and the parser would reserve buffers that large).
    let explicit =
        bytes.len() >= 6 && bytes[4].is_ascii_uppercase() && bytes[5].is_ascii_uppercase();
    let ts = if explicit {
        EXPLICIT_VR_LITTLE_ENDIAN
    } else {
        IMPLICIT_VR_LITTLE_ENDIAN
    };
    let name = ts.name();
    lengths::check_data_set(
        bytes,
        0,
        if explicit {
            lengths::Encoding::ExplicitLe
        } else {
            lengths::Encoding::ImplicitLe
        },
    )?;
    let why = match InMemDicomObject::read_dataset_with_ts(bytes, &ts.erased()) {
        Ok(o)
            if o.element_opt(STRUCTURE_SET_ROI_SEQUENCE)
                .ok()
                .flatten()
                .is_some() =>
        {
            return Ok(o);
        }
        Ok(_) => "no structure set".to_string(),
        Err(e) => e.to_string(),
    };
    Err(dicom_err(format!(
        "not a readable DICOM file (as a bare {name} data set: {why})"
    )))
}

/// A file with the `DICM` magic at `magic`: the transfer syntax its meta group names decides
/// how the data set is read (module docs).
fn open_file(bytes: &[u8], magic: usize) -> Result<InMemDicomObject, ReadError> {
    use dicom_transfer_syntax_registry::entries::EXPLICIT_VR_LITTLE_ENDIAN;
    use dicom_transfer_syntax_registry::{TransferSyntaxIndex, TransferSyntaxRegistry};
    let unreadable = |e: &dyn std::fmt::Display| {
        let layout = if magic == 0 {
            "with magic"
        } else {
            "with preamble"
        };
        dicom_err(format!("not a readable DICOM file ({layout}: {e})"))
    };
    let parse = || {
        OpenFileOptions::new()
            .from_reader(&bytes[magic..])
            .map(|o| o.into_inner())
            .map_err(|e| unreadable(&e))
    };
    let Some((uid, start)) = lengths::check_meta(bytes, magic)? else {
        // No meta group the walk can follow: the parser says what is wrong with it.
        return parse();
    };
    let enc = match uid.as_str() {
        "1.2.840.10008.1.2" => lengths::Encoding::ImplicitLe,
        "1.2.840.10008.1.2.1" => lengths::Encoding::ExplicitLe,
        "1.2.840.10008.1.2.2" => lengths::Encoding::ExplicitBe,
        "1.2.840.10008.1.2.1.99" => {
            // Deflated explicit VR little endian: inflated here, so that the length guard
            // walks the inflated data set before the parser sees it.
            let inflated = inflate(&bytes[start..])?;
            let in_inflated = |e: ReadError| match e.kind {
                ReadErrorKind::Dicom(m) => dicom_err(format!("in the inflated data set: {m}")),
                _ => e,
            };
            lengths::check_data_set(&inflated, 0, lengths::Encoding::ExplicitLe)
                .map_err(in_inflated)?;
            return InMemDicomObject::read_dataset_with_ts(
                &inflated[..],
                &EXPLICIT_VR_LITTLE_ENDIAN.erased(),
            )
            .map_err(|e| {
                dicom_err(format!(
                    "not a readable DICOM file (inflated data set: {e})"
                ))
            });
        }
        other => match TransferSyntaxRegistry.get(other) {
            // Encapsulated pixel data (JPEG, RLE, …) leaves the rest of the data set in
            // explicit VR little endian; a structure set has no pixel data.
            Some(ts)
                if ts.is_encapsulated_pixel_data()
                    && ts.endianness() == EXPLICIT_VR_LITTLE_ENDIAN.endianness() =>
            {
                lengths::Encoding::ExplicitLe
            }
            known => {
                return Err(ReadError::new(ReadErrorKind::UnsupportedTransferSyntax {
                    uid: other.to_string(),
                    name: known.map_or("not a transfer syntax this reader knows".into(), |ts| {
                        ts.name().to_string()
                    }),
                }));
            }
        },
    };
    lengths::check_data_set(bytes, start, enc)?;
    parse()
}

/// The raw deflate stream of a deflated data set, inflated (at most [`MAX_INFLATED`] bytes).
fn inflate(b: &[u8]) -> Result<Vec<u8>, ReadError> {
    use std::io::Read;
    let mut out = Vec::new();
    let mut decoder = flate2::read::DeflateDecoder::new(b);
    decoder
        .by_ref()
        .take(MAX_INFLATED + 1)
        .read_to_end(&mut out)
        .map_err(|e| {
            dicom_err(format!(
                "the deflated data set cannot be inflated ({e}): the file is truncated or corrupted"
            ))
        })?;
    if out.len() as u64 > MAX_INFLATED {
        return Err(ReadError::new(ReadErrorKind::CountTooLarge {
            what: "bytes of the inflated data set".into(),
            count: out.len() as u64,
            limit: MAX_INFLATED,
        }));
    }
    Ok(out)
}

fn seq<'a>(
    obj: &'a InMemDicomObject,
    tag: Tag,
    what: &str,
) -> Result<&'a [InMemDicomObject], ReadError> {
    let e = obj
        .element_opt(tag)
        .map_err(|e| dicom_err(format!("{what}: {e}")))?
        .ok_or_else(|| dicom_err(format!("missing {what} {tag} (not an RT Structure Set?)")))?;
    e.items()
        .ok_or_else(|| dicom_err(format!("{what} {tag} is not a sequence")))
}

/// DICOM text without its padding (spaces, and the NUL some writers use).
fn unpad(s: &str) -> &str {
    s.trim_matches([' ', '\0'])
}

fn opt_str(obj: &InMemDicomObject, tag: Tag) -> Option<String> {
    obj.element_opt(tag)
        .ok()
        .flatten()
        .and_then(|e| e.to_str().ok())
        .map(|s| unpad(s.trim()).to_string())
}

/// The text of an element (`None` when absent), padding removed.
fn text(obj: &InMemDicomObject, tag: Tag) -> Option<String> {
    obj.element_opt(tag).ok().flatten().map(|e| {
        e.to_str()
            .map(|s| unpad(&s).to_string())
            .unwrap_or_default()
    })
}

/// An integer element (IS, or a binary integer): `None` when absent, a
/// [`ReadErrorKind::Dicom`] error naming `element` and the text when it is not one integer.
fn int_element(
    obj: &InMemDicomObject,
    tag: Tag,
    element: impl FnOnce() -> String,
) -> Result<Option<i64>, ReadError> {
    let Some(t) = text(obj, tag) else {
        return Ok(None);
    };
    match t.parse::<i64>() {
        Ok(v) => Ok(Some(v)),
        Err(_) => Err(dicom_err(format!(
            "{} is {t:?}, not an integer string (IS)",
            element()
        ))),
    }
}

/// `number "name"`, as ROIs are listed in errors.
fn label(info: &RoiInfo) -> String {
    if info.in_structure_set {
        format!("{} {:?}", info.number, info.name)
    } else {
        format!("{} (not in StructureSetROISequence)", info.number)
    }
}

struct Roi<'a> {
    info: RoiInfo,
    /// The ContourSequence items of every ROIContourSequence item referencing the number, in
    /// file order.
    contours: Vec<&'a InMemDicomObject>,
}

fn rois(obj: &InMemDicomObject) -> Result<Vec<Roi<'_>>, ReadError> {
    let set = seq(obj, STRUCTURE_SET_ROI_SEQUENCE, "StructureSetROISequence")?;
    let contour_items: &[InMemDicomObject] = match obj.element_opt(ROI_CONTOUR_SEQUENCE) {
        Ok(Some(e)) => e.items().ok_or_else(|| {
            dicom_err(format!(
                "ROIContourSequence {ROI_CONTOUR_SEQUENCE} is not a sequence"
            ))
        })?,
        _ => &[],
    };
    let mut listed: Vec<(i64, String)> = Vec::with_capacity(set.len());
    for (k, item) in set.iter().enumerate() {
        let number = int_element(item, ROI_NUMBER, || {
            format!("ROINumber (3006,0022) of StructureSetROISequence item {k}")
        })?
        .ok_or_else(|| dicom_err(format!("StructureSetROISequence item {k}: no ROINumber")))?;
        listed.push((number, opt_str(item, ROI_NAME).unwrap_or_default()));
    }
    // ROIContourSequence item indices by referenced number; numbers in order of first use.
    let mut by_number: std::collections::HashMap<i64, Vec<usize>> = Default::default();
    let mut referenced: Vec<i64> = Vec::new();
    for (j, item) in contour_items.iter().enumerate() {
        let number = int_element(item, REFERENCED_ROI_NUMBER, || {
            format!("ReferencedROINumber (3006,0084) of ROIContourSequence item {j}")
        })?
        .ok_or_else(|| {
            dicom_err(format!(
                "ROIContourSequence item {j} has no ReferencedROINumber (3006,0084): its \
                 contours cannot be attributed to an ROI"
            ))
        })?;
        let v = by_number.entry(number).or_default();
        if v.is_empty() {
            referenced.push(number);
        }
        v.push(j);
    }
    let mut in_set: std::collections::HashMap<i64, usize> = Default::default();
    for (n, _) in &listed {
        *in_set.entry(*n).or_default() += 1;
    }
    let build = |number: i64, name: String, in_structure_set: bool| -> Result<Roi<'_>, ReadError> {
        let items = by_number.get(&number).map_or(&[][..], |v| &v[..]);
        let mut contours: Vec<&InMemDicomObject> = Vec::new();
        for &j in items {
            if let Some(e) = contour_items[j]
                .element_opt(CONTOUR_SEQUENCE)
                .ok()
                .flatten()
            {
                contours.extend(e.items().ok_or_else(|| {
                    dicom_err(format!(
                        "ContourSequence {CONTOUR_SEQUENCE} of ROIContourSequence item {j} is \
                         not a sequence"
                    ))
                })?);
            }
        }
        let mut points = 0usize;
        let mut types: Vec<(String, usize)> = Vec::new();
        for c in &contours {
            let values = c
                .element_opt(CONTOUR_DATA)
                .ok()
                .flatten()
                .map_or(0, |e| e.value().multiplicity() as usize);
            points = points.saturating_add(values / 3);
            let t = opt_str(c, CONTOUR_GEOMETRIC_TYPE).unwrap_or_else(|| "(none)".into());
            match types.iter_mut().find(|(n, _)| *n == t) {
                Some(e) => e.1 += 1,
                None => types.push((t, 1)),
            }
        }
        types.sort();
        Ok(Roi {
            info: RoiInfo {
                number,
                name,
                in_structure_set,
                number_shared: in_set.get(&number).is_some_and(|&c| c > 1),
                roi_contour_items: items.len(),
                contours: contours.len(),
                points,
                geometric_types: types,
            },
            contours,
        })
    };
    let mut out = Vec::with_capacity(listed.len());
    for (number, name) in listed.iter().cloned() {
        out.push(build(number, name, true)?);
    }
    for &number in referenced.iter().filter(|n| !in_set.contains_key(n)) {
        out.push(build(number, String::new(), false)?);
    }
    Ok(out)
}

/// Lists the ROIs of a structure set (bytes of a `.dcm` file); see [`RoiInfo`].
pub fn list_rois(bytes: &[u8]) -> Result<Vec<RoiInfo>, ReadError> {
    let obj = open_bytes(bytes)?;
    Ok(rois(&obj)?.into_iter().map(|r| r.info).collect())
}

fn shared_number(rois: &[Roi<'_>], number: i64) -> ReadError {
    ReadError::new(ReadErrorKind::DuplicateRoiNumber {
        number,
        rois: rois
            .iter()
            .filter(|r| r.info.in_structure_set && r.info.number == number)
            .map(|r| label(&r.info))
            .collect(),
    })
}

/// The ROI `wanted` names (module docs), or the typed refusal; `None`: the only ROI with
/// contours.
fn select<'r, 'a>(rois: &'r [Roi<'a>], wanted: Option<&str>) -> Result<&'r Roi<'a>, ReadError> {
    let no_such = |requested: String| {
        ReadError::new(ReadErrorKind::NoSuchRoi {
            requested,
            available: rois.iter().map(|r| label(&r.info)).collect(),
        })
    };
    let Some(wanted) = wanted else {
        let mut with_contours = rois.iter().filter(|r| r.info.contours > 0);
        return match (with_contours.next(), with_contours.next()) {
            (Some(r), None) if r.info.number_shared => Err(shared_number(rois, r.info.number)),
            (Some(r), None) => Ok(r),
            _ => Err(no_such("(none given: choose one with --roi)".into())),
        };
    };
    // Requests are trimmed as names are (DICOM padding: spaces and NULs), so that every
    // listed name selects its ROI (a name may keep other white space, e.g. a tab).
    let w = unpad(wanted);
    let number = w.trim().parse::<i64>().ok();
    let mut candidates: Vec<&Roi<'a>> = rois
        .iter()
        .filter(|r| (r.info.in_structure_set && r.info.name == w) || Some(r.info.number) == number)
        .collect();
    if candidates.is_empty() {
        candidates = rois
            .iter()
            .filter(|r| r.info.in_structure_set && r.info.name.eq_ignore_ascii_case(w))
            .collect();
    }
    match candidates[..] {
        [] => Err(no_such(wanted.into())),
        [r] if r.info.number_shared => Err(shared_number(rois, r.info.number)),
        [r] => Ok(r),
        [first, ..]
            if candidates
                .iter()
                .all(|r| r.info.number == first.info.number) =>
        {
            Err(shared_number(rois, first.info.number))
        }
        _ => Err(ReadError::new(ReadErrorKind::AmbiguousRoi {
            requested: wanted.into(),
            candidates: candidates.iter().map(|r| label(&r.info)).collect(),
        })),
    }
}

/// Reads one ROI's CLOSED_PLANAR contours into a stack (levels sorted by z; no validation).
pub fn read_roi(bytes: &[u8], roi: &str) -> Result<ContourStack, ReadError> {
    let obj = open_bytes(bytes)?;
    match read_roi_in(&obj, Some(roi))?.0 {
        Raw::Stack(s) => Ok(s),
        // Sagittal or coronal contours: a stack only after the rotation of the sections view.
        Raw::Sections(_) => Err(ReadError::new(ReadErrorKind::Unsupported(format!(
            "ROI {roi:?} is sagittal or coronal: read it with read::read_contours (sections, \
             and the stack rotated to z = const)"
        )))),
    }
}

/// A DS value list (ContourData): each value as written, parsed as a decimal number, or a
/// [`ReadErrorKind::BadValue`] naming the value's index and text. An empty element has no
/// values.
fn parse_ds<'s>(values: impl Iterator<Item = &'s str>) -> Result<Vec<f64>, ReadError> {
    let values: Vec<&str> = values.collect();
    if let [only] = values[..]
        && unpad(only).is_empty()
    {
        return Ok(Vec::new());
    }
    values
        .iter()
        .enumerate()
        .map(|(index, t)| {
            super::read::parse_f64(unpad(t)).map_err(|_| {
                ReadError::new(ReadErrorKind::BadValue {
                    element: "ContourData",
                    index,
                    text: t.to_string(),
                })
            })
        })
        .collect()
}

/// The values of a contour's ContourData: decimal strings (DS; also when the element came as
/// UN, an anonymiser's habit), or binary FD/FL values as some writers store them.
fn contour_data(item: &InMemDicomObject) -> Result<Vec<f64>, ReadError> {
    use dicom_core::value::{PrimitiveValue, Value};
    let e = item
        .element_opt(CONTOUR_DATA)
        .ok()
        .flatten()
        .ok_or_else(|| dicom_err("ContourData (3006,0050) is missing"))?;
    match e.value() {
        Value::Primitive(PrimitiveValue::Strs(v)) => parse_ds(v.iter().map(String::as_str)),
        Value::Primitive(PrimitiveValue::Str(s)) => parse_ds(s.split('\\')),
        Value::Primitive(PrimitiveValue::F64(v)) => Ok(v.to_vec()),
        Value::Primitive(PrimitiveValue::F32(v)) => Ok(v.iter().map(|&x| f64::from(x)).collect()),
        Value::Primitive(PrimitiveValue::Empty) => Ok(Vec::new()),
        Value::Primitive(PrimitiveValue::U8(b)) if e.vr() == dicom_core::VR::UN => {
            let t = std::str::from_utf8(b).map_err(|_| {
                dicom_err("ContourData (3006,0050) stored as UN is not text (DS expected)")
            })?;
            parse_ds(t.split('\\'))
        }
        _ => Err(dicom_err(format!(
            "ContourData (3006,0050) has value representation {}, not decimal strings (DS)",
            e.vr()
        ))),
    }
}

/// NumberOfContourPoints as written: `None` when absent (the data counts itself), a
/// [`ReadErrorKind::BadValue`] when it is not a non-negative integer.
fn declared_points(item: &InMemDicomObject) -> Result<Option<u64>, ReadError> {
    let Some(t) = text(item, NUMBER_OF_CONTOUR_POINTS) else {
        return Ok(None);
    };
    t.parse::<u64>().map(Some).map_err(|_| {
        ReadError::new(ReadErrorKind::BadValue {
            element: "NumberOfContourPoints",
            index: 0,
            text: t,
        })
    })
}

fn read_roi_in(obj: &InMemDicomObject, roi: Option<&str>) -> Result<(Raw, String), ReadError> {
    let all = rois(obj)?;
    let r = select(&all, roi)?;
    let name = if r.info.in_structure_set {
        r.info.name.clone()
    } else {
        r.info.number.to_string()
    };
    if r.contours.is_empty() {
        return Err(ReadError::new(ReadErrorKind::EmptyRoi { roi: name }));
    }
    let types: Vec<Option<String>> = r
        .contours
        .iter()
        .map(|c| opt_str(c, CONTOUR_GEOMETRIC_TYPE))
        .collect();
    if let Some(first) = types
        .iter()
        .position(|t| !t.as_deref().is_some_and(bounds_surface))
    {
        let Some(t) = &types[first] else {
            return Err(dicom_err(format!(
                "ROI {name:?}: ContourGeometricType (3006,0042) is missing (CLOSED_PLANAR \
                 expected; {} of the {} contours lack it)",
                types.iter().filter(|t| t.is_none()).count(),
                types.len()
            ))
            .in_contour(first));
        };
        return Err(ReadError::new(ReadErrorKind::NotClosedPlanar {
            roi: name,
            geometric_type: t.clone(),
            count: types.iter().filter(|u| u.as_ref() == Some(t)).count() as u32,
            total: types.len() as u32,
        })
        .in_contour(first));
    }
    let mut levels: Vec<Level> = Vec::new();
    for (ci, item) in r.contours.iter().enumerate() {
        let data = checked_contour_data(ci, item)?;
        let Some(&z) = data.get(2) else {
            return Err(ReadError::new(ReadErrorKind::Contour {
                level: 0,
                defect: crate::contour::ContourDefect::TooFewVertices { distinct: 0 },
            })
            .in_contour(ci));
        };
        let points: Vec<Point2> = data
            .chunks_exact(3)
            .map(|c| Point2::new(c[0], c[1]))
            .collect();
        let source = SourceRef {
            file: None,
            line: None,
            contour_index: ci,
        };
        if !z.is_finite() {
            return Err(ReadError::new(ReadErrorKind::NonFinite { value: z }).in_contour(ci));
        }
        // A later z that is not finite is that, not "off the plane" (x and y are checked with
        // the contour's validation, which names the vertex too).
        if let Some((k, c)) = data
            .chunks_exact(3)
            .enumerate()
            .find(|(_, c)| !c[2].is_finite())
        {
            return Err(ReadError::new(ReadErrorKind::Contour {
                level: levels.iter().filter(|l| l.z < z).count(),
                defect: crate::contour::ContourDefect::NonFinite {
                    vertex: k,
                    value: c[2],
                },
            })
            .in_contour(ci));
        }
        // Group by exact z; a contour must lie on one z.
        if let Some(k) = data.chunks_exact(3).position(|c| c[2] != z) {
            // A sagittal or coronal contour (every point with the first one's x, or y): say so.
            for (axis, i) in [('x', 0), ('y', 1)] {
                if data.chunks_exact(3).all(|c| c[i] == data[i]) {
                    // Every contour on a plane of constant x (or y): the sections view; the
                    // reader's `CrossSections::to_stack` turns it into a stack exactly (the
                    // frame of an axis-aligned normal is a signed permutation).
                    if let Some(cs) = sections_on_axis(&r.contours, i)? {
                        return Ok((Raw::Sections(cs), name));
                    }
                    return Err(ReadError::new(ReadErrorKind::NotAxial {
                        axis,
                        value: data[i],
                    })
                    .in_contour(ci));
                }
            }
            let level = levels.iter().filter(|l| l.z < z).count();
            return Err(ReadError::new(ReadErrorKind::Contour {
                level,
                defect: crate::contour::ContourDefect::OffPlane { vertex: k },
            })
            .in_contour(ci));
        }
        match levels.iter_mut().find(|l| l.z == z) {
            Some(l) => l.contours.push(Contour { points, source }),
            None => levels.push(Level {
                z,
                contours: vec![Contour { points, source }],
            }),
        }
    }
    levels.sort_by(|a, b| a.z.total_cmp(&b.z));
    Ok((Raw::Stack(ContourStack { levels }), name))
}

/// ContourData of contour `ci`, its value count and NumberOfContourPoints checked.
fn checked_contour_data(ci: usize, item: &InMemDicomObject) -> Result<Vec<f64>, ReadError> {
    let data = contour_data(item).map_err(|e| e.in_contour(ci))?;
    if data.len() % 3 != 0 {
        return Err(dicom_err(format!(
            "ContourData has {} values, not a multiple of 3",
            data.len()
        ))
        .in_contour(ci));
    }
    let n = data.len() / 3;
    if let Some(declared) = declared_points(item).map_err(|e| e.in_contour(ci))?
        && declared != n as u64
    {
        return Err(ReadError::new(ReadErrorKind::CountMismatch {
            what: "NumberOfContourPoints".into(),
            declared,
            found: n as u64,
        })
        .in_contour(ci));
    }
    Ok(data)
}

/// The contours as sections on planes of constant coordinate `axis` (0: x, sagittal; 1: y,
/// coronal), one section per exact value; `None` when some contour is not on such a plane.
fn sections_on_axis(
    items: &[&InMemDicomObject],
    axis: usize,
) -> Result<Option<CrossSections>, ReadError> {
    let mut sections: Vec<Section> = Vec::new();
    for (ci, item) in items.iter().enumerate() {
        let data = checked_contour_data(ci, item)?;
        let Some(&v) = data.get(axis) else {
            return Ok(None);
        };
        if !v.is_finite() || data.chunks_exact(3).any(|c| c[axis] != v) {
            return Ok(None);
        }
        let mut origin = [0.0; 3];
        origin[axis] = v;
        let mut normal = [0.0; 3];
        normal[axis] = 1.0;
        let plane = Plane {
            origin: Point3::new(origin[0], origin[1], origin[2]),
            normal: Point3::new(normal[0], normal[1], normal[2]),
        };
        let contour = PlanarContour {
            plane,
            points: data
                .chunks_exact(3)
                .map(|c| Point3::new(c[0], c[1], c[2]))
                .collect(),
            source: SourceRef {
                file: None,
                line: None,
                contour_index: ci,
            },
        };
        match sections.iter_mut().find(|s| s.plane.origin == plane.origin) {
            Some(s) => s.contours.push(contour),
            None => sections.push(Section {
                plane,
                contours: vec![contour],
            }),
        }
    }
    Ok(Some(CrossSections { sections }))
}

/// For [`super::read`]: the ROI's stack, or the typed refusal. Without `roi`, the only ROI
/// with contours is read; with several, the refusal lists them all.
pub(crate) fn parse_for_surface(bytes: &[u8], roi: Option<&str>) -> Result<RawInput, ReadError> {
    let obj = open_bytes(bytes)?;
    let (raw, name) = read_roi_in(&obj, roi)?;
    Ok(RawInput {
        raw,
        lines: None,
        materials: Vec::new(),
        material: None,
        roi: Some(name),
        notes: Vec::new(),
    })
}

/// The length guard of the module docs: a walk over the element headers that mirrors
/// `dicom-parser` (0.10) closely enough that every value it would allocate for has been seen,
/// and checked against the bytes that remain. Where the walk stops (a header cut short, an
/// element where an item header is due, an element overrunning its sequence, an undefined
/// meta length, a deflated data set) it gives no verdict: the parser refuses the same bytes
/// there without reading further. The first version of this walk treated every (FFFE,xxxx)
/// tag as an item tag, while the parser reads one that is not the item delimiter, where an
/// element is due, as an ordinary element: a mutated file made it reserve 1.85 GB
/// (`tests/rtstruct_alloc.rs`).
mod lengths {
    use super::{ReadError, ReadErrorKind};
    use dicom_core::dictionary::{DataDictionary, DataDictionaryEntry};
    use dicom_core::{Tag, VR};
    use dicom_dictionary_std::StandardDataDictionary;

    const UNDEFINED: u32 = 0xFFFF_FFFF;
    const PIXEL_DATA: Tag = Tag(0x7FE0, 0x0010);
    /// The deepest nesting of sequences the walk lets the parser see (an RT Structure Set
    /// nests 3 deep: ROIContourSequence > ContourSequence > ContourImageSequence).
    pub(super) const MAX_SEQUENCE_DEPTH: usize = 128;

    #[derive(Clone, Copy, Debug, PartialEq)]
    pub(super) enum Encoding {
        ExplicitLe,
        ImplicitLe,
        ExplicitBe,
    }

    /// One entry of the parser's delimiter stack (`seq_delimiters` of dicom-parser's
    /// `DataSetReader`): a sequence or an item, its end when its length is defined, and
    /// whether it belongs to encapsulated pixel data (whose items are opaque fragments).
    struct Tok {
        item: bool,
        end: Option<usize>,
        pixel: bool,
    }

    fn u16_at(b: &[u8], pos: usize, big: bool) -> Option<u16> {
        let v: [u8; 2] = b.get(pos..pos.checked_add(2)?)?.try_into().ok()?;
        Some(if big {
            u16::from_be_bytes(v)
        } else {
            u16::from_le_bytes(v)
        })
    }

    fn u32_at(b: &[u8], pos: usize, big: bool) -> Option<u32> {
        let v: [u8; 4] = b.get(pos..pos.checked_add(4)?)?.try_into().ok()?;
        Some(if big {
            u32::from_be_bytes(v)
        } else {
            u32::from_le_bytes(v)
        })
    }

    /// Refuses a defined `len` at `value` (the value's first byte) that runs past the end.
    fn fits(b: &[u8], tag: Tag, header: usize, value: usize, len: u32) -> Result<usize, ReadError> {
        let left = b.len().saturating_sub(value);
        if len as usize > left {
            return Err(ReadError::new(ReadErrorKind::Dicom(format!(
                "the file ends before element {tag} at byte {header} does: it declares a \
                 value of {len} bytes, but only {left} bytes are left (a truncated file or a \
                 corrupted length; refused before allocating)"
            ))));
        }
        Ok(value + len as usize)
    }

    /// An element header at `pos`: (tag, VR, length, header size), or `None` when cut short.
    fn header(b: &[u8], pos: usize, enc: Encoding) -> Option<(Tag, VR, u32, usize)> {
        let big = enc == Encoding::ExplicitBe;
        let tag = Tag(u16_at(b, pos, big)?, u16_at(b, pos + 2, big)?);
        if tag.0 == 0xFFFE {
            return Some((tag, VR::UN, u32_at(b, pos + 4, big)?, 8));
        }
        if enc == Encoding::ImplicitLe {
            let len = u32_at(b, pos + 4, false)?;
            let vr = if tag == PIXEL_DATA || (tag.0 >> 8 == 0x60 && tag.1 == 0x3000) {
                VR::OW
            } else {
                StandardDataDictionary
                    .by_tag(tag)
                    .map(|e| e.vr().relaxed())
                    .unwrap_or(VR::UN)
            };
            return Some((tag, vr, len, 8));
        }
        let chars: [u8; 2] = b.get(pos + 4..pos + 6)?.try_into().ok()?;
        let vr = VR::from_binary(chars).unwrap_or(VR::UN);
        use VR::*;
        match vr {
            AE | AS | AT | CS | DA | DS | DT | FL | FD | IS | LO | LT | PN | SH | SL | SS | ST
            | TM | UI | UL | US => Some((tag, vr, u16_at(b, pos + 6, big)? as u32, 8)),
            _ => Some((tag, vr, u32_at(b, pos + 8, big)?, 12)),
        }
    }

    /// The file meta group after the `DICM` magic at `magic` (explicit VR little endian, as
    /// long as its group length says), its lengths checked: the transfer syntax UID it names
    /// (padding removed) and where the data set starts, or `None` where the walk gives no
    /// verdict (no group length, an undefined length, no TransferSyntaxUID, a header cut
    /// short).
    pub(super) fn check_meta(b: &[u8], magic: usize) -> Result<Option<(String, usize)>, ReadError> {
        let mut pos = magic + 4;
        let Some((tag, _, len, h)) = header(b, pos, Encoding::ExplicitLe) else {
            return Ok(None);
        };
        if tag != Tag(0x0002, 0x0000) || len != 4 {
            return Ok(None);
        }
        let Some(group_length) = u32_at(b, pos + h, false) else {
            return Ok(None);
        };
        pos += h + 4;
        let meta_start = pos;
        let mut ts: Option<&[u8]> = None;
        while pos - meta_start < group_length as usize {
            let Some((tag, _, len, h)) = header(b, pos, Encoding::ExplicitLe) else {
                // (`header` fails only when the bytes run out.)
                return Err(ReadError::new(ReadErrorKind::Dicom(format!(
                    "the file ends inside its file meta group, at byte {}: the group declares \
                     {group_length} bytes from byte {meta_start} (a truncated file or a \
                     corrupted group length)",
                    b.len()
                ))));
            };
            if len == UNDEFINED {
                return Ok(None);
            }
            let next = fits(b, tag, pos, pos + h, len)?;
            if tag == Tag(0x0002, 0x0010) {
                ts = b.get(pos + h..next);
            }
            pos = next;
        }
        Ok(ts.map(|ts| {
            let uid = String::from_utf8_lossy(ts);
            (uid.trim_end_matches(['\0', ' ']).to_string(), pos)
        }))
    }

    /// A data set from `start` to the end of `b`, walked as dicom-parser's `DataSetReader`
    /// (0.10) tokenises it: the same delimiter stack, the same `in_sequence` state (an item
    /// header is due, not an element), the same end checks of defined lengths. Where the
    /// parser stops with an error the walk stops without a verdict.
    pub(super) fn check_data_set(b: &[u8], start: usize, enc: Encoding) -> Result<(), ReadError> {
        // `pos` is where the stream is; the parser's position counter, against which it
        // checks the ends of defined lengths, is `pos + drift`: for a numeric value whose
        // length is not a multiple of its unit, the parser reads whole units only but counts
        // the declared length (a length of 42 for an UL reads 40 bytes), and the next header
        // is then read from the stream, 2 bytes earlier than the counter says. The first
        // version of this walk missed that drift (fuzz input `oom-bb7270e3`).
        let mut pos = start;
        let mut drift = 0usize;
        let mut stack: Vec<Tok> = Vec::new();
        let mut in_sequence = false;
        // The parser checks defined ends only after some tokens (values, delimiters, empty
        // items and sequences); elsewhere a position past an end is not noticed at once.
        let mut check_end = false;
        // Encapsulated pixel data just started: its first item header comes next.
        let mut pixel_start = false;
        loop {
            // dicom-object builds nested sequences by recursion: a few thousand levels exhaust
            // the thread's stack, which aborts the process. Real files nest a handful deep.
            if stack.len() > 2 * MAX_SEQUENCE_DEPTH {
                return Err(ReadError::new(ReadErrorKind::Dicom(format!(
                    "sequences nested more than {MAX_SEQUENCE_DEPTH} deep (at byte {pos}): \
                     refused before parsing, whose recursion would exhaust the stack"
                ))));
            }
            while check_end {
                match stack.last() {
                    Some(&Tok {
                        item,
                        end: Some(end),
                        ..
                    }) if end == pos + drift => {
                        in_sequence = item;
                        stack.pop();
                    }
                    // The parser refuses an element that overruns its sequence or item.
                    Some(&Tok { end: Some(end), .. }) if end < pos + drift => return Ok(()),
                    _ => check_end = false,
                }
            }
            let Some((tag, vr, len, h)) = header(b, pos, enc) else {
                // Cut short: the parser ends (at a tag) or fails; it allocates nothing more.
                // A part of a header left means the file was cut inside it.
                if pos < b.len() {
                    return Err(ReadError::new(ReadErrorKind::Dicom(format!(
                        "the file ends inside the header of the element at byte {pos} \
                         (only {} bytes of it are left): a truncated file",
                        b.len() - pos
                    ))));
                }
                return Ok(());
            };
            let value = pos + h;
            // The end of a sequence or item of defined length on the parser's counter, once
            // its length is checked against the bytes left; `None` for an undefined length.
            let defined_end = || -> Result<Option<usize>, ReadError> {
                if len == UNDEFINED {
                    Ok(None)
                } else {
                    Ok(Some(fits(b, tag, pos, value, len)? + drift))
                }
            };
            if in_sequence || pixel_start {
                // An item header is due; anything but the three item tags is an error.
                if tag.0 != 0xFFFE {
                    return Ok(());
                }
                match tag.1 {
                    0xE000 => {
                        let Some(pixel) = stack.last().map(|t| t.pixel) else {
                            return Ok(());
                        };
                        let end = defined_end()?;
                        in_sequence = false;
                        check_end = len == 0;
                        stack.push(Tok {
                            item: true,
                            end,
                            pixel: pixel || pixel_start,
                        });
                    }
                    0xE00D if !pixel_start => {
                        stack.pop();
                        in_sequence = true;
                        check_end = true;
                    }
                    0xE0DD => {
                        stack.pop();
                        in_sequence = false;
                        // (empty encapsulated pixel data is not followed by an end check)
                        check_end = !pixel_start;
                    }
                    _ => return Ok(()),
                }
                pixel_start = false;
                pos = value;
                continue;
            }
            if let Some(&Tok {
                item: true,
                pixel: true,
                end,
                ..
            }) = stack.last()
            {
                // A pixel fragment: the whole item is one value (checked when it opened).
                let Some(end) = end else { return Ok(()) };
                pos = end - drift;
                check_end = true;
                continue;
            }
            if vr == VR::SQ {
                let end = defined_end()?;
                in_sequence = true;
                check_end = len == 0;
                stack.push(Tok {
                    item: false,
                    end,
                    pixel: false,
                });
            } else if tag == Tag(0xFFFE, 0xE00D) {
                // An item delimiter: ignored outside any sequence, else it closes the item.
                if stack.pop().is_some() {
                    in_sequence = true;
                    check_end = true;
                }
            } else if tag == PIXEL_DATA && len == UNDEFINED {
                stack.push(Tok {
                    item: false,
                    end: None,
                    pixel: true,
                });
                pixel_start = true;
            } else if len == UNDEFINED {
                // Any other element of undefined length is read as a data set sequence (any
                // tag, item tags other than the delimiter included).
                in_sequence = true;
                stack.push(Tok {
                    item: false,
                    end: None,
                    pixel: false,
                });
            } else {
                // A value, allocated as declared: this is the check that matters. The stream
                // then moves by whole units of the VR (see `drift` above).
                fits(b, tag, pos, value, len)?;
                let unit = match vr {
                    VR::US | VR::OW | VR::SS => 2,
                    VR::AT | VR::UL | VR::OL | VR::SL | VR::FL | VR::OF => 4,
                    VR::FD | VR::OD | VR::SV | VR::UV | VR::OV => 8,
                    _ => 1,
                };
                let read = len as usize - len as usize % unit;
                drift += len as usize - read;
                pos = value + read;
                check_end = true;
                continue;
            }
            pos = value;
        }
    }
}
