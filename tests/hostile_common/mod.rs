//! Builders shared by the hostile-input tests: small DICOM RT Structure Sets made in memory with
//! `dicom-object` (bare data sets, as pydicom writes them without a preamble).
#![allow(dead_code)]

use dicom_core::value::{DataSetSequence, PrimitiveValue};
use dicom_core::{DataElement, Length, Tag, VR};
use dicom_object::InMemDicomObject;
use dicom_transfer_syntax_registry::entries::{
    EXPLICIT_VR_LITTLE_ENDIAN, IMPLICIT_VR_LITTLE_ENDIAN,
};

pub const STRUCTURE_SET_ROI_SEQUENCE: Tag = Tag(0x3006, 0x0020);
pub const ROI_NUMBER: Tag = Tag(0x3006, 0x0022);
pub const ROI_NAME: Tag = Tag(0x3006, 0x0026);
pub const ROI_CONTOUR_SEQUENCE: Tag = Tag(0x3006, 0x0039);
pub const REFERENCED_ROI_NUMBER: Tag = Tag(0x3006, 0x0084);
pub const CONTOUR_SEQUENCE: Tag = Tag(0x3006, 0x0040);
pub const CONTOUR_GEOMETRIC_TYPE: Tag = Tag(0x3006, 0x0042);
pub const NUMBER_OF_CONTOUR_POINTS: Tag = Tag(0x3006, 0x0046);
pub const CONTOUR_DATA: Tag = Tag(0x3006, 0x0050);

/// One contour item: geometric type, NumberOfContourPoints (as written, may disagree), and the
/// ContourData text (`x\y\z\…`) with its value representation.
#[derive(Clone, Debug)]
pub struct Item {
    pub geometric_type: &'static str,
    pub declared: Option<String>,
    pub data: String,
    pub data_vr: VR,
}

impl Item {
    /// A CLOSED_PLANAR contour with the points given (x, y, z), count declared correctly.
    pub fn closed(points: &[[f64; 3]]) -> Item {
        Item {
            geometric_type: "CLOSED_PLANAR",
            declared: Some(points.len().to_string()),
            data: points
                .iter()
                .flat_map(|p| p.iter().map(|v| format!("{v:?}")))
                .collect::<Vec<_>>()
                .join("\\"),
            data_vr: VR::DS,
        }
    }
    pub fn with_type(mut self, t: &'static str) -> Item {
        self.geometric_type = t;
        self
    }
    pub fn with_declared(mut self, d: &str) -> Item {
        self.declared = Some(d.to_string());
        self
    }
    pub fn with_data(mut self, vr: VR, data: &str) -> Item {
        self.data_vr = vr;
        self.data = data.to_string();
        self
    }
}

/// An ROI: number, name, contour items (`None`: no ContourSequence at all).
#[derive(Clone, Debug)]
pub struct Roi {
    pub number: String,
    pub name: String,
    pub items: Option<Vec<Item>>,
}

pub fn roi(number: i64, name: &str, items: Vec<Item>) -> Roi {
    Roi {
        number: number.to_string(),
        name: name.to_string(),
        items: Some(items),
    }
}

/// A square of side 4 at height z (counter-clockwise).
pub fn square(z: f64) -> [[f64; 3]; 4] {
    [[0.0, 0.0, z], [4.0, 0.0, z], [4.0, 4.0, z], [0.0, 4.0, z]]
}

fn el(tag: Tag, vr: VR, s: &str) -> DataElement<InMemDicomObject> {
    DataElement::new(tag, vr, PrimitiveValue::from(s))
}

/// A sequence element of undefined length.
pub fn sq(tag: Tag, items: Vec<InMemDicomObject>) -> DataElement<InMemDicomObject> {
    DataElement::new(tag, VR::SQ, DataSetSequence::new(items, Length::UNDEFINED))
}

/// A copy of the items of the sequence `tag` of `obj` (to edit, then put back with [`sq`]).
pub fn items_of(obj: &InMemDicomObject, tag: Tag) -> Vec<InMemDicomObject> {
    obj.element(tag).unwrap().items().unwrap().to_vec()
}

