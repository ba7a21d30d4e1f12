//! viaduct subsystem (placeholder: filled by its issue).
