//! The repository stands on its own: every section reference to `docs/method.md` and
//! `docs/experiment.md` resolves to a heading of that page, and no file points at the
//! team's working copy of the documents outside the repository.
//!
//! **Files.** Every `*.rs`, `*.md`, `*.h`, `*.c`, `*.py` and `*.json` file below the
//! workspace root (`CARGO_MANIFEST_DIR`), skipping `target/`, `.git/`, every hidden
//! directory (`.ci/` among them) and symbolic links (`crates/lti/data` is one, to
//! `data/`).
//!
//! **Outside copies.** No file may contain the path fragment `shared` + `/docs` (built with
//! `concat!` here, so that this file does not contain it).
//!
//! **Sections.** A heading `## 5a. Title` of a page defines its section `5a`, and
//! `## 5. Title` defines `5`. Any heading's text also serves quoted titles (below).
//!
//! **References.** The text is cut into clauses: at `.`, `!` or `?` followed by white space
//! or the end of the line, at `;`, at blank or comment-only lines, and at lines that start
//! a list item (`- `, `* `, `+ `, `1. `), a table row (`|`) or, in Markdown, a heading.
//! Comment markers (`//!`, `///`, `//`, `#`, `*`, `>`) are not text, so a clause runs on
//! over the lines of one comment. Within a clause a mention of `method.md` (with or
//! without a path before it) makes each following `§N` or `§Na` a reference to
//! docs/method.md, until the clause ends or `experiment.md` is mentioned, which does the
//! same for docs/experiment.md. The forms found in the tree are all read:
//! - `method.md §5`, `method.md §5a`, `docs/method.md §2`;
//! - lists: `method.md §4, §5`, `method.md §4 (verification) and §6`, also across the
//!   lines of a comment;
//! - ranges: `method.md §3–§5` (also `§3–5` and `§3-§5`) means §3, §4 and §5;
//! - words, in ASCII-only generated text: `method.md section 3`, and `method.md s2`
//!   right after the mention;
//! - a quoted title right after the mention, `experiment.md ("Methods")`,
//!   `experiment.md, "Methods"` or `experiment.md "Metrics"`, must be part of one of that
//!   page's headings.
//!
//! `§N.M`, `§N-M` (a subsection of a book or standard) and `§"Title"` (the paper's named
//! sections) cite other works: they are not references, and they end the page's context
//! in their clause, as does a year (a four-digit number from 1900 to 2099) in a clause that
//! has no context yet.
//!
//! **Bare `§N`**, with no mention earlier in its clause: in docs/method.md and
//! docs/experiment.md it is a reference to that page itself. In any other file it is a
//! reference to docs/method.md when the file mentions `method.md` but not
//! `experiment.md`; when the file mentions both or neither the reference is ambiguous and
//! skipped.
//!
//! A failure lists every unresolved reference as `path:line: text`, followed by the
//! reference as read.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// The fragment no file may contain, built so that this file does not contain it.
const OUTSIDE_DOCS: &str = concat!("shared", "/docs");

/// Extensions of the files that are read.
const EXTENSIONS: [&str; 6] = ["rs", "md", "h", "c", "py", "json"];

/// One of the two pages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Doc {
    Method,
    Experiment,
}

impl Doc {
    fn file_name(self) -> &'static str {
        match self {
            Doc::Method => "method.md",
            Doc::Experiment => "experiment.md",
        }
    }

    fn path(self) -> &'static str {
        match self {
            Doc::Method => "docs/method.md",
            Doc::Experiment => "docs/experiment.md",
        }
    }
}

/// What a reference points at.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Target {
    /// A numbered section, `5` or `5a`.
    Section(String),
    /// A quoted heading title.
    Title(String),
}

/// One reference found in a file.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Ref {
    doc: Doc,
    target: Target,
    /// 1-based line number.
    line: usize,
}

impl Ref {
    fn describe(&self) -> String {
        match &self.target {
            Target::Section(s) => format!("{} §{s}", self.doc.file_name()),
            Target::Title(t) => format!("{} \"{t}\"", self.doc.file_name()),
        }
    }
}

/// Who a `§N` belongs to at a point of a clause.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Context {
    /// Nothing named yet in this clause.
    Open,
    /// A page was mentioned.
    Page(Doc),
    /// Another work is cited.
    External,
}

/// The sections and heading titles of a page.
#[derive(Debug, Default)]
struct Headings {
    sections: BTreeSet<String>,
    titles: Vec<String>,
}

