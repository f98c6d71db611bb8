//! Mutations of a TOML file's text, line by line: a value replaced by a hostile one (NaN, an
//! infinity, a huge or negative number, another type), a line deleted, duplicated or swapped,
//! printable garbage inserted, the text cut. And the `key = value` lines of a file with their
//! table, for targeted corruptions.

use proptest::prelude::*;

/// One edit of a text; a position is taken modulo the number of lines (or characters).
#[derive(Debug, Clone)]
pub enum Edit {
    /// The value of the `key = value` line at this position (if it is one) replaced.
    Value(usize, String),
    /// A line removed.
    Delete(usize),
    /// A line written twice.
    Duplicate(usize),
    /// Two lines exchanged.
    Swap(usize, usize),
    /// A line of text inserted.
    Insert(usize, String),
    /// The text cut at a character.
    Truncate(usize),
}

/// Values no field should take silently.
pub fn hostile_value() -> impl Strategy<Value = String> {
    let fixed = [
        "nan",
        "+nan",
        "-nan",
        "inf",
        "-inf",
        "-1.0",
        "0",
        "0.0",
        "-0.0",
        "1e308",
        "-1e308",
        "1e-320",
        "\"\"",
        "\"text\"",
        "[]",
        "[1.0, 2.0]",
        "[nan]",
        "true",
        "{}",
        "{ x = 1 }",
        "18446744073709551616",
        "-9223372036854775809",
        "1979-05-27T07:32:00Z",
    ];
    prop_oneof![
        proptest::sample::select(fixed.to_vec()).prop_map(str::to_owned),
        any::<f64>().prop_map(|v| format!("{v:?}")),
        any::<i64>().prop_map(|v| v.to_string()),
        "\\PC{0,12}",
    ]
}

/// An edit (see [`Edit`]).
pub fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        4 => (any::<usize>(), hostile_value()).prop_map(|(i, v)| Edit::Value(i, v)),
        1 => any::<usize>().prop_map(Edit::Delete),
        1 => any::<usize>().prop_map(Edit::Duplicate),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::Swap(a, b)),
        1 => (any::<usize>(), "[ -~]{0,30}").prop_map(|(i, l)| Edit::Insert(i, l)),
        1 => any::<usize>().prop_map(Edit::Truncate),
    ]
}

/// `text` with `edits` applied in order.
pub fn apply(text: &str, edits: &[Edit]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut cut: Option<usize> = None;
    for e in edits {
        let n = lines.len().max(1);
        match e {
            Edit::Value(i, v) => {
                if let Some(line) = lines.get_mut(*i % n)
                    && let Some((key, _)) = key_value(line)
                {
                    *line = format!("{key} = {v}");
                }
            }
            Edit::Delete(i) if !lines.is_empty() => {
                lines.remove(*i % n);
            }
            Edit::Duplicate(i) if !lines.is_empty() => {
                let l = lines[*i % n].clone();
                lines.insert(*i % n, l);
            }
            Edit::Swap(a, b) if !lines.is_empty() => lines.swap(*a % n, *b % n),
            Edit::Insert(i, l) => lines.insert((*i % (n + 1)).min(lines.len()), l.clone()),
            Edit::Truncate(i) => cut = Some(*i),
            _ => {}
        }
    }
    let mut out = lines.join("\n");
    out.push('\n');
    if let Some(i) = cut {
        let chars: Vec<(usize, char)> = out.char_indices().collect();
        let at = chars.get(i % chars.len().max(1)).map_or(0, |(b, _)| *b);
        out.truncate(at);
    }
    out
}

/// The key and value of a `key = value` line (`None` for comments, headers, blanks).
pub fn key_value(line: &str) -> Option<(&str, &str)> {
    let t = line.trim_start();
    if t.starts_with('#') || t.starts_with('[') {
        return None;
    }
    let (k, v) = line.split_once('=')?;
    let key = k.trim();
    let ok = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    ok.then_some((key, v))
}

/// A `key = value` line of a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KeyLine {
    /// 1-based line number.
    pub line: usize,
    /// The key as written.
    pub key: String,
    /// The value as written, without a trailing comment.
    pub value: String,
    /// The enclosing `[table]` or `[[array]]` header (empty at the top), and its line.
    pub table: (String, usize),
}

/// Every `key = value` line of `text`, in order.
pub fn key_lines(text: &str) -> Vec<KeyLine> {
    let mut table = (String::new(), 0);
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(h) = t.strip_prefix('[') {
            let name = h
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or_default();
            table = (name.trim().to_owned(), i + 1);
            continue;
        }
        if let Some((key, value)) = key_value(line) {
            let value = value.split(" #").next().unwrap_or(value).trim().to_owned();
            out.push(KeyLine {
                line: i + 1,
                key: key.to_owned(),
                value,
                table: table.clone(),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "# c\nname = \"x\"\n[t]\na = 1.0   # units\n[[s]]\nb = [1, 2]\n";

    #[test]
    fn key_lines_carry_their_table_and_line() {
        let keys = key_lines(TEXT);
        let got: Vec<_> = keys
            .iter()
            .map(|k| (k.line, k.key.as_str(), k.value.as_str(), k.table.0.as_str()))
            .collect();
        assert_eq!(
            got,
            [
                (2, "name", "\"x\"", ""),
                (4, "a", "1.0", "t"),
                (6, "b", "[1, 2]", "s")
            ]
        );
        assert_eq!(keys[2].table.1, 5);
    }

    #[test]
    fn edits_change_what_they_say() {
        assert_eq!(
            apply(TEXT, &[Edit::Value(3, "nan".into())]),
            "# c\nname = \"x\"\n[t]\na = nan\n[[s]]\nb = [1, 2]\n"
        );
        assert_eq!(apply("a = 1\nb = 2\n", &[Edit::Delete(0)]), "b = 2\n");
        assert_eq!(apply("a = 1\n", &[Edit::Duplicate(0)]), "a = 1\na = 1\n");
        assert_eq!(apply("a = 1\n", &[Edit::Truncate(0)]), "");
    }
}
