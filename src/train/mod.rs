//! train subsystem (placeholder: filled by its issue).
