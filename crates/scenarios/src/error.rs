//! Scenario errors: where (file, line, column, field) and what would be valid.

/// Why a scenario was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The file is not valid RON for a scenario.
    #[error("{file}:{line}:{column}: {field_note}{message}\n{excerpt}")]
    Parse {
        /// File name.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// "in field `x`: " or empty.
        field_note: String,
        /// The parser's message.
        message: String,
        /// The offending line with a caret.
        excerpt: String,
    },
    /// A value outside its physical range.
    #[error("{file}: {path} = {value}: {reason}")]
    Invalid {
        /// File name.
        file: String,
        /// Field path, e.g. `particles[2].radius`.
        path: String,
        /// The value as written.
        value: String,
        /// What would be valid.
        reason: String,
    },
    /// A consistency error (unknown material, missing pair law, ...).
    #[error("{file}: {message}")]
    Inconsistent {
        /// File name.
        file: String,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// A recording that a run cannot be restarted from, or its output that cannot be
    /// written: what it lacks.
    #[error("{message}")]
    Recording {
        /// What is missing or does not match.
        message: String,
    },
}

impl ScenarioError {
    /// A [`ScenarioError::Recording`] with this message.
    pub fn recording(message: impl Into<String>) -> Self {
        Self::Recording {
            message: message.into(),
        }
    }
}

/// The field name closest before (line, column) in the text: the last `name:` seen.
fn field_before(text: &str, line: usize, column: usize) -> Option<String> {
    let mut prefix = String::new();
    for (k, l) in text.lines().enumerate() {
        if k + 1 < line {
            prefix.push_str(l);
            prefix.push('\n');
        } else if k + 1 == line {
            let cut = l
                .char_indices()
                .nth(column.saturating_sub(1))
                .map_or(l.len(), |(b, _)| b);
            prefix.push_str(&l[..cut]);
            break;
        }
    }
    // scan backwards for `ident:` outside strings (good enough for scenario files)
    let bytes = prefix.as_bytes();
    let mut i = bytes.len();
    while i > 0 {
        i -= 1;
        if bytes[i] == b':' {
            let mut j = i;
            while j > 0 && bytes[j - 1] == b' ' {
                j -= 1;
            }
            let end = j;
            while j > 0 && (bytes[j - 1].is_ascii_alphanumeric() || bytes[j - 1] == b'_') {
                j -= 1;
            }
            if j < end {
                return Some(prefix[j..end].to_string());
            }
        }
    }
    None
}

/// Turn a RON error into a located scenario error.
pub fn parse_error(text: &str, file: &str, e: ron::error::SpannedError) -> ScenarioError {
    let line = e.span.start.line;
    let column = e.span.start.col;
    let source_line = text.lines().nth(line.saturating_sub(1)).unwrap_or("");
    let excerpt = format!(
        "  {line:>4} | {source_line}\n       | {}^",
        " ".repeat(column.saturating_sub(1))
    );
    let message = e.code.to_string();
    let field_note = if message.contains('`') {
        String::new() // ron already names the field
    } else {
        field_before(text, line, column)
            .map(|f| format!("in field `{f}`: "))
            .unwrap_or_default()
    };
    ScenarioError::Parse {
        file: file.to_owned(),
        line,
        column,
        field_note,
        message,
        excerpt,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_field_before_an_error() {
        let text = "(\n  name: \"x\",\n  radius: \"big\",\n)";
        assert_eq!(field_before(text, 3, 11).as_deref(), Some("radius"));
    }
}
