//! DICOM RT Structure Set (RTSTRUCT) contours, read with `dicom-object`.
//!
//! Structure: StructureSetROISequence (3006,0020) items give ROINumber (3006,0022) and
//! ROIName (3006,0026); ROIContourSequence (3006,0039) items give ReferencedROINumber
//! (3006,0084) and a ContourSequence (3006,0040) whose items carry ContourGeometricType
//! (3006,0042), NumberOfContourPoints (3006,0046) and ContourData (3006,0050), a flat
//! x\y\z list in patient millimetres. Closure is implicit.
//!
//! * The file may have the 128-byte preamble and `DICM` magic, only the magic, or neither (a
//!   bare data set, as pydicom writes with `write_like_original`): the reader tries those
//!   layouts in that order; a bare data set is read in explicit VR little endian when its
//!   first element header carries a VR, in implicit VR little endian otherwise.
//! * Element lengths are trusted by `dicom-parser` (it reserves and zero-fills what a length
//!   declares before reading): a corrupted length in a 12-byte file would cost 4 GiB. Before
//!   any layout is handed to the parser, [`lengths`] walks its element headers the way the
//!   parser does (file meta group, then the data set in its transfer syntax; sequences, items
//!   and encapsulated pixel fragments) and refuses a defined length larger than the bytes left
//!   with a [`ReadErrorKind::Dicom`] error naming the element, its byte offset and both sizes.
//! * A surface needs CLOSED_PLANAR contours: an ROI with any other geometric type (OPEN_PLANAR,
//!   POINT, …) is refused with [`ReadErrorKind::NotClosedPlanar`], an ROI without contours with
//!   [`ReadErrorKind::EmptyRoi`].
//! * Contours are grouped into levels by their z, exactly (equal f64 values after the DS
//!   decimal strings are parsed); every point of a contour must have its first point's z.
//!   Holes are separate contours on the same slice, whatever their winding: the nesting forest
//!   decides (SPEC.md §1).
//! * The ROI is chosen by exact name, then by number, then by case-insensitive name.
//! * Contour indices in errors are the 0-based item indices in the ROI's ContourSequence.

use super::error::{ReadError, ReadErrorKind};
use super::read::{Raw, RawInput};
use crate::contour::{Contour, ContourStack, Level, SourceRef};
use crate::predicates::Point2;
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

/// One ROI of a structure set, as listed by [`list_rois`].
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RoiInfo {
    pub number: i64,
    pub name: String,
    /// Number of ContourSequence items.
    pub contours: usize,
    /// Sum of NumberOfContourPoints.
    pub points: usize,
    /// Each geometric type present with its number of contours, sorted by type.
    pub geometric_types: Vec<(String, usize)>,
}

fn dicom_err(m: impl Into<String>) -> ReadError {
    ReadError::new(ReadErrorKind::Dicom(m.into()))
}

