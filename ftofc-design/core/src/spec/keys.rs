//! Where each key of the spec belongs, read from the spec's own definition (the serde mirror in
//! `raw`), so that a key in the wrong table can name the table it belongs to (issue 15): probe
//! documents with an unknown key make serde list the fields of the top level and of every table.

use super::raw::RawSpec;
use std::sync::OnceLock;

/// An unknown key no table has: its "unknown field" error lists the table's fields.
const PROBE: &str = "__ftofc_probe__";

/// `(table, fields)`: `""` for the top level, then each table (`observer`, ...), in the
/// definition's order.
fn tables() -> &'static [(String, Vec<String>)] {
    static TABLES: OnceLock<Vec<(String, Vec<String>)>> = OnceLock::new();
    TABLES.get_or_init(|| {
        let mut out = Vec::new();
        let Some(top) = probe("") else { return out };
        for key in &top {
            if let Some(fields) = probe(key) {
                out.push((key.clone(), fields));
            }
        }
        out.insert(0, (String::new(), top));
        out
    })
}

/// The fields serde expects in `table` (`""`: the top level), or `None` if it is not a table
/// of the mirror.
fn probe(table: &str) -> Option<Vec<String>> {
    let text = if table.is_empty() {
        format!("{PROBE} = 0")
    } else {
        format!("[{table}]\n{PROBE} = 0")
    };
    let Err(e) = toml::from_str::<RawSpec>(&text) else {
        return None;
    };
    let msg = e.message().to_string();
    let rest = msg.strip_prefix(&format!("unknown field `{PROBE}`, expected "))?;
    Some(
        rest.split('`')
            .skip(1)
            .step_by(2)
            .map(str::to_string)
            .collect(),
    )
}

/// Every key of the spec format by its dotted path (`dt`, `observer.T`, `plant.x0`), tables
/// left out, in the definition's order: read from the spec's own definition, so a key added to
/// the format is listed without a second list to edit.
///
/// ```
/// let keys = ftofc_design_core::spec::keys();
/// assert!(keys.iter().any(|k| k == "observer.sigma_S") && keys.iter().any(|k| k == "dt"));
/// assert!(!keys.iter().any(|k| k == "observer"));
/// ```
pub fn keys() -> Vec<String> {
    let all = tables();
    let is_table = |k: &str| all.iter().any(|(t, _)| t == k);
    all.iter()
        .flat_map(|(table, fields)| {
            fields.iter().filter_map(move |f| match table.as_str() {
                "" if is_table(f) => None,
                "" => Some(f.clone()),
                t => Some(format!("{t}.{f}")),
            })
        })
        .collect()
}

/// For `key`, unknown in `table` (`""`: the top level), where it does belong, as a sentence
/// (`` `dt` is a top-level key ``, `` `k2` belongs in [controller] ``); `None` when no table has it.
pub(super) fn belongs(key: &str, table: &str) -> Option<String> {
    let homes: Vec<&str> = tables()
        .iter()
        .filter(|(t, fields)| t != table && fields.iter().any(|f| f == key))
        .map(|(t, _)| t.as_str())
        .collect();
    if homes.is_empty() {
        return None;
    }
    if homes.contains(&"") {
        return Some(format!(
            "`{key}` is a top-level key (write it before the first [table])"
        ));
    }
    let list: Vec<String> = homes.iter().map(|t| format!("[{t}]")).collect();
    Some(format!("`{key}` belongs in {}", list.join(" or ")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_are_read_from_the_definition() {
        let t = tables();
        let names: Vec<&str> = t.iter().map(|(n, _)| n.as_str()).collect();
        for want in ["", "observer", "controller", "plant", "sweep"] {
            assert!(names.contains(&want), "{names:?}");
        }
        // A key of each, spelt as in the file.
        assert!(belongs("dt", "observer").unwrap().contains("top-level"));
        assert_eq!(belongs("k2", "").unwrap(), "`k2` belongs in [controller]");
        assert_eq!(
            belongs("bandwidth", "").unwrap(),
            "`bandwidth` belongs in [observer] or [controller]"
        );
        assert_eq!(
            belongs("sigma_S", "controller").unwrap(),
            "`sigma_S` belongs in [observer]"
        );
        assert!(belongs("no_such_key", "").is_none());
    }
}
