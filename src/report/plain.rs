//! Words from a study file as vtb shows them on the terminal and in `summary.md`: a
//! control character (an escape sequence in a `description` or a bound's `clause`) is
//! written out as `\u{1b}`, never passed to the terminal raw. JSON escapes its own and
//! JUnit drops them.

use std::borrow::Cow;

/// `text` on one line: every control character escaped, line breaks too (a table cell,
/// a console line).
pub fn one_line(text: &str) -> Cow<'_, str> {
    escaped(text, |_| true)
}

/// `text` as a paragraph: its line breaks and tabs kept, every other control character
/// escaped.
pub fn paragraph(text: &str) -> Cow<'_, str> {
    escaped(text, |c| c != '\n' && c != '\t')
}

fn escaped(text: &str, escape: impl Fn(char) -> bool) -> Cow<'_, str> {
    let hides = |c: char| c.is_control() && escape(c);
    if !text.chars().any(hides) {
        return Cow::Borrowed(text);
    }
    Cow::Owned(text.chars().map(|c| if hides(c) { format!("\\u{{{:x}}}", c as u32) } else { c.to_string() }).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_written_out() {
        assert_eq!(one_line("EN 1990 A2"), "EN 1990 A2");
        assert!(matches!(one_line("plain"), Cow::Borrowed(_)));
        assert_eq!(one_line("red \u{1b}[31m\nnext"), "red \\u{1b}[31m\\u{a}next");
        assert_eq!(paragraph("a\tb\nc\u{7}"), "a\tb\nc\\u{7}");
    }
}
