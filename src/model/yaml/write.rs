//! The layouts new text is written in: a flow map on one line, block entries on lines of
//! their own. Nothing here knows the schema.

/// A flow map of `key: value` pairs, `{ x: 0, m: 1 }` (`{  }` when there are none).
pub(crate) fn flow_map<'a>(pairs: impl IntoIterator<Item = (&'a str, String)>) -> String {
    let body: Vec<String> = pairs
        .into_iter()
        .map(|(k, v)| format!("{k}: {v}"))
        .collect();
    format!("{{ {} }}", body.join(", "))
}

/// Block entries as they follow a key's colon: a line break, `indent`, `key: value`, for
/// each pair.
pub(crate) fn block_entries<'a>(
    indent: &str,
    nl: &str,
    pairs: impl IntoIterator<Item = (&'a str, String)>,
) -> String {
    pairs
        .into_iter()
        .map(|(k, v)| format!("{nl}{indent}{k}: {v}"))
        .collect()
}

/// Block list items as they follow a key's colon: a line break, `indent`, `- item`, for each.
pub(crate) fn block_items(
    indent: &str,
    nl: &str,
    items: impl IntoIterator<Item = String>,
) -> String {
    items
        .into_iter()
        .map(|i| format!("{nl}{indent}- {i}"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts() {
        assert_eq!(
            flow_map([("x", "0".into()), ("m", "1".into())]),
            "{ x: 0, m: 1 }"
        );
        assert_eq!(flow_map([]), "{  }");
        assert_eq!(
            block_entries("  ", "\n", [("a", "1".into()), ("b", "x".into())]),
            "\n  a: 1\n  b: x"
        );
        assert_eq!(
            block_items("  ", "\r\n", ["{ x: 1 }".to_string()]),
            "\r\n  - { x: 1 }"
        );
    }
}
