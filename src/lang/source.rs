//! Script text split into logical lines (comments removed, `\` continuations joined),
//! each with a map back to file, line and column for diagnostics.

/// Where a piece of a logical line came from.
#[derive(Debug, Clone, PartialEq)]
struct Piece {
    logical_start: usize,
    line: usize,
    col_start: usize,
}

/// One logical line of a script.
#[derive(Debug, Clone, PartialEq)]
pub struct LogicalLine {
    pub text: String,
    pieces: Vec<Piece>,
    /// The physical lines it spans (1-based, inclusive).
    pub first_line: usize,
    physical: Vec<String>,
}

/// A resolved position: 1-based line and column, and the physical line's text.
#[derive(Debug, Clone, PartialEq)]
pub struct Position {
    pub line: usize,
    pub col: usize,
    pub line_text: String,
}

impl LogicalLine {
    /// Map a byte offset of `text` back to its physical line and column.
    pub fn position(&self, offset: usize) -> Position {
        let piece = self
            .pieces
            .iter()
            .rev()
            .find(|p| p.logical_start <= offset)
            .unwrap_or(&self.pieces[0]);
        let in_piece = offset - piece.logical_start;
        let line_text = self.physical[piece.line - self.first_line].clone();
        let byte_col = piece.col_start + in_piece;
        let col = line_text
            .get(..byte_col.min(line_text.len()))
            .map_or(byte_col, |s| s.chars().count())
            + 1;
        Position {
            line: piece.line,
            col,
            line_text,
        }
    }
}

/// Remove a `#` comment, respecting quoted strings.
fn strip_comment(line: &str) -> &str {
    let mut in_str = false;
    for (i, c) in line.char_indices() {
        match c {
            '"' => in_str = !in_str,
            '#' if !in_str => return &line[..i],
            _ => {}
        }
    }
    line
}

/// Split a script into logical lines; blank and comment-only lines are dropped.
pub fn logical_lines(text: &str) -> Vec<LogicalLine> {
    let mut out = Vec::new();
    let mut cur: Option<LogicalLine> = None;
    for (i, raw) in text.lines().enumerate() {
        let lineno = i + 1;
        let code = strip_comment(raw);
        let trimmed_end = code.trim_end();
        let (body, continues) = match trimmed_end.strip_suffix('\\') {
            Some(b) => (b, true),
            None => (trimmed_end, false),
        };
        let ll = cur.get_or_insert_with(|| LogicalLine {
            text: String::new(),
            pieces: Vec::new(),
            first_line: lineno,
            physical: Vec::new(),
        });
        if !ll.text.is_empty() {
            ll.text.push(' ');
        }
        ll.pieces.push(Piece {
            logical_start: ll.text.len(),
            line: lineno,
            col_start: 0,
        });
        ll.text.push_str(body);
        ll.physical.push(raw.to_string());
        if !continues {
            let done = cur.take().unwrap();
            if !done.text.trim().is_empty() {
                out.push(done);
            }
        }
    }
    if let Some(done) = cur {
        if !done.text.trim().is_empty() {
            out.push(done);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn continuation_maps_back_to_physical_lines() {
        let src = "# header\ntrain T cars=5 \\\n   speed=430 km/h  # fast\n\nlist\n";
        let lines = logical_lines(src);
        assert_eq!(lines.len(), 2);
        let t = &lines[0];
        let off = t.text.find("speed").unwrap();
        let p = t.position(off);
        assert_eq!((p.line, p.col), (3, 4));
        assert_eq!(t.position(0).line, 2);
        assert_eq!(lines[1].text, "list");
    }

    #[test]
    fn hash_inside_string_is_not_a_comment() {
        let lines = logical_lines("plot x to \"a#b.svg\" # c");
        assert_eq!(lines[0].text.trim_end(), "plot x to \"a#b.svg\"");
    }
}
