//! The repository's cross-references resolve.
//!
//! Over the text files of the repository (walked from the workspace root, skipping
//! `target/`, `.git/` and other hidden directories such as local virtual environments,
//! and the figure data under `docs/figures/`):
//!
//! - every relative Markdown link `[text](path)` or image `![alt](path)` in a `.md` file
//!   names an existing file or directory (relative to the Markdown file; a leading `/`
//!   is the repository root). `http(s)://`, `mailto:` and other URLs and links to an
//!   anchor of the same page (`#…`) are not checked; of `path#anchor` the path is.
//!   Links inside fenced code blocks and inline code are not links and are skipped.
//! - every citation of a docs page by section in a `.rs`, `.md` or `.toml` file — the
//!   page path followed by `§` and a number, or by the word `section` and a number, as
//!   the doc comments write them — names an existing file under `docs/` that has a
//!   Markdown heading whose text starts with that number and a period (`## 5. …`). A
//!   range (`§5–§7`) needs both ends.
//!
//! A failure lists every broken reference as `file:line: what`, so one run shows all.

use std::fs;
use std::path::{Path, PathBuf};

/// Files exempt from the link check, with the reason. An exemption that is no longer
/// needed fails the test, so it cannot outlive its reason.
const LINK_EXEMPT: &[(&str, &str)] = &[];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The `.md`, `.rs` and `.toml` files of the repository, sorted.
fn text_files(root: &Path) -> Vec<PathBuf> {
    fn walk(dir: &Path, root: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = fs::read_dir(dir) else {
            return;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            let name = entry.file_name();
            let name = name.to_string_lossy();
            if path.is_dir() {
                // build output, git data, and hidden directories (.git, .ci, local
                // virtual environments) are not the repository's documentation
                if name == "target" || name.starts_with('.') {
                    continue;
                }
                walk(&path, root, out);
            } else if matches!(
                path.extension().and_then(|e| e.to_str()),
                Some("md" | "rs" | "toml")
            ) && !path.starts_with(root.join("docs").join("figures"))
            {
                out.push(path);
            }
        }
    }
    let mut out = Vec::new();
    walk(root, root, &mut out);
    out.sort();
    out
}

fn relative(path: &Path) -> String {
    path.strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string()
}

/// The line with inline code spans (`` `…` ``, ``` ``…`` ```) blanked out.
fn strip_inline_code(line: &str) -> String {
    let chars: Vec<char> = line.chars().collect();
    let mut out = String::with_capacity(line.len());
    let mut i = 0;
    while i < chars.len() {
        if chars[i] != '`' {
            out.push(chars[i]);
            i += 1;
            continue;
        }
        let run = chars[i..].iter().take_while(|c| **c == '`').count();
        // the closing run of exactly `run` backticks
        let mut j = i + run;
        let mut close = None;
        while j < chars.len() {
            if chars[j] == '`' {
                let r = chars[j..].iter().take_while(|c| **c == '`').count();
                if r == run {
                    close = Some(j);
                    break;
                }
                j += r;
            } else {
                j += 1;
            }
        }
        match close {
            Some(j) => {
                out.extend(std::iter::repeat_n(' ', j + run - i));
                i = j + run;
            }
            None => {
                out.extend(&chars[i..i + run]);
                i += run;
            }
        }
    }
    out
}

/// `(line number, link target)` of every Markdown link and image outside code.
fn markdown_links(text: &str) -> Vec<(usize, String)> {
    let mut links = Vec::new();
    let mut fence: Option<String> = None;
    for (n, raw) in text.lines().enumerate() {
        let trimmed = raw.trim_start();
        let marker: String = trimmed
            .chars()
            .take_while(|c| *c == '`' || *c == '~')
            .collect();
        if marker.len() >= 3 && marker.chars().all(|c| c == marker.chars().next().unwrap()) {
            match &fence {
                None => fence = Some(marker),
                Some(open) if marker.starts_with(open.as_str()) => fence = None,
                Some(_) => {}
            }
            continue;
        }
        if fence.is_some() {
            continue;
        }
        let line = strip_inline_code(raw);
        let mut from = 0;
        while let Some(k) = line[from..].find("](") {
            let at = from + k;
            from = at + 2;
            if !line[..at].contains('[') {
                continue;
            }
            // the target runs to the matching parenthesis
            let rest = &line[at + 2..];
            let mut depth = 0usize;
            let mut end = None;
            for (j, c) in rest.char_indices() {
                match c {
                    '(' => depth += 1,
                    ')' if depth == 0 => {
                        end = Some(j);
                        break;
                    }
                    ')' => depth -= 1,
                    _ => {}
                }
            }
            let Some(end) = end else {
                continue;
            };
            let inner = rest[..end].trim();
            let target = if let Some(t) = inner.strip_prefix('<') {
                t.split('>').next().unwrap_or("")
            } else {
                inner.split_whitespace().next().unwrap_or("")
            };
            links.push((n + 1, target.to_string()));
        }
    }
    links
}