impl Headings {
    fn parse(text: &str) -> Self {
        let mut h = Headings::default();
        for line in text.lines() {
            let Some(rest) = line.strip_prefix('#') else {
                continue;
            };
            let rest = rest.trim_start_matches('#');
            if !rest.starts_with(' ') {
                continue;
            }
            let title = rest.trim();
            h.titles.push(title.to_string());
            if line.starts_with("## ") && !line.starts_with("### ") {
                let c: Vec<char> = title.chars().collect();
                let mut i = 0;
                while i < c.len() && c[i].is_ascii_digit() {
                    i += 1;
                }
                if i == 0 {
                    continue;
                }
                let mut id: String = c[..i].iter().collect();
                if i < c.len() && c[i].is_ascii_lowercase() {
                    id.push(c[i]);
                    i += 1;
                }
                if i < c.len() && c[i] == '.' {
                    h.sections.insert(id);
                }
            }
        }
        h
    }

    fn resolves(&self, t: &Target) -> bool {
        match t {
            Target::Section(s) => self.sections.contains(s),
            Target::Title(q) => self.titles.iter().any(|h| h.contains(q.as_str())),
        }
    }
}

fn starts_with_at(c: &[char], i: usize, pat: &str) -> bool {
    let n = pat.chars().count();
    i + n <= c.len() && c[i..i + n].iter().copied().eq(pat.chars())
}

fn starts_with_at_ignore_case(c: &[char], i: usize, pat: &str) -> bool {
    let n = pat.chars().count();
    i + n <= c.len()
        && c[i..i + n]
            .iter()
            .zip(pat.chars())
            .all(|(a, b)| a.eq_ignore_ascii_case(&b))
}

fn is_word(ch: char) -> bool {
    ch.is_alphanumeric() || ch == '_'
}

/// Reads `digits [lowercase letter]` at `i`: the section id and the index after it.
fn section_id(c: &[char], i: usize) -> Option<(String, u32, bool, usize)> {
    let mut k = i;
    while k < c.len() && c[k].is_ascii_digit() {
        k += 1;
    }
    if k == i || k - i > 3 {
        return None;
    }
    let digits: String = c[i..k].iter().collect();
    let n: u32 = digits.parse().ok()?;
    let mut id = digits;
    let mut lettered = false;
    if k < c.len() && c[k].is_ascii_lowercase() && !(k + 1 < c.len() && is_word(c[k + 1])) {
        id.push(c[k]);
        lettered = true;
        k += 1;
    }
    Some((id, n, lettered, k))
}

/// The line after its comment marker, for the clause rules.
fn content(line: &str) -> &str {
    let mut s = line.trim_start();
    for marker in ["//!", "///", "//", "/*", "*/"] {
        if let Some(rest) = s.strip_prefix(marker) {
            s = rest;
            break;
        }
    }
    s.trim_start()
}

/// Whether a line starts a new clause (list item, table row, heading, numbered item).
fn starts_clause(rest: &str, markdown: bool, raw: &str) -> bool {
    if markdown && raw.trim_start().starts_with('#') {
        return true;
    }
    if rest.is_empty() || rest.starts_with(['#', '|', '>']) {
        return true;
    }
    if ["- ", "* ", "+ "].iter().any(|b| rest.starts_with(b)) {
        return true;
    }
    let digits = rest.chars().take_while(|c| c.is_ascii_digit()).count();
    digits > 0 && rest[digits..].starts_with(". ")
}

