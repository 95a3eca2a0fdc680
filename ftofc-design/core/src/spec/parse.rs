//! TOML text to the raw mirror, with serde's errors turned into messages that name the dotted
//! field first and keep the parser's line excerpt.

use super::raw::RawSpec;
use crate::error::{shorten_echoes, Error, Result, MAX_ECHO};

/// Deserializes `text` into the raw mirror; an error is an [`Error::Parse`] from `origin`.
pub(super) fn raw_spec(text: &str, origin: &str) -> Result<RawSpec> {
    deserialize(text).map_err(|(field, e)| parse_error(origin, field, &e))
}

/// A spec that is not UTF-8 text: the byte offset, line and column of the first bad byte.
pub(super) fn utf8_error(origin: &str, e: &std::string::FromUtf8Error) -> Error {
    let bytes = e.as_bytes();
    let at = e.utf8_error().valid_up_to();
    let before = &bytes[..at];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let column = String::from_utf8_lossy(&before[line_start..])
        .chars()
        .count()
        + 1;
    Error::Parse {
        origin: origin.to_string(),
        message: format!(
            "invalid UTF-8 at byte {at} (line {line}, column {column}): byte 0x{:02x}; a spec must be UTF-8 text",
            bytes[at]
        ),
    }
}

/// The message of a serde error at `field` (`None`: the top level, or a syntax error).
fn parse_error(origin: &str, field: Option<String>, e: &toml::de::Error) -> Error {
    let full = e.to_string();
    let hint = wrong_table_hint(field.as_deref(), e.message());
    let message = match field {
        // A missing field of the top level, or a syntax error: no field to name.
        None => full.trim_end().replace('\n', "\n  "),
        Some(field) => {
            // The excerpt ("TOML parse error at line .., column ..", the line, a caret)
            // without the message it ends with, which now leads, after the field.
            let excerpt = full.trim_end();
            let excerpt = excerpt
                .strip_suffix(e.message().trim_end())
                .unwrap_or(excerpt)
                .trim_end();
            if excerpt.is_empty() {
                format!("{field}: {}", e.message().trim_end())
            } else {
                format!(
                    "{field}: {}\n  {}",
                    e.message().trim_end(),
                    excerpt.replace('\n', "\n  ")
                )
            }
        }
    };
    let message = match hint {
        // The hint joins the message's first line (before the excerpt).
        Some(h) => match message.split_once('\n') {
            Some((first, rest)) => format!("{first}: {h}\n{rest}"),
            None => format!("{message}: {h}"),
        },
        None => message,
    };
    Error::Parse {
        origin: origin.to_string(),
        message: shorten_echoes(&window_excerpt(&message)),
    }
}

/// For an "unknown field" error at `field` (`observer.dt`), where that key belongs.
fn wrong_table_hint(field: Option<&str>, message: &str) -> Option<String> {
    let key = message.strip_prefix("unknown field `")?.split('`').next()?;
    let table = field
        .and_then(|f| f.strip_suffix(key))
        .map_or("", |t| t.trim_end_matches('.'));
    super::keys::belongs(key, table)
}

/// The parser's excerpt (`N | source line` and `  |   ^` below it) with a source line longer
/// than `2 * MAX_ECHO` characters cut to a window of that width around the caret, so a 10 MB
/// line is not echoed back.
fn window_excerpt(message: &str) -> String {
    let lines: Vec<&str> = message.lines().collect();
    let content = |l: &str| {
        l.split_once("| ")
            .map(|(g, c)| (g.len() + 2, c.chars().count()))
    };
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    for i in 0..lines.len().saturating_sub(1) {
        let (Some((g, n)), Some((g2, _))) = (content(lines[i]), content(lines[i + 1])) else {
            continue;
        };
        let caret_line = &lines[i + 1][g2..];
        let Some(caret) = caret_line.find('^') else {
            continue;
        };
        if n <= 2 * MAX_ECHO || !caret_line.trim().starts_with('^') {
            continue;
        }
        let start = caret.saturating_sub(MAX_ECHO / 2);
        let cut = |s: &str| -> String {
            let w: String = s.chars().skip(start).take(2 * MAX_ECHO).collect();
            let more = s.chars().count() > start + 2 * MAX_ECHO;
            format!(
                "{}{w}{}",
                if start > 0 { "..." } else { "" },
                if more { "..." } else { "" }
            )
        };
        out[i] = format!("{}{}", &lines[i][..g], cut(&lines[i][g..]));
        let pad = if start > 0 { "   " } else { "" };
        out[i + 1] = format!("{}{pad}{}", &lines[i + 1][..g2], cut(caret_line));
    }
    out.join("\n")
}

/// Deserializes `text`, returning on error the dotted path of the field where it happened
/// (`None` at the top level) with the parser's error.
fn deserialize<T: serde::de::DeserializeOwned>(
    text: &str,
) -> std::result::Result<T, (Option<String>, toml::de::Error)> {
    let de = toml::Deserializer::new(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = dotted(e.path());
        (path, e.into_inner())
    })
}

/// `observer.poles[1].re` for a serde path; `None` for the empty (top-level) path.
fn dotted(path: &serde_path_to_error::Path) -> Option<String> {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Unknown => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push('?');
            }
        }
    }
    (!out.is_empty()).then_some(out)
}
