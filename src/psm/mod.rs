//! The polyhedral surface method (PSM; SPEC.md §4, thesis chapters 3, 5, 6).
