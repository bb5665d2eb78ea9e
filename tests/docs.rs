//! The repository stands alone and its documentation holds together: no file cites a document
//! kept outside it; every relative link of the README and of the book's pages (`docs/`) reaches a
//! file (and a heading) that exists, the book's inside the book; the book lists every page, builds
//! with mdBook, and every link of the built HTML resolves; and every figure a page quotes is the
//! one `validation/figures.py` computed.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The repository's files: those git tracks or would track (its ignore rules applied), or,
/// outside a git checkout, every file but the build, environment and output folders.
fn repository_files(root: &Path) -> Vec<PathBuf> {
    let listed = std::process::Command::new("git")
        .args([
            "ls-files",
            "-z",
            "--cached",
            "--others",
            "--exclude-standard",
        ])
        .current_dir(root)
        .output();
    if let Some(out) = listed.ok().filter(|o| o.status.success()) {
        return out
            .stdout
            .split(|&b| b == 0)
            .filter(|name| !name.is_empty())
            .map(|name| root.join(String::from_utf8_lossy(name).as_ref()))
            .filter(|path| path.is_file() && !path.is_symlink())
            .collect();
    }
    const SKIPPED: [&str; 7] = [
        ".git",
        "target",
        "node_modules",
        ".venv",
        ".node",
        "__pycache__",
        "out",
    ];
    let mut files = Vec::new();
    let mut folders = vec![root.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).unwrap() {
            let entry = entry.unwrap();
            let kind = entry.file_type().unwrap();
            let skipped = SKIPPED.iter().any(|s| entry.file_name() == *s);
            if kind.is_dir() && !skipped {
                folders.push(entry.path());
            } else if kind.is_file() {
                files.push(entry.path());
            }
        }
    }
    files
}