/// Every reference of one file's text. `bare` is the page a bare `§N` refers to in this
/// file (module docs), `None` when it is ambiguous.
fn extract(text: &str, bare: Option<Doc>, markdown: bool) -> Vec<Ref> {
    let mut refs = Vec::new();
    let mut ctx = Context::Open;
    for (ln, raw) in text.lines().enumerate() {
        let line = ln + 1;
        if starts_clause(content(raw), markdown, raw) {
            ctx = Context::Open;
        }
        let c: Vec<char> = raw.chars().collect();
        // The comment marker is not text (`//!` would end a sentence).
        let mut i = c.len() - content(raw).chars().count();
        while i < c.len() {
            let ch = c[i];
            let word_start = i == 0 || !is_word(c[i - 1]);
            // A mention of a page.
            let mention = [Doc::Method, Doc::Experiment]
                .into_iter()
                .find(|d| word_start && starts_with_at(&c, i, d.file_name()));
            if let Some(doc) = mention {
                ctx = Context::Page(doc);
                i += doc.file_name().chars().count();
                if i < c.len() && is_word(c[i]) {
                    continue;
                }
                let mut k = i;
                while k < c.len() && c[k] == ' ' {
                    k += 1;
                }
                // `method.md s2`.
                if k > i && k < c.len() && c[k] == 's' {
                    if let Some((id, _, _, end)) = section_id(&c, k + 1) {
                        if end == c.len() || !is_word(c[end]) {
                            refs.push(Ref {
                                doc,
                                target: Target::Section(id),
                                line,
                            });
                            i = end;
                            continue;
                        }
                    }
                }
                // `experiment.md ("Methods")`, `experiment.md "Metrics"`: a space or a
                // parenthesis before the quote (a quote right after the name ends a string).
                let spaced = k > i;
                if k < c.len() && (c[k] == '(' || c[k] == ',') {
                    k += 1;
                    while k < c.len() && c[k] == ' ' {
                        k += 1;
                    }
                }
                if k < c.len() && c[k] == '\\' {
                    k += 1;
                }
                if (spaced || k > i) && k < c.len() && c[k] == '"' {
                    let start = k + 1;
                    let mut e = start;
                    while e < c.len() && c[e] != '"' {
                        e += 1;
                    }
                    if e < c.len() {
                        let mut title: String = c[start..e].iter().collect();
                        if title.ends_with('\\') {
                            title.pop();
                        }
                        if !title.is_empty() {
                            refs.push(Ref {
                                doc,
                                target: Target::Title(title),
                                line,
                            });
                        }
                        i = e + 1;
                    }
                }
                continue;
            }
            match ch {
                '§' => {
                    i += 1;
                    if i < c.len() && c[i] == '"' {
                        ctx = Context::External;
                        continue;
                    }
                    let Some((id, n, lettered, mut k)) = section_id(&c, i) else {
                        continue;
                    };
                    // `§7.5`, `§7-6`: a subsection of another work.
                    if k + 1 < c.len() && (c[k] == '.' || c[k] == '-') && c[k + 1].is_ascii_digit()
                    {
                        ctx = Context::External;
                        while k < c.len() && (c[k].is_ascii_digit() || ".-–".contains(c[k])) {
                            k += 1;
                        }
                        i = k;
                        continue;
                    }
                    let mut ids = vec![id];
                    // A range `§3–§5`, `§3–5`, `§3-§5`.
                    let dash = k < c.len() && matches!(c[k], '–' | '—' | '-');
                    if dash {
                        let mut m = k + 1;
                        let with_sign = m < c.len() && c[m] == '§';
                        if with_sign {
                            m += 1;
                        }
                        if with_sign || c[k] != '-' {
                            if let Some((id2, n2, lettered2, end)) = section_id(&c, m) {
                                if !lettered && !lettered2 && n2 > n {
                                    ids.extend((n + 1..=n2).map(|x| x.to_string()));
                                } else {
                                    ids.push(id2);
                                }
                                k = end;
                            }
                        }
                    }
                    let doc = match ctx {
                        Context::Page(d) => Some(d),
                        Context::Open => bare,
                        Context::External => None,
                    };
                    if let Some(doc) = doc {
                        for id in ids {
                            refs.push(Ref {
                                doc,
                                target: Target::Section(id),
                                line,
                            });
                        }
                    }
                    i = k;
                    continue;
                }
                '.' | '!' | '?' if i + 1 == c.len() || c[i + 1].is_whitespace() => {
                    ctx = Context::Open;
                }
                ';' => ctx = Context::Open,
                's' | 'S' if word_start => {
                    if let Context::Page(doc) = ctx {
                        for w in ["sections ", "section "] {
                            if starts_with_at_ignore_case(&c, i, w) {
                                let at = i + w.len();
                                if let Some((id, _, _, end)) = section_id(&c, at) {
                                    if end == c.len() || !is_word(c[end]) {
                                        refs.push(Ref {
                                            doc,
                                            target: Target::Section(id),
                                            line,
                                        });
                                        i = end;
                                    }
                                }
                                break;
                            }
                        }
                    }
                }
                '1' | '2' if word_start && ctx == Context::Open => {
                    // A year cites another work.
                    let mut k = i;
                    while k < c.len() && c[k].is_ascii_digit() {
                        k += 1;
                    }
                    let year = k - i == 4
                        && (k == c.len() || !is_word(c[k]))
                        && c[i..k]
                            .iter()
                            .collect::<String>()
                            .parse()
                            .is_ok_and(|y: u32| (1900..2100).contains(&y));
                    if year {
                        ctx = Context::External;
                    }
                    i = k;
                    continue;
                }
                _ => {}
            }
            i += 1;
        }
    }
    refs
}