/// Parses the bytes of a DICOM file in any of the layouts of the module docs.
pub fn open_bytes(bytes: &[u8]) -> Result<InMemDicomObject, ReadError> {
    let mut errors = Vec::new();
    if bytes.len() >= 132 && &bytes[128..132] == b"DICM" {
        lengths::check_file(bytes, 128)?;
        match OpenFileOptions::new().from_reader(&bytes[128..]) {
            Ok(o) => return Ok(o.into_inner()),
            Err(e) => errors.push(format!("with preamble: {e}")),
        }
    }
    if bytes.len() >= 4 && &bytes[..4] == b"DICM" {
        lengths::check_file(bytes, 0)?;
        match OpenFileOptions::new().from_reader(bytes) {
            Ok(o) => return Ok(o.into_inner()),
            Err(e) => errors.push(format!("with magic: {e}")),
        }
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
    match InMemDicomObject::read_dataset_with_ts(bytes, &ts.erased()) {
        Ok(o)
            if o.element_opt(STRUCTURE_SET_ROI_SEQUENCE)
                .ok()
                .flatten()
                .is_some() =>
        {
            return Ok(o);
        }
        Ok(_) => errors.push(format!("as a bare {name} data set: no structure set")),
        Err(e) => errors.push(format!("as a bare {name} data set: {e}")),
    }
    Err(dicom_err(format!(
        "not a readable DICOM file ({})",
        errors.join("; ")
    )))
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

fn opt_str(obj: &InMemDicomObject, tag: Tag) -> Option<String> {
    obj.element_opt(tag)
        .ok()
        .flatten()
        .and_then(|e| e.to_str().ok())
        .map(|s| s.trim().trim_end_matches('\0').trim().to_string())
}

fn opt_int(obj: &InMemDicomObject, tag: Tag) -> Option<i64> {
    obj.element_opt(tag)
        .ok()
        .flatten()
        .and_then(|e| e.to_int::<i64>().ok())
}

struct Roi<'a> {
    info: RoiInfo,
    contours: &'a [InMemDicomObject],
}

fn rois(obj: &InMemDicomObject) -> Result<Vec<Roi<'_>>, ReadError> {
    let set = seq(obj, STRUCTURE_SET_ROI_SEQUENCE, "StructureSetROISequence")?;
    let contour_items: &[InMemDicomObject] = match obj.element_opt(ROI_CONTOUR_SEQUENCE) {
        Ok(Some(e)) => e.items().unwrap_or(&[]),
        _ => &[],
    };
    let mut out = Vec::with_capacity(set.len());
    for (k, item) in set.iter().enumerate() {
        let number = opt_int(item, ROI_NUMBER)
            .ok_or_else(|| dicom_err(format!("StructureSetROISequence item {k}: no ROINumber")))?;
        let name = opt_str(item, ROI_NAME).unwrap_or_default();
        let contours: &[InMemDicomObject] = contour_items
            .iter()
            .find(|c| opt_int(c, REFERENCED_ROI_NUMBER) == Some(number))
            .and_then(|c| c.element_opt(CONTOUR_SEQUENCE).ok().flatten())
            .and_then(|e| e.items())
            .unwrap_or(&[]);
        let mut points = 0usize;
        let mut types: Vec<(String, usize)> = Vec::new();
        for c in contours {
            points = points
                .saturating_add(opt_int(c, NUMBER_OF_CONTOUR_POINTS).unwrap_or(0).max(0) as usize);
            let t = opt_str(c, CONTOUR_GEOMETRIC_TYPE).unwrap_or_else(|| "(none)".into());
            match types.iter_mut().find(|(n, _)| *n == t) {
                Some(e) => e.1 += 1,
                None => types.push((t, 1)),
            }
        }
        types.sort();
        out.push(Roi {
            info: RoiInfo {
                number,
                name,
                contours: contours.len(),
                points,
                geometric_types: types,
            },
            contours,
        });
    }
    Ok(out)
}

/// Lists the ROIs of a structure set (bytes of a `.dcm` file).
pub fn list_rois(bytes: &[u8]) -> Result<Vec<RoiInfo>, ReadError> {
    let obj = open_bytes(bytes)?;
    Ok(rois(&obj)?.into_iter().map(|r| r.info).collect())
}

fn find<'r, 'a>(rois: &'r [Roi<'a>], wanted: &str) -> Option<&'r Roi<'a>> {
    let w = wanted.trim();
    rois.iter()
        .find(|r| r.info.name == w)
        .or_else(|| {
            w.parse::<i64>()
                .ok()
                .and_then(|n| rois.iter().find(|r| r.info.number == n))
        })
        .or_else(|| rois.iter().find(|r| r.info.name.eq_ignore_ascii_case(w)))
}

/// Reads one ROI's CLOSED_PLANAR contours into a stack (levels sorted by z; no validation).
pub fn read_roi(bytes: &[u8], roi: &str) -> Result<ContourStack, ReadError> {
    let obj = open_bytes(bytes)?;
    read_roi_in(&obj, roi).map(|r| r.0)
}