#[test]
fn no_file_cites_a_document_outside_the_repository() {
    let root = root();
    // Spelt in parts, so that this file does not cite them itself.
    let (reference, interfaces) = (["REFER", "ENCE"].concat(), ["INTER", "FACES"].concat());
    let citations = [
        format!("{reference}.md"),
        format!("{interfaces}.md"),
        format!("{reference} §"),
        format!("{reference} section"),
    ];
    let files = repository_files(&root);
    assert!(
        files.iter().any(|f| f.ends_with("README.md")),
        "the file list misses the README: {} files",
        files.len()
    );
    let mut found = Vec::new();
    for file in &files {
        // Binary files (figures, archives) are not text and cite nothing.
        let Ok(text) = std::fs::read_to_string(file) else {
            continue;
        };
        for (number, line) in text.lines().enumerate() {
            if let Some(c) = citations.iter().find(|c| line.contains(c.as_str())) {
                let name = file.strip_prefix(&root).unwrap().display();
                found.push(format!("{name}:{}: cites {c}", number + 1));
            }
        }
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

/// `text` without its fenced code blocks and inline code spans, where brackets are code.
fn prose(text: &str) -> String {
    let mut out = String::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        for (i, part) in line.split('`').enumerate() {
            if i % 2 == 0 {
                out.push_str(part);
            }
        }
        out.push('\n');
    }
    out
}

/// The targets of the inline links and images `[text](target)` of a Markdown text.
fn link_targets(text: &str) -> Vec<String> {
    let mut targets = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("](") {
        let after = &rest[at + 2..];
        let Some(end) = after.find(')') else { break };
        let target = after[..end].split_whitespace().next().unwrap_or("");
        targets.push(target.to_string());
        rest = &after[end..];
    }
    targets
}

/// GitHub's anchor of a heading: lower case, punctuation dropped, spaces as hyphens.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

fn anchors(markdown: &str) -> HashSet<String> {
    prose(markdown)
        .lines()
        .filter(|l| l.starts_with('#'))
        .map(|l| anchor(l.trim_start_matches('#')))
        .collect()
}

/// The files under `folder` (at any depth) whose names end in `.{extension}`, sorted.
fn files_under(folder: &Path, extension: &str) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut folders = vec![folder.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|e| e == extension) {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// The documentation's Markdown pages: the README and every page of the book's folder `docs/`.
fn pages(root: &Path) -> Vec<PathBuf> {
    let mut pages = vec![root.join("README.md")];
    pages.extend(files_under(&root.join("docs"), "md"));
    pages
}

#[test]
fn every_relative_link_of_the_docs_resolves() {
    let root = root();
    let book = root.join("docs");
    let pages = pages(&root);
    for page in ["conventions.md", "physics.md", "hosts.md", "SUMMARY.md"] {
        assert!(pages.contains(&book.join(page)), "docs/{page}");
    }
    let mut broken = Vec::new();
    let mut checked = 0;
    for page in &pages {
        let text = std::fs::read_to_string(page).unwrap();
        let name = page.strip_prefix(&root).unwrap().display();
        for target in link_targets(&prose(&text)) {
            if target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            checked += 1;
            let (file, fragment) = target.split_once('#').unwrap_or((&target, ""));
            let linked = if file.is_empty() {
                page.clone()
            } else {
                page.parent().unwrap().join(file)
            };
            if !linked.exists() {
                broken.push(format!("{name}: {target}: no such file"));
                continue;
            }
            // the built book holds only its own folder
            let inside = linked
                .canonicalize()
                .unwrap()
                .starts_with(book.canonicalize().unwrap());
            if page.starts_with(&book) && !inside {
                broken.push(format!("{name}: {target}: outside the book (docs/)"));
            } else if !fragment.is_empty() && linked.extension().is_some_and(|e| e == "md") {
                let headings = anchors(&std::fs::read_to_string(&linked).unwrap());
                if !headings.contains(fragment) {
                    broken.push(format!("{name}: {target}: no such heading"));
                }
            }
        }
    }
    assert!(
        checked > 0,
        "no relative link found: the link parser is broken"
    );
    assert!(broken.is_empty(), "{}", broken.join("\n"));
}

#[test]
fn the_book_lists_every_page() {
    let root = root();
    let book = root.join("docs");
    let summary = std::fs::read_to_string(book.join("SUMMARY.md")).unwrap();
    let listed: HashSet<PathBuf> = link_targets(&prose(&summary))
        .iter()
        .map(|target| book.join(target))
        .collect();
    let mut problems: Vec<String> = listed
        .iter()
        .filter(|page| !page.exists())
        .map(|page| format!("SUMMARY.md lists {}, which does not exist", page.display()))
        .collect();
    for page in pages(&root).iter().filter(|p| p.starts_with(&book)) {
        if !page.ends_with("SUMMARY.md") && !listed.contains(page) {
            let name = page.strip_prefix(&root).unwrap().display();
            problems.push(format!(
                "{name} is not in docs/SUMMARY.md, so not in the book"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// mdBook: the one `scripts/test` installs into `.tools/`, or one on the PATH.
fn mdbook(root: &Path) -> PathBuf {
    let local = root.join(".tools/bin/mdbook");
    if local.exists() {
        return local;
    }
    let found = std::process::Command::new("mdbook")
        .arg("--version")
        .output();
    assert!(
        found.is_ok_and(|o| o.status.success()),
        "mdbook is missing: scripts/test installs it into .tools/ ({})",
        MDBOOK_INSTALL
    );
    PathBuf::from("mdbook")
}

const MDBOOK_INSTALL: &str = "cargo install --locked mdbook --version 0.5.4 --no-default-features --features search --root .tools";

/// The `href` and `src` targets of an HTML page.
fn html_targets(html: &str) -> Vec<String> {
    let mut targets = Vec::new();
    for attribute in ["href=\"", "src=\""] {
        let mut rest = html;
        while let Some(at) = rest.find(attribute) {
            let after = &rest[at + attribute.len()..];
            let Some(end) = after.find('"') else { break };
            targets.push(after[..end].to_string());
            rest = &after[end..];
        }
    }
    targets
}

#[test]
fn the_book_builds_and_every_link_of_it_resolves() {
    let root = root();
    let out = std::env::temp_dir().join(format!("vifs-book-{}", std::process::id()));
    let built = std::process::Command::new(mdbook(&root))
        .args(["build", "docs", "--dest-dir"])
        .arg(&out)
        .current_dir(&root)
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&built.stderr);
    assert!(built.status.success(), "mdbook build failed:\n{log}");
    let warnings: Vec<&str> = log.lines().filter(|l| l.contains("WARN")).collect();
    assert!(
        warnings.is_empty(),
        "mdbook warns:\n{}",
        warnings.join("\n")
    );
    let mut broken = Vec::new();
    let mut checked = 0;
    let html = files_under(&out, "html");
    for page in &html {
        let text = std::fs::read_to_string(page).unwrap();
        for target in html_targets(&text) {
            let external = ["://", "mailto:", "javascript:", "{{"]
                .iter()
                .any(|s| target.contains(s));
            if external || target.is_empty() {
                continue;
            }
            checked += 1;
            let (file, fragment) = target.split_once('#').unwrap_or((&target, ""));
            let file = file.split('?').next().unwrap();
            let linked = if file.is_empty() {
                page.clone()
            } else {
                page.parent().unwrap().join(file)
            };
            let name = page.strip_prefix(&out).unwrap().display();
            if !linked.exists() {
                broken.push(format!("{name}: {target}: no such file"));
            } else if !fragment.is_empty() && linked.extension().is_some_and(|e| e == "html") {
                let linked_text = std::fs::read_to_string(&linked).unwrap();
                if !linked_text.contains(&format!("id=\"{fragment}\"")) {
                    broken.push(format!("{name}: {target}: no such anchor"));
                }
            }
        }
    }
    std::fs::remove_dir_all(&out).unwrap();
    assert!(
        html.len() > 20 && checked > 100,
        "{} pages, {checked} links",
        html.len()
    );
    assert!(broken.is_empty(), "{}", broken.join("\n"));
}

/// The figures a page quotes: `<!--fig:KEY-->NUMBER`, as (key, the number as written).
fn quoted_figures(text: &str) -> Vec<(String, String)> {
    let mut quotes = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("<!--fig:") {
        let after = &rest[at + "<!--fig:".len()..];
        let Some(end) = after.find("-->") else { break };
        let number: String = after[end + 3..]
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-')
            .collect();
        quotes.push((after[..end].trim().to_string(), number));
        rest = &after[end..];
    }
    quotes
}

/// Whether `quoted`, as written, is `value` rounded to the decimals it shows.
fn rounds_to(value: f64, quoted: &str) -> bool {
    let Ok(number) = quoted.parse::<f64>() else {
        return false;
    };
    let decimals = quoted.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    (value - number).abs() <= 0.5 * 10f64.powi(-decimals) * (1.0 + 1e-9)
}

#[test]
fn every_quoted_figure_is_the_one_its_script_computed() {
    let root = root();
    let table: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("docs/figures.json")).unwrap())
            .unwrap();
    let mut wrong = Vec::new();
    let mut checked = 0;
    for page in pages(&root) {
        let name = page.strip_prefix(&root).unwrap().display().to_string();
        for (key, quoted) in quoted_figures(&std::fs::read_to_string(&page).unwrap()) {
            checked += 1;
            match table[&key].as_f64() {
                None => wrong.push(format!("{name}: {key}: not in docs/figures.json")),
                Some(value) if !rounds_to(value, &quoted) => wrong.push(format!(
                    "{name}: {key} is quoted as {quoted}, validation/figures.py gives {value}"
                )),
                Some(_) => {}
            }
        }
    }
    assert!(
        checked >= 10,
        "{checked} quoted figures: the quote parser is broken"
    );
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn a_quote_is_read_at_its_precision() {
    let text = "pushed <!--fig:a.b-->3.2 mm, <!--fig:c-->0.115% and <!--fig:d-->-12";
    assert_eq!(
        quoted_figures(text),
        [("a.b", "3.2"), ("c", "0.115"), ("d", "-12")].map(|(k, v)| (k.to_string(), v.to_string()))
    );
    assert!(rounds_to(3.20528, "3.2") && rounds_to(3.25, "3.2") && !rounds_to(3.26, "3.2"));
    assert!(rounds_to(0.114524, "0.115") && !rounds_to(0.114524, "0.12"));
    assert!(!rounds_to(1.0, "") && rounds_to(-12.4, "-12"));
}

#[test]
fn the_link_parser_finds_links_and_skips_code() {
    let text = "See [a](docs/a.md#x) and ![b](b.png \"t\").\n`[c](not.md)`\n```\n[d](no.md)\n```\n";
    assert_eq!(link_targets(&prose(text)), ["docs/a.md#x", "b.png"]);
    assert_eq!(anchor(" Wing angles"), "wing-angles");
    assert_eq!(
        anchor("Conventions: frames, angles"),
        "conventions-frames-angles"
    );
}
