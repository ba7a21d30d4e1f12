//! sim subsystem (placeholder: filled by its issue).
