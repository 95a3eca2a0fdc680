//! Reading numbers out of report and hint texts in tests (included with `#[path]` by the
//! hint unit tests and the integration tests that check hinted values).

/// The number printed right after the first `key` in `text` (digits, `.`, `e`, `-`).
///
/// # Panics
/// When `key` is missing or no number follows it (a test failure).
pub fn after(text: &str, key: &str) -> f64 {
    let rest = &text[text.find(key).unwrap_or_else(|| panic!("{key} in {text}")) + key.len()..];
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || ".e-".contains(c)))
        .unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|_| panic!("a number after {key} in {text}"))
}
