//! The documentation a user reads: the key table of `docs/workbench.md` is generated from
//! `src/tui/keymap.rs` and checked here; the README stays short, and every link between the
//! README and `docs/` reaches a file and a heading that exist.

use std::path::{Path, PathBuf};

const BEGIN: &str = "<!-- keymap:begin";
const END: &str = "<!-- keymap:end -->";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

#[cfg(feature = "tui")]
/// The text between the key table markers (after the begin marker's line).
fn key_table(doc: &str) -> Option<String> {
    let start = doc.find(BEGIN)?;
    let body = &doc[start..];
    let body = &body[body.find('\n')? + 1..];
    let end = body.find(END)?;
    Some(body[..end].to_string())
}

#[cfg(feature = "tui")]
#[test]
fn the_key_table_in_the_workbench_docs_is_generated_from_the_key_table() {
    let want = wingmodes::tui::keymap::markdown_table();
    let got = key_table(&read("docs/workbench.md")).expect("docs/workbench.md has the markers");
    assert!(
        got == want,
        "docs/workbench.md's key table differs from src/tui/keymap.rs; replace the lines \
         between the markers with:\n{want}"
    );
}

#[test]
fn the_readme_is_read_in_five_minutes() {
    let readme = read("README.md");
    let lines = readme.lines().count();
    assert!(lines <= 300, "README.md has {lines} lines (at most 300)");
    for must in [
        "cargo run --release",
        "cargo test --release",
        "cargo install --path .",
    ] {
        assert!(readme.contains(must), "README.md does not say `{must}`");
    }
}

/// GitHub's anchor of a heading: lower case, punctuation other than `-` and `_` dropped,
/// spaces to `-`.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a markdown file's headings (outside code fences).
fn anchors(text: &str) -> Vec<String> {
    let mut fence = false;
    let mut out = Vec::new();
    for l in text.lines() {
        if l.starts_with("```") {
            fence = !fence;
        } else if !fence && l.starts_with('#') {
            out.push(anchor(l.trim_start_matches('#')));
        }
    }
    out
}

/// Relative link targets `(file, anchor)` of the markdown links `[..](target)` in a text.
fn links(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("](") {
        let after = &rest[i + 2..];
        let Some(j) = after.find(')') else { break };
        let target = &after[..j];
        if !target.contains("://") && !target.contains(' ') && !target.is_empty() {
            out.push(target.to_string());
        }
        rest = &after[j..];
    }
    out
}

#[test]
fn every_link_between_the_readme_and_the_docs_resolves() {
    let mut docs: Vec<PathBuf> = vec![root().join("README.md")];
    for e in std::fs::read_dir(root().join("docs")).unwrap().flatten() {
        if e.path().extension().is_some_and(|x| x == "md") {
            docs.push(e.path());
        }
    }
    let mut problems = Vec::new();
    let mut checked = 0;
    for doc in &docs {
        let text = std::fs::read_to_string(doc).unwrap();
        let dir = doc.parent().unwrap_or(Path::new("."));
        for target in links(&text) {
            checked += 1;
            let (file, frag) = match target.split_once('#') {
                Some((f, a)) => (f, Some(a)),
                None => (target.as_str(), None),
            };
            let path = if file.is_empty() {
                doc.clone()
            } else {
                dir.join(file)
            };
            let name = doc
                .strip_prefix(root())
                .unwrap_or(doc)
                .display()
                .to_string();
            let Ok(linked) = std::fs::read_to_string(&path) else {
                if !path.exists() {
                    problems.push(format!("{name}: {target}: no such file"));
                }
                continue;
            };
            if let Some(a) = frag
                && path.extension().is_some_and(|x| x == "md")
                && !anchors(&linked).iter().any(|h| h == a)
            {
                problems.push(format!("{name}: {target}: no such heading"));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    assert!(checked >= 10, "only {checked} links found");
}

#[test]
fn the_link_checker_sees_a_bad_anchor() {
    assert_eq!(
        anchor(" Saving: what a save changes, and what it does not"),
        "saving-what-a-save-changes-and-what-it-does-not"
    );
    assert_eq!(anchor("Export (`x`)"), "export-x");
    assert_eq!(
        links("see [a](docs/cli.md#solve) and [b](https://x.y)"),
        ["docs/cli.md#solve"]
    );
    assert!(!anchors("# One\n```\n# not a heading\n```\n").contains(&"not-a-heading".to_string()));
}
