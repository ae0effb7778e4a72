//! Where a dotted case-file key (`mesh.stiffness.kk`) is written in the text of a case
//! file, for messages that point at the line of a refused value.

use toml::de::{DeTable, DeValue};

/// The 1-based line and column (in characters) where the last part of `key` is written
/// in `text`: the key of a `key = value` line, or the name in a `[table]` header. `None`
/// when the text does not parse, or does not write that key (a default, or a key reached
/// through an array of tables). An element of an array value (`mesh.stiffness.k[0]`) is at
/// its key.
pub(crate) fn key_position(text: &str, key: &str) -> Option<(usize, usize)> {
    let root = DeTable::parse(text).ok()?;
    let mut table = root.get_ref();
    let mut parts = key.split('.').peekable();
    let mut span = None;
    while let Some(part) = parts.next() {
        // an element of an array value (`k[0]`) is pointed at by its key
        let part = part.split_once('[').map_or(part, |(name, _)| name);
        let (k, v) = table.iter().find(|(k, _)| k.get_ref().as_ref() == part)?;
        span = Some(k.span());
        if parts.peek().is_some() {
            match v.get_ref() {
                DeValue::Table(t) => table = t,
                _ => return None,
            }
        }
    }
    let start = span?.start;
    let before = text.get(..start)?;
    let line = before.matches('\n').count() + 1;
    let column = before
        .rsplit_once('\n')
        .map_or(before, |(_, tail)| tail)
        .chars()
        .count()
        + 1;
    Some((line, column))
}

#[cfg(test)]
mod tests {
    use super::key_position;

    #[test]
    fn keys_are_found_at_their_line_and_column() {
        let text = "[pair]\nteeth = 3\n\n[mesh.stiffness]\nkind = \"profile\"\n  kk = 3\n";
        assert_eq!(key_position(text, "pair.teeth"), Some((2, 1)));
        assert_eq!(key_position(text, "mesh.stiffness.kk"), Some((6, 3)));
        assert_eq!(key_position(text, "mesh.stiffness"), Some((4, 7)));
        let text = "[mesh.stiffness]\nkind = \"table\"\nk = [\"1.5e7\", 2.0]\n";
        assert_eq!(key_position(text, "mesh.stiffness.k[0]"), Some((3, 1)));
        // columns count characters, not bytes
        let text = "[a]\n\"é\" = 1\nb = 2\n[c]\nd = { e = 1, ff = 2 }\n";
        assert_eq!(key_position(text, "a.b"), Some((3, 1)));
        assert_eq!(key_position(text, "c.d.ff"), Some((5, 14)));
        assert_eq!(key_position(text, "a.missing"), None);
        assert_eq!(key_position(text, "a.b.c"), None);
        assert_eq!(key_position("not toml [", "a"), None);
    }
}
