//! No allocation sized by an unchecked length in an RT Structure Set (issue 8).
//!
//! `dicom-parser` reserves what an element's length declares before it reads the value, so
//! `src/io/rtstruct.rs` walks the element headers first and refuses a length larger than the
//! bytes left. This binary replaces the global allocator with one that records, per thread,
//! the largest single allocation, and checks that bound on the input the fuzz target
//! `read_rtstruct` found (an (FFFE,610D) element of 1.85 GB inside an item; a UL value of 42
//! bytes, of which the parser reads 40, putting the next header 2 bytes early) and on systematic
//! mutations of the two bundled RT files: a large length, an undefined length or an item tag
//! written at each position in turn.

use delone::io::ReadErrorKind;
use delone::io::rtstruct::{list_rois, read_roi};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Recording;

thread_local! {
    static LARGEST: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Recording {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
}

fn note(size: usize) {
    // `try_with`: the thread-local may be gone while a thread is torn down.
    let _ = LARGEST.try_with(|l| l.set(l.get().max(size)));
}

#[global_allocator]
static ALLOCATOR: Recording = Recording;

/// Reads `bytes` as the library does (ROI list, then the first ROI by number) and returns
/// the largest single allocation made meanwhile on this thread.
fn largest_allocation(bytes: &[u8]) -> usize {
    LARGEST.with(|l| l.set(0));
    if let Ok(rois) = list_rois(bytes)
        && let Some(roi) = rois.first()
    {
        let _ = read_roi(bytes, &roi.number.to_string());
    }
    LARGEST.with(|l| l.get())
}

/// What a read may allocate at once: buffers proportional to the file (the parser holds
/// values, the reader holds points as f64 triples parsed from decimal strings, at most one
/// triple per 2 bytes of text) plus a fixed allowance for tables and dictionaries.
fn bound(len: usize) -> usize {
    64 * len + (4 << 20)
}

fn data(name: &str) -> Vec<u8> {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Reads the fuzz input `name`: refused as a DICOM length too large, with a message holding
/// every one of `parts`, and no allocation above the bound on the way.
fn refused_before_allocating(name: &str, parts: &[&str]) {
    let bytes = data(name);
    let e = list_rois(&bytes).unwrap_err();
    match &e.kind {
        ReadErrorKind::Dicom(m) => assert!(parts.iter().all(|p| m.contains(p)), "{e}"),
        k => panic!("refused as {k:?}, not as a length too large: {e}"),
    }
    let largest = largest_allocation(&bytes);
    assert!(
        largest <= bound(bytes.len()),
        "largest allocation {largest} bytes"
    );
}

#[test]
fn regression_rtstruct_oom_cae3b761_item_tag_as_element() {
    refused_before_allocating(
        "fuzz/rtstruct_oom_cae3b761.dcm",
        &[
            "(FFFE,610D)",
            "at byte 1868",
            "declares a value of 1852139892 bytes",
        ],
    );
}

#[test]
fn regression_rtstruct_oom_bb7270e3_numeric_value_of_odd_length() {
    refused_before_allocating(
        "fuzz/rtstruct_oom_bb7270e3.dcm",
        &["(0032,3006)", "declares a value of 4294901778 bytes"],
    );
}

/// Writes `patch` at every position of `bytes` in turn (stride `step`) and checks the bound.
fn mutations(bytes: &[u8], patch: &[u8], step: usize, limit: usize) {
    let mut m = bytes.to_vec();
    for i in (0..bytes.len().min(limit).saturating_sub(patch.len())).step_by(step) {
        m[i..i + patch.len()].copy_from_slice(patch);
        let largest = largest_allocation(&m);
        assert!(
            largest <= bound(m.len()),
            "patch {patch:02X?} at byte {i}: largest allocation {largest} bytes"
        );
        m[i..i + patch.len()].copy_from_slice(&bytes[i..i + patch.len()]);
    }
}

const LARGE_LENGTH: [u8; 4] = 0x7FFF_FFF0u32.to_le_bytes();
const UNDEFINED_LENGTH: [u8; 4] = [0xFF; 4];
const ITEM_TAG: [u8; 2] = [0xFE, 0xFF];
/// A small odd length: a numeric value then leaves the stream behind the parser's counter.
const ODD_LENGTH: [u8; 4] = 3u32.to_le_bytes();

#[test]
fn bare_implicit_data_set_mutated_everywhere() {
    let bytes = data("rtstruct/pydicom_rtstruct.dcm");
    // The unmutated file is read: the bound is not met by refusing everything.
    assert!(!list_rois(&bytes).unwrap().is_empty());
    for patch in [&LARGE_LENGTH[..], &UNDEFINED_LENGTH, &ITEM_TAG, &ODD_LENGTH] {
        mutations(&bytes, patch, 1, usize::MAX);
    }
}

#[test]
fn file_with_preamble_mutated_in_its_first_kilobytes() {
    let bytes = data("rtstruct/dicompyler_rtss.dcm");
    assert!(!list_rois(&bytes).unwrap().is_empty());
    for patch in [&LARGE_LENGTH[..], &ITEM_TAG] {
        mutations(&bytes, patch, 2, 512);
    }
}
