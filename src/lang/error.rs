//! Errors of the language layer, and the rendered diagnostic users see.

use super::ast::Span;
use super::source::LogicalLine;
use std::fmt;

/// A syntax error inside one logical line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ParseError {
    pub span: Span,
    pub message: String,
    pub hint: Option<String>,
}

/// A semantic error of a command (unknown key, wrong unit, out of range …), located
/// in the command's logical line when `span` is known.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct CommandError {
    pub span: Option<Span>,
    pub message: String,
    pub hint: Option<String>,
}

impl CommandError {
    pub fn at(span: Span, message: impl Into<String>) -> Self {
        CommandError {
            span: Some(span),
            message: message.into(),
            hint: None,
        }
    }
    pub fn new(message: impl Into<String>) -> Self {
        CommandError {
            span: None,
            message: message.into(),
            hint: None,
        }
    }
    pub fn hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }
}

impl From<ParseError> for CommandError {
    fn from(e: ParseError) -> Self {
        CommandError {
            span: Some(e.span),
            message: e.message,
            hint: e.hint,
        }
    }
}

/// A fully located error: `FILE:LINE:COL: error: message`, the offending line with
/// the span underlined, and a hint.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct Diagnostic {
    pub file: String,
    pub line: usize,
    pub col: usize,
    pub message: String,
    pub hint: Option<String>,
    pub line_text: String,
    pub underline: (usize, usize),
    /// Extra context lines ("in a script sourced from …").
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// Locate `err` in `line` of `file`.
    pub fn locate(file: &str, line: &LogicalLine, err: &CommandError) -> Diagnostic {
        let span = err.span.unwrap_or(Span::new(0, line.text.trim_end().len()));
        let start = span.start.min(line.text.len());
        let p = line.position(start);
        let end_pos = line.position(span.end.max(start + 1).min(line.text.len().max(1)) - 1);
        let width = if end_pos.line == p.line {
            end_pos.col + 1 - p.col
        } else {
            p.line_text.chars().count() + 1 - p.col
        };
        Diagnostic {
            file: file.to_string(),
            line: p.line,
            col: p.col,
            message: err.message.clone(),
            hint: err.hint.clone(),
            line_text: p.line_text,
            underline: (p.col, width.max(1)),
            notes: Vec::new(),
        }
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{}:{}:{}: error: {}",
            self.file, self.line, self.col, self.message
        )?;
        writeln!(f, "  {}", self.line_text)?;
        write!(
            f,
            "  {}{}",
            " ".repeat(self.underline.0 - 1),
            "^".repeat(self.underline.1)
        )?;
        if let Some(h) = &self.hint {
            write!(f, "\n  hint: {h}")?;
        }
        for n in &self.notes {
            write!(f, "\n  note: {n}")?;
        }
        Ok(())
    }
}