/// The page a bare `§N` refers to in the file at `rel` with this text (module docs).
fn bare_page(rel: &str, text: &str) -> Option<Doc> {
    if rel == Doc::Method.path() {
        return Some(Doc::Method);
    }
    if rel == Doc::Experiment.path() {
        return Some(Doc::Experiment);
    }
    let c: Vec<char> = text.chars().collect();
    let mentions = |d: Doc| {
        (0..c.len()).any(|i| (i == 0 || !is_word(c[i - 1])) && starts_with_at(&c, i, d.file_name()))
    };
    match (mentions(Doc::Method), mentions(Doc::Experiment)) {
        (true, false) => Some(Doc::Method),
        _ => None,
    }
}

/// Every file to read, relative to `root`, sorted.
fn files(root: &Path) -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let Ok(ft) = e.file_type() else { continue };
            let name = e.file_name();
            let name = name.to_string_lossy();
            let path = e.path();
            if ft.is_dir() {
                if name.starts_with('.') || name == "target" {
                    continue;
                }
                walk(&path, out);
            } else if ft.is_file() {
                let ext = path.extension().and_then(|x| x.to_str()).unwrap_or("");
                if EXTENSIONS.contains(&ext) {
                    out.push(path);
                }
            }
        }
    }
    let mut out = Vec::new();
    walk(root, &mut out);
    out.sort();
    out
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `(path relative to the root with '/', text)` of every file to read.
fn tree() -> Vec<(String, String)> {
    let root = root();
    files(root)
        .into_iter()
        .filter_map(|p| {
            let text = fs::read_to_string(&p).ok()?;
            let rel = p
                .strip_prefix(root)
                .ok()?
                .to_string_lossy()
                .replace('\\', "/");
            Some((rel, text))
        })
        .collect()
}

fn excerpt(text: &str, line: usize) -> String {
    let l = text.lines().nth(line - 1).unwrap_or("").trim();
    if l.chars().count() > 160 {
        format!("{}…", l.chars().take(160).collect::<String>())
    } else {
        l.to_string()
    }
}

#[test]
fn no_file_points_at_docs_outside_the_repository() {
    let mut hits = Vec::new();
    for (rel, text) in tree() {
        if rel.starts_with(".ci/") {
            continue;
        }
        for (i, l) in text.lines().enumerate() {
            if l.contains(OUTSIDE_DOCS) {
                hits.push(format!("{rel}:{}: {}", i + 1, l.trim()));
            }
        }
    }
    assert!(
        hits.is_empty(),
        "{} line(s) point at {OUTSIDE_DOCS} outside the repository; cite docs/method.md or \
         docs/experiment.md instead:\n{}",
        hits.len(),
        hits.join("\n")
    );
}

#[test]
fn every_section_reference_resolves() {
    let page = |d: Doc| {
        let p = root().join(d.path());
        let text = fs::read_to_string(&p)
            .unwrap_or_else(|e| panic!("{} must be in the repository: {e}", d.path()));
        Headings::parse(&text)
    };
    let (method, experiment) = (page(Doc::Method), page(Doc::Experiment));
    for (d, h) in [(Doc::Method, &method), (Doc::Experiment, &experiment)] {
        assert!(
            !h.sections.is_empty(),
            "{} has no numbered `## N.` heading",
            d.path()
        );
    }
    let mut unresolved = Vec::new();
    let mut checked = 0;
    for (rel, text) in tree() {
        let refs = extract(&text, bare_page(&rel, &text), rel.ends_with(".md"));
        for r in refs {
            checked += 1;
            let h = match r.doc {
                Doc::Method => &method,
                Doc::Experiment => &experiment,
            };
            if !h.resolves(&r.target) {
                unresolved.push(format!(
                    "{rel}:{}: {}    [{}]",
                    r.line,
                    excerpt(&text, r.line),
                    r.describe()
                ));
            }
        }
    }
    assert!(
        checked > 100,
        "only {checked} references found: is the parser broken?"
    );
    assert!(
        unresolved.is_empty(),
        "{} of {checked} section references do not resolve to a heading of docs/method.md or \
         docs/experiment.md:\n{}",
        unresolved.len(),
        unresolved.join("\n")
    );
}

/// Test input: `$` stands for the section sign and `{m}`, `{e}` for the page names, so
/// that this file's own text holds no reference to a missing section.
fn input(s: &str) -> String {
    s.replace('$', "§")
        .replace("{m}", Doc::Method.file_name())
        .replace("{e}", Doc::Experiment.file_name())
}

fn sections(refs: &[Ref]) -> Vec<(Doc, String, usize)> {
    refs.iter()
        .filter_map(|r| match &r.target {
            Target::Section(s) => Some((r.doc, s.clone(), r.line)),
            Target::Title(_) => None,
        })
        .collect()
}

