//! The configuration keys as the README documents them: its "Configuration
//! keys" table is the one place where each key's unit, default and meaning
//! are written. It is read here, at compile time, for the Python package's
//! `Config.keys()` and help; a test checks that it names every key of
//! [`crate::config::Config`] and nothing else, so the two cannot drift.

/// One key's row of the README's table.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct KeyDoc {
    /// The key as config.toml spells it.
    pub key: String,
    /// Its unit (cgs), empty for a word or a count.
    pub unit: String,
    /// Its default, as the table gives it ("absent" for an optional key).
    pub default: String,
    /// What it sets.
    pub meaning: String,
}

/// The README, for its table.
const README: &str = include_str!("../../../README.md");

/// The heading of the table's section.
const HEADING: &str = "### Configuration keys";

/// The table's cells of one row: split at `|` but not at an escaped `\|`,
/// the escape undone and the code marks dropped.
fn cells(row: &str) -> Vec<String> {
    let mut cells = vec![String::new()];
    let mut chars = row.trim().trim_start_matches('|').chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                cells.last_mut().expect("one cell at least").push('|');
                chars.next();
            }
            '|' => cells.push(String::new()),
            '`' => {}
            c => cells.last_mut().expect("one cell at least").push(c),
        }
    }
    if cells.last().is_some_and(|c| c.trim().is_empty()) {
        cells.pop();
    }
    cells.into_iter().map(|c| c.trim().to_string()).collect()
}

/// Every key of the README's table, in its order. A row of several keys
/// (`width`, `height`) gives one entry each, with the row's unit, default
/// and meaning.
pub fn key_docs() -> Vec<KeyDoc> {
    let table = README
        .split_once(HEADING)
        .map_or("", |(_, rest)| rest)
        .lines()
        .skip_while(|l| !l.starts_with("| key |"))
        .skip(2)
        .take_while(|l| l.starts_with('|'));
    let mut docs = Vec::new();
    for row in table {
        let raw_keys = row.trim_start_matches('|').split('|').next().unwrap_or("");
        let c = cells(row);
        let [_, unit, default, meaning] = &c[..] else {
            continue;
        };
        for key in raw_keys.split('`').skip(1).step_by(2) {
            docs.push(KeyDoc {
                key: key.to_string(),
                unit: unit.clone(),
                default: default.clone(),
                meaning: meaning.clone(),
            });
        }
    }
    docs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;

    /// Every field of `Config`, from serde's own list in the message for an
    /// unknown key.
    fn config_keys() -> Vec<String> {
        let mut table = toml::Table::try_from(Config::default()).unwrap();
        table.insert("no_such_key".into(), toml::Value::Integer(0));
        let e = Config::from_toml(&toml::to_string(&table).unwrap()).unwrap_err();
        let message = e.to_string();
        let expected = message
            .split_once("expected one of")
            .expect("serde lists the fields")
            .1;
        expected
            .split('`')
            .skip(1)
            .step_by(2)
            .map(str::to_string)
            .collect()
    }

    #[test]
    fn the_readme_documents_every_key_and_no_other() {
        let docs = key_docs();
        let documented: Vec<&str> = docs.iter().map(|d| d.key.as_str()).collect();
        let keys = config_keys();
        assert!(keys.len() > 40, "{keys:?}");
        for k in &keys {
            assert!(
                documented.contains(&k.as_str()),
                "`{k}` has no row in README.md's table"
            );
        }
        for d in &documented {
            assert!(
                keys.iter().any(|k| k == d),
                "README.md documents `{d}`, not a key"
            );
        }
        let mut unique = documented.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), documented.len(), "a key documented twice");
    }

    #[test]
    fn rows_keep_their_unit_default_and_escaped_bars() {
        let docs = key_docs();
        let find = |k: &str| docs.iter().find(|d| d.key == k).unwrap();
        let radius = find("radius");
        assert_eq!(
            (radius.unit.as_str(), radius.default.as_str()),
            ("cm", "20")
        );
        assert_eq!(find("time_step").default, "\"auto\"");
        assert_eq!(find("width").meaning, find("height").meaning);
        // An escaped bar inside a cell stays in it.
        assert!(find("max_energy_error").meaning.contains("|ledger error|"));
        assert_eq!(
            cells("| `a` | cm | 1 | x \\| y |"),
            ["a", "cm", "1", "x | y"]
        );
    }
}