fn read_roi_in(obj: &InMemDicomObject, roi: &str) -> Result<(ContourStack, String), ReadError> {
    let all = rois(obj)?;
    let r = find(&all, roi).ok_or_else(|| {
        ReadError::new(ReadErrorKind::NoSuchRoi {
            requested: roi.into(),
            available: all
                .iter()
                .map(|r| format!("{} {:?}", r.info.number, r.info.name))
                .collect(),
        })
    })?;
    let name = r.info.name.clone();
    if r.contours.is_empty() {
        return Err(ReadError::new(ReadErrorKind::EmptyRoi { roi: name }));
    }
    if let Some((t, _)) = r
        .info
        .geometric_types
        .iter()
        .find(|(t, _)| t != "CLOSED_PLANAR")
    {
        return Err(ReadError::new(ReadErrorKind::NotClosedPlanar {
            roi: name,
            geometric_type: t.clone(),
        }));
    }
    let mut levels: Vec<Level> = Vec::new();
    for (ci, item) in r.contours.iter().enumerate() {
        let data = item
            .element_opt(CONTOUR_DATA)
            .ok()
            .flatten()
            .ok_or_else(|| dicom_err("contour without ContourData").in_contour(ci))?
            .to_multi_float64()
            .map_err(|e| dicom_err(format!("ContourData: {e}")).in_contour(ci))?;
        if data.len() % 3 != 0 {
            return Err(dicom_err(format!(
                "ContourData has {} values, not a multiple of 3",
                data.len()
            ))
            .in_contour(ci));
        }
        let n = data.len() / 3;
        if let Some(declared) = opt_int(item, NUMBER_OF_CONTOUR_POINTS)
            && declared != n as i64
        {
            return Err(ReadError::new(ReadErrorKind::CountMismatch {
                what: "NumberOfContourPoints".into(),
                declared: declared.max(0) as u64,
                found: n as u64,
            })
            .in_contour(ci));
        }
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
        // Group by exact z; a contour must lie on one z.
        if let Some(k) = data.chunks_exact(3).position(|c| c[2] != z) {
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
    Ok((ContourStack { levels }, name))
}

/// For [`super::read`]: the ROI's stack, or the typed refusal.
pub(crate) fn parse_for_surface(bytes: &[u8], roi: Option<&str>) -> Result<RawInput, ReadError> {
    let Some(roi) = roi else {
        let available = list_rois(bytes)?
            .into_iter()
            .map(|r| format!("{} {:?}", r.number, r.name))
            .collect();
        return Err(ReadError::new(ReadErrorKind::NoSuchRoi {
            requested: "(none given: choose one with --roi)".into(),
            available,
        }));
    };
    let obj = open_bytes(bytes)?;
    let (stack, name) = read_roi_in(&obj, roi)?;
    Ok(RawInput {
        raw: Raw::Stack(stack),
        lines: None,
        materials: Vec::new(),
        material: None,
        roi: Some(name),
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
                "element {tag} at byte {header} declares a value of {len} bytes, \
                 but only {left} bytes are left (corrupted length, refused before allocating)"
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

    /// A file from its `DICM` magic at `magic`: the file meta group (explicit VR little
    /// endian, as long as its group length says), then the data set in the transfer syntax
    /// the meta group names.
    pub(super) fn check_file(b: &[u8], magic: usize) -> Result<(), ReadError> {
        let mut pos = magic + 4;
        let Some((tag, _, len, h)) = header(b, pos, Encoding::ExplicitLe) else {
            return Ok(());
        };
        if tag != Tag(0x0002, 0x0000) || len != 4 {
            return Ok(());
        }
        let Some(group_length) = u32_at(b, pos + h, false) else {
            return Ok(());
        };
        pos += h + 4;
        let meta_start = pos;
        let mut ts: Option<&[u8]> = None;
        while pos - meta_start < group_length as usize {
            let Some((tag, _, len, h)) = header(b, pos, Encoding::ExplicitLe) else {
                return Ok(());
            };
            if len == UNDEFINED {
                return Ok(());
            }
            let next = fits(b, tag, pos, pos + h, len)?;
            if tag == Tag(0x0002, 0x0010) {
                ts = b.get(pos + h..next);
            }
            pos = next;
        }
        let Some(ts) = ts else { return Ok(()) };
        let uid = String::from_utf8_lossy(ts);
        let enc = match uid.trim_end_matches(['\0', ' ']) {
            "1.2.840.10008.1.2" => Encoding::ImplicitLe,
            "1.2.840.10008.1.2.2" => Encoding::ExplicitBe,
            // Deflated explicit VR little endian: not supported by this build of the parser.
            "1.2.840.10008.1.2.1.99" => return Ok(()),
            _ => Encoding::ExplicitLe,
        };
        check_data_set(b, pos, enc)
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