/// The data set of an RT Structure Set holding `rois`.
pub fn dataset(rois: &[Roi]) -> InMemDicomObject {
    let mut obj = InMemDicomObject::new_empty();
    let mut set = Vec::new();
    let mut contours = Vec::new();
    for r in rois {
        let mut s = InMemDicomObject::new_empty();
        s.put(el(ROI_NUMBER, VR::IS, &r.number));
        s.put(el(ROI_NAME, VR::LO, &r.name));
        set.push(s);
        let mut c = InMemDicomObject::new_empty();
        c.put(el(REFERENCED_ROI_NUMBER, VR::IS, &r.number));
        if let Some(items) = &r.items {
            let seq_items = items
                .iter()
                .map(|it| {
                    let mut o = InMemDicomObject::new_empty();
                    o.put(el(CONTOUR_GEOMETRIC_TYPE, VR::CS, it.geometric_type));
                    if let Some(d) = &it.declared {
                        o.put(el(NUMBER_OF_CONTOUR_POINTS, VR::IS, d));
                    }
                    o.put(el(CONTOUR_DATA, it.data_vr, &it.data));
                    o
                })
                .collect();
            c.put(sq(CONTOUR_SEQUENCE, seq_items));
        }
        contours.push(c);
    }
    obj.put(sq(STRUCTURE_SET_ROI_SEQUENCE, set));
    obj.put(sq(ROI_CONTOUR_SEQUENCE, contours));
    obj
}

/// Bytes of a bare data set in implicit VR little endian.
pub fn implicit_bytes(obj: &InMemDicomObject) -> Vec<u8> {
    let mut buf = Vec::new();
    obj.write_dataset_with_ts(&mut buf, &IMPLICIT_VR_LITTLE_ENDIAN.erased())
        .unwrap();
    buf
}

/// Bytes of a bare data set in explicit VR little endian (keeps a wrong VR as written).
pub fn explicit_bytes(obj: &InMemDicomObject) -> Vec<u8> {
    let mut buf = Vec::new();
    obj.write_dataset_with_ts(&mut buf, &EXPLICIT_VR_LITTLE_ENDIAN.erased())
        .unwrap();
    buf
}

/// An RT Structure Set file (implicit VR) with `rois`.
pub fn rtstruct(rois: &[Roi]) -> Vec<u8> {
    implicit_bytes(&dataset(rois))
}

/// Two squares at z = 0 and z = 2 for ROI 1 "Body": the valid baseline.
pub fn body() -> Roi {
    roi(
        1,
        "Body",
        vec![Item::closed(&square(0.0)), Item::closed(&square(2.0))],
    )
}

/// `dataset(rois)` with the StructureSetROISequence items at `drop` removed (their
/// ROIContourSequence items stay): orphan items, or one ROI split over several items when
/// two `rois` share a number and one of the pair is dropped.
pub fn dataset_without_set_items(rois: &[Roi], drop: &[usize]) -> InMemDicomObject {
    let mut obj = dataset(rois);
    let kept: Vec<InMemDicomObject> = obj
        .element(STRUCTURE_SET_ROI_SEQUENCE)
        .unwrap()
        .items()
        .unwrap()
        .iter()
        .enumerate()
        .filter(|(k, _)| !drop.contains(k))
        .map(|(_, o)| o.clone())
        .collect();
    obj.put(sq(STRUCTURE_SET_ROI_SEQUENCE, kept));
    obj
}

/// A file: 128-byte preamble, `DICM`, a file meta group naming `ts_uid`, then `data_set` (the
/// data set's bytes, already in that transfer syntax).
pub fn file_with_meta(ts_uid: &str, data_set: &[u8]) -> Vec<u8> {
    let meta = dicom_object::meta::FileMetaTableBuilder::new()
        .media_storage_sop_class_uid("1.2.840.10008.5.1.4.1.1.481.3")
        .media_storage_sop_instance_uid("1.2.826.0.1.3680043.2.1125.1")
        .transfer_syntax(ts_uid)
        .implementation_class_uid("1.2.826.0.1.3680043.2.1125.2")
        .build()
        .unwrap();
    let mut out = vec![0u8; 128];
    out.extend_from_slice(b"DICM");
    meta.write(&mut out).unwrap();
    out.extend_from_slice(data_set);
    out
}

/// Raw deflate (RFC 1951, no zlib header), as Deflated Explicit VR Little Endian stores the
/// data set.
pub fn deflate(bytes: &[u8]) -> Vec<u8> {
    use std::io::Write;
    let mut e = flate2::write::DeflateEncoder::new(Vec::new(), flate2::Compression::default());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}