/// Whether a link target is an external URL (a scheme such as `https:` or `mailto:`, or
/// `//host`).
fn is_external(target: &str) -> bool {
    if target.starts_with("//") {
        return true;
    }
    match target.find(':') {
        Some(i) => {
            let scheme = &target[..i];
            !scheme.is_empty()
                && scheme
                    .chars()
                    .next()
                    .is_some_and(|c| c.is_ascii_alphabetic())
                && scheme
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c))
        }
        None => false,
    }
}

/// The file a relative link target points to, or `None` when it is not checked.
fn link_path(md_file: &Path, target: &str) -> Option<PathBuf> {
    if target.is_empty() || target.starts_with('#') || is_external(target) {
        return None;
    }
    let path = target.split(['#', '?']).next().unwrap_or("");
    let path = path.replace("%20", " ");
    Some(match path.strip_prefix('/') {
        Some(p) => root().join(p),
        None => md_file.parent().unwrap_or(Path::new(".")).join(path),
    })
}

/// A section number at the start of `s` (`5`, `5.2`), and the rest.
fn section_number(s: &str) -> Option<(String, &str)> {
    let bytes = s.as_bytes();
    let mut end = 0;
    while end < bytes.len() && bytes[end].is_ascii_digit() {
        end += 1;
    }
    if end == 0 {
        return None;
    }
    // ".digits" continues the number; a "." before anything else ends the sentence
    while end + 1 < bytes.len() && bytes[end] == b'.' && bytes[end + 1].is_ascii_digit() {
        end += 1;
        while end < bytes.len() && bytes[end].is_ascii_digit() {
            end += 1;
        }
    }
    Some((s[..end].to_string(), &s[end..]))
}

/// A section citation of a docs page: `(line, page name, section numbers)`.
type Citation = (usize, String, Vec<String>);

/// Every `docs/NAME.md` followed by `§N` (or `section N`), with a range's end.
fn citations(text: &str) -> Vec<Citation> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let mut from = 0;
        while let Some(k) = line[from..].find("docs/") {
            let start = from + k + "docs/".len();
            from = start;
            let rest = &line[start..];
            let name_len = rest
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '-' || c == '_'))
                .unwrap_or(rest.len());
            let name = &rest[..name_len];
            let Some(after) = rest[name_len..].strip_prefix(".md") else {
                continue;
            };
            if name.is_empty() {
                continue;
            }
            let after = after.trim_start_matches(' ');
            let numbered = if let Some(s) = after.strip_prefix('§') {
                Some(s.trim_start_matches('§').trim_start_matches(' '))
            } else {
                ["sections ", "section ", "Sections ", "Section "]
                    .iter()
                    .find_map(|w| after.strip_prefix(w))
                    .map(|s| s.trim_start_matches(' '))
            };
            let Some(numbered) = numbered else {
                continue;
            };
            let Some((first, tail)) = section_number(numbered) else {
                continue;
            };
            let mut sections = vec![first];
            // a range: §5–§7, §5-7, sections 5–7
            for dash in ["–", "-"] {
                if let Some(t) = tail.strip_prefix(dash) {
                    let t = t.trim_start_matches('§');
                    if let Some((last, _)) = section_number(t) {
                        sections.push(last);
                    }
                    break;
                }
            }
            out.push((n + 1, name.to_string(), sections));
        }
    }
    out
}

/// The numbers that start the headings of a Markdown page (`## 5. Title` gives `5`),
/// outside fenced code.
fn heading_numbers(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_fence = false;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("```") || t.starts_with("~~~") {
            in_fence = !in_fence;
            continue;
        }
        if in_fence || !t.starts_with('#') {
            continue;
        }
        let title = t.trim_start_matches('#').trim_start();
        // `5. Title`; a subsection may also be written `5.2 Title`
        if let Some((number, rest)) = section_number(title)
            && (rest.starts_with('.') || (number.contains('.') && rest.starts_with(' ')))
        {
            out.push(number);
        }
    }
    out
}

/// Broken links of one Markdown file, as `file:line: message`.
fn broken_links(path: &Path, text: &str) -> Vec<String> {
    markdown_links(text)
        .into_iter()
        .filter_map(|(line, target)| {
            let resolved = link_path(path, &target)?;
            // a link out of the repository does not exist for a user who cloned it,
            // whatever this machine has beside the checkout
            let inside = resolved
                .canonicalize()
                .is_ok_and(|p| root().canonicalize().is_ok_and(|r| p.starts_with(r)));
            (!inside).then(|| {
                format!(
                    "{}:{line}: link ({target}) points to {}, which does not exist in the repository",
                    relative(path),
                    relative(&resolved)
                )
            })
        })
        .collect()
}

