//! Readers and writers (issue 4): contour inputs (SLC/CNT, `.contour`, DICOM RT Structure Set)
//! and meshes (B-Rep, PLY, OBJ, STL, OFF).

pub mod error;
pub use error::{ReadError, ReadErrorKind};

// Contour readers (owned by the contour/I-O work).
pub mod contour_file;
pub mod read;
pub mod rtstruct;
pub mod slc;

// Mesh readers and writers (owned by the mesh work).
pub mod brep;
pub mod mesh_formats;
pub mod polygon_face;