fn ids(text: &str, bare: Option<Doc>) -> Vec<String> {
    sections(&extract(&input(text), bare, false))
        .into_iter()
        .map(|(d, s, _)| format!("{}{s}", if d == Doc::Method { "m" } else { "e" }))
        .collect()
}

#[test]
fn parser_reads_every_form_in_the_tree() {
    let none = None;
    assert_eq!(ids("see {m} $5.", none), ["m5"]);
    assert_eq!(ids("(docs/{m} $5a)", none), ["m5a"]);
    assert_eq!(ids("{m} $3–$5 of this project.", none), ["m3", "m4", "m5"]);
    assert_eq!(
        ids("{m} $3–5 and $3-$4", none),
        ["m3", "m4", "m5", "m3", "m4"]
    );
    assert_eq!(ids("{m} $4, $5", none), ["m4", "m5"]);
    assert_eq!(
        ids("{m} $4 (verification, severity) and $6).", none),
        ["m4", "m6"]
    );
    assert_eq!(ids("{m} section 3 with T = 1 s", none), ["m3"]);
    assert_eq!(ids("the LMI ({m} s2, absolute margin)", none), ["m2"]);
    assert_eq!(ids("{e} $2 and {m} $6", none), ["e2", "m6"]);
    // Across the lines of one comment, with the line of each reference.
    let refs = extract(
        &input("//! - {m} (this project): $4 (verification), $5 (adaptation, gamma\n//!   floor), $7 (defaults).\n"),
        None,
        false,
    );
    assert_eq!(
        sections(&refs),
        [
            (Doc::Method, "4".into(), 1),
            (Doc::Method, "5".into(), 1),
            (Doc::Method, "7".into(), 2)
        ]
    );
    // Quoted titles.
    let refs = extract(
        &input("one method (`{e}` \"Methods\"), {e} (\"Metrics\", PID)"),
        None,
        false,
    );
    let titles: Vec<_> = refs
        .iter()
        .filter_map(|r| match &r.target {
            Target::Title(t) => Some(t.as_str()),
            Target::Section(_) => None,
        })
        .collect();
    assert_eq!(titles, ["Metrics"]);
    let refs = extract(&input("(one method ({e} \"Methods\")"), None, false);
    assert_eq!(refs[0].target, Target::Title("Methods".into()));
}

#[test]
fn parser_skips_other_works_and_ends_clauses() {
    let m = Some(Doc::Method);
    // Other works: dotted or hyphenated subsections, the paper's named sections, a year.
    assert!(ids("Golub–Van Loan $8.5.3, Ogata $7-6", m).is_empty());
    assert!(ids("S2C paper, $\"CodeGen\" and $4", m).is_empty());
    assert!(ids(
        "Astrom, Hagglund, ISA, 2006, $3 (filtered derivative), $7",
        m
    )
    .is_empty());
    // A bare reference takes the file's page; ambiguous files give none.
    assert_eq!(ids("and $4 (certificate check)", m), ["m4"]);
    assert!(ids("and $4 (certificate check)", None).is_empty());
    // The page's context ends with its sentence, at `;` and at a new list item.
    assert_eq!(ids("{m} $4. Then RFC 6585 $4", None), ["m4"]);
    assert!(ids("{m} $4; Ogata $7", None).len() == 1);
    assert_eq!(ids("- {m} $4\n- Higham, $2", None), ["m4"]);
    // A decimal point is no sentence end.
    assert_eq!(
        ids("{m} $2 (p_min = 0.1, ε = 1e-7) and $4", None),
        ["m2", "m4"]
    );
}

#[test]
fn headings_define_sections() {
    let h = Headings::parse(
        "# T\n\n## 1. Plant\n## 5a. What\n## 5b. Native\n### 6. Not a section\n## References\n",
    );
    assert_eq!(
        h.sections.iter().map(String::as_str).collect::<Vec<_>>(),
        ["1", "5a", "5b"]
    );
    assert!(h.resolves(&Target::Title("Native".into())));
    assert!(!h.resolves(&Target::Section("5".into())));
}

#[test]
fn bare_references_follow_the_file() {
    assert_eq!(bare_page("docs/method.md", ""), Some(Doc::Method));
    assert_eq!(
        bare_page("docs/experiment.md", &input("{m}")),
        Some(Doc::Experiment)
    );
    assert_eq!(bare_page("src/a.rs", &input("{m} $4")), Some(Doc::Method));
    assert_eq!(bare_page("src/a.rs", &input("{m} and {e}")), None);
    assert_eq!(bare_page("src/a.rs", "nothing"), None);
}
