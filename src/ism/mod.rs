//! The implicit surface method (ISM; SPEC.md §5, thesis chapters 8–10).