/// Broken section citations of one file, as `file:line: message`.
fn broken_citations(path: &Path, text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (line, name, sections) in citations(text) {
        let page = root().join("docs").join(format!("{name}.md"));
        let cited = format!("docs/{name}.md §{}", sections.join("–§"));
        let Ok(doc) = fs::read_to_string(&page) else {
            out.push(format!(
                "{}:{line}: cites {cited}, but docs/{name}.md does not exist",
                relative(path)
            ));
            continue;
        };
        let have = heading_numbers(&doc);
        for s in &sections {
            if !have.contains(s) {
                out.push(format!(
                    "{}:{line}: cites {cited}, but docs/{name}.md has no heading \"{s}. …\" \
                     (its numbered headings: {})",
                    relative(path),
                    have.join(", ")
                ));
            }
        }
    }
    out
}

#[test]
fn every_relative_link_and_section_citation_resolves() {
    let root = root();
    let files = text_files(&root);
    assert!(
        files.iter().any(|f| f.ends_with("gearhbm-core/src/lib.rs")),
        "the walk from {} found no sources",
        root.display()
    );
    let mut failures = Vec::new();
    let mut exempt_needed = vec![false; LINK_EXEMPT.len()];
    for path in &files {
        let Ok(text) = fs::read_to_string(path) else {
            continue;
        };
        if path.extension().is_some_and(|e| e == "md") {
            let broken = broken_links(path, &text);
            let rel = relative(path);
            match LINK_EXEMPT.iter().position(|(f, _)| *f == rel) {
                Some(i) => exempt_needed[i] |= !broken.is_empty(),
                None => failures.extend(broken),
            }
        }
        failures.extend(broken_citations(path, &text));
    }
    for ((file, reason), needed) in LINK_EXEMPT.iter().zip(exempt_needed) {
        if !needed {
            failures.push(format!(
                "{file}: exempt from the link check ({reason}), but all its links resolve \
                 now: remove it from LINK_EXEMPT in tests/docs_links.rs"
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} broken reference(s):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The code cites docs/model.md by section numbers 1–11; each must be a heading there.
#[test]
fn model_page_has_the_numbered_sections_the_code_cites() {
    let text =
        fs::read_to_string(root().join("docs").join("model.md")).expect("docs/model.md exists");
    let have = heading_numbers(&text);
    for n in 1..=11 {
        assert!(
            have.contains(&n.to_string()),
            "docs/model.md has no heading \"## {n}. …\" (it has {have:?})"
        );
    }
}

/// The scanners find what they must and skip what they must, on a page made up here
/// (the citations are assembled at run time, so this file cites nothing itself).
#[test]
fn scanners_find_links_and_citations() {
    let page = concat!(
        "See [the model](model.md#5-x) and ![fig](figures/a.svg \"title\").\n",
        "An [anchor](#here), a [site](https://example.org/a.md), `[code](no.md)`.\n",
        "```\n[in a block](nowhere.md)\n```\n",
        "A [bad one](no/such/file.md) and k[i](tau).\n",
    );
    let links: Vec<String> = markdown_links(page).into_iter().map(|l| l.1).collect();
    assert_eq!(
        links,
        [
            "model.md#5-x",
            "figures/a.svg",
            "#here",
            "https://example.org/a.md",
            "no/such/file.md",
            "tau"
        ]
    );
    let md = root().join("docs").join("page.md");
    assert_eq!(link_path(&md, "#here"), None);
    assert_eq!(link_path(&md, "https://example.org/a.md"), None);
    assert_eq!(
        link_path(&md, "model.md#5-x"),
        Some(root().join("docs").join("model.md"))
    );
    assert_eq!(link_path(&md, "/README.md"), Some(root().join("README.md")));
    assert_eq!(
        broken_links(&md, page).len(),
        3,
        "figures/a.svg, no/such, tau"
    );

    let d = "docs/";
    let text = format!(
        "// {d}model.md §5 and {d}model.md § 10, {d}model.md section 3.\n\
         // {d}model.md §5–§7, {d}model.md §2-4; {d}cli.md alone; {d}model.md §N\n"
    );
    let c = citations(&text);
    let got: Vec<(usize, &str, Vec<&str>)> = c
        .iter()
        .map(|(l, n, s)| (*l, n.as_str(), s.iter().map(String::as_str).collect()))
        .collect();
    assert_eq!(
        got,
        [
            (1, "model", vec!["5"]),
            (1, "model", vec!["10"]),
            (1, "model", vec!["3"]),
            (2, "model", vec!["5", "7"]),
            (2, "model", vec!["2", "4"]),
        ]
    );
    let bad = format!("{d}model.md §99 {d}nosuchpage.md §1");
    assert_eq!(broken_citations(&md, &bad).len(), 2);

    assert_eq!(
        heading_numbers("# Title\n## 5. Five\n### 5.2 Sub\n## 10. Ten\n```\n## 7. no\n```\n"),
        ["5", "5.2", "10"]
    );
}
