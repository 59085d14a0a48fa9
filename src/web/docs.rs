//! The project's documents as pages of the site: docs/model.md and docs/validation.md, which Trunk
//! copies into the site beside the app (index.html's copy-file); the app fetches them when a page
//! or panel opens, so that their 300 KB are not part of the wasm download (issue 27). Rendered to HTML with pulldown-cmark
//! when the address asks for one (`?doc=model`, `?doc=validation`). Headings get ids (the part of
//! the heading before a colon, as a slug: `#stage-1`), links between the documents point to their
//! pages. Plain text handling, compiled natively so that it is tested with the rest.

use pulldown_cmark::{html, CowStr, Event, Options, Parser, Tag, TagEnd};

/// A document of the site: its id (`?doc=<id>`), the file it comes from (its address in the site,
/// relative to the page), and its title.
pub struct Doc {
    pub id: &'static str,
    pub file: &'static str,
    pub title: &'static str,
    /// The committed text, built in natively only (the tests read it); the app fetches `file`.
    #[cfg(not(target_arch = "wasm32"))]
    pub markdown: &'static str,
}

/// Every document of the site.
pub const DOCS: [Doc; 2] = [
    Doc {
        id: "model",
        file: "model.md",
        title: "The crossvib model",
        #[cfg(not(target_arch = "wasm32"))]
        markdown: include_str!("../../docs/model.md"),
    },
    Doc {
        id: "validation",
        file: "validation.md",
        title: "crossvib validation report",
        #[cfg(not(target_arch = "wasm32"))]
        markdown: include_str!("../../docs/validation.md"),
    },
];

/// The address of `docs/validation/index.json` in the site (index.html's copy-dir), the report's
/// checks as data (written by `crossvib report`; the validation crate's tests keep it current).
pub const MANIFEST_FILE: &str = "validation/index.json";

/// The part of the report's manifest that the "Model & validation" panel shows. The report writes
/// the file and the app only reads it, so the app does not link the validation crate; fields it
/// does not show are ignored.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct Manifest {
    pub checks: Vec<ManifestEntry>,
}

#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct ManifestEntry {
    pub id: String,
    /// Section heading of the stage.
    pub stage: String,
    pub title: String,
    pub reference: String,
    pub value: String,
    /// "pass", "FAIL", "not met (explained)" or "skipped: …".
    pub verdict: String,
    /// Figure file names in `docs/validation/`, with their titles in the same order.
    pub figures: Vec<String>,
    pub figure_titles: Vec<String>,
}

impl Manifest {
    /// The manifest as committed (`None` if it does not parse); natively only, for the tests.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn committed() -> Option<Manifest> {
        Self::parse(include_str!("../../docs/validation/index.json"))
    }

    pub fn parse(json: &str) -> Option<Manifest> {
        serde_json::from_str(json).ok()
    }
}

/// The document with this id.
pub fn find(id: &str) -> Option<&'static Doc> {
    DOCS.iter().find(|d| d.id == id)
}

/// The address of a document's page, optionally at a section (a heading id).
pub fn href(id: &str, section: Option<&str>) -> String {
    match section {
        Some(s) => format!("?doc={id}#{s}"),
        None => format!("?doc={id}"),
    }
}

/// The id of the document an address asks for (`?doc=model&…`), if any.
pub fn requested(search: &str) -> Option<&'static str> {
    search
        .trim_start_matches('?')
        .split('&')
        .find_map(|kv| kv.strip_prefix("doc="))
        .and_then(find)
        .map(|d| d.id)
}

/// The id of a heading: its text before the first colon, lower case, words joined by `-`.
pub fn heading_id(text: &str) -> String {
    let head = text.split(':').next().unwrap_or(text);
    let mut out = String::new();
    for word in head.split(|c: char| !c.is_alphanumeric()).filter(|w| !w.is_empty()) {
        if !out.is_empty() {
            out.push('-');
        }
        out.extend(word.chars().flat_map(char::to_lowercase));
    }
    out
}

/// A link to one of the documents, rewritten to its page (`model.md#x` → `?doc=model#x`).
fn rewrite_link(dest: &str) -> Option<String> {
    let (file, anchor) = dest.split_once('#').map_or((dest, None), |(f, a)| (f, Some(a)));
    let file = file.trim_start_matches("./").trim_start_matches("docs/");
    DOCS.iter().find(|d| d.file == file).map(|d| href(d.id, anchor))
}

/// The HTML of a Markdown document (tables, footnotes, strikethrough; raw HTML of our own
/// documents passes through).
pub fn render(markdown: &str) -> String {
    let options = Options::ENABLE_TABLES | Options::ENABLE_FOOTNOTES | Options::ENABLE_STRIKETHROUGH;
    let mut events: Vec<Event> = Parser::new_ext(markdown, options).collect();
    // Heading ids from their text; a heading id is only set where none is given.
    let mut used: Vec<String> = vec![];
    let mut i = 0;
    while i < events.len() {
        if let Event::Start(Tag::Heading { id: None, .. }) = &events[i] {
            let mut text = String::new();
            let mut j = i + 1;
            while j < events.len() && !matches!(events[j], Event::End(TagEnd::Heading(_))) {
                if let Event::Text(t) | Event::Code(t) = &events[j] {
                    text.push_str(t);
                }
                j += 1;
            }
            let mut id = heading_id(&text);
            if used.contains(&id) {
                id = heading_id(&text.replace(':', " "));
            }
            if !id.is_empty() && !used.contains(&id) {
                used.push(id.clone());
                if let Event::Start(Tag::Heading { id: slot, .. }) = &mut events[i] {
                    *slot = Some(CowStr::from(id));
                }
            }
        }
        if let Event::Start(Tag::Link { dest_url, .. }) = &mut events[i] {
            if let Some(new) = rewrite_link(dest_url) {
                *dest_url = CowStr::from(new);
            }
        }
        i += 1;
    }
    let mut out = String::new();
    html::push_html(&mut out, for_the_page(events).into_iter());
    out
}

/// The events as the page shows them: code spans that name the source left out (the words around
/// them tidied), formulas as MathML ([`super::math`]); code blocks as they are.
fn for_the_page(events: Vec<Event>) -> Vec<Event> {
    use super::math::{drop_source_names, file_names_only, is_source_name, text_with_math, GAP};
    // Adjacent text (the parser splits it at brackets and the like) as one, a left-out name as a gap.
    let mut merged: Vec<Event> = Vec::with_capacity(events.len());
    let mut in_block = false;
    for e in events {
        let e = match e {
            Event::Start(Tag::CodeBlock(_)) => {
                in_block = true;
                e
            }
            Event::End(TagEnd::CodeBlock) => {
                in_block = false;
                e
            }
            Event::Code(c) if is_source_name(&c) => Event::Text(CowStr::from(GAP.to_string())),
            Event::Text(t) if !in_block => Event::Text(t),
            // A line break within a paragraph is a space: a name left out at a line's start or end
            // is tidied with the words on the other line.
            Event::SoftBreak if !in_block => Event::Text(CowStr::from(" ")),
            e => {
                merged.push(e);
                continue;
            }
        };
        match (merged.last_mut(), &e) {
            (Some(Event::Text(prev)), Event::Text(t)) if !in_block => *prev = CowStr::from(format!("{prev}{t}")),
            _ => merged.push(e),
        }
    }
    let (mut in_block, mut skip_link_end) = (false, false);
    let mut out: Vec<Event> = Vec::with_capacity(merged.len());
    for e in merged {
        match e {
            Event::Start(Tag::CodeBlock(_)) => in_block = true,
            Event::End(TagEnd::CodeBlock) => in_block = false,
            _ => {}
        }
        match e {
            Event::Text(t) if !in_block => {
                let t = file_names_only(&if t.contains(GAP) { drop_source_names(&t) } else { t.into_string() });
                // A link whose text was only a left-out name goes too (links do not nest).
                if t.trim().is_empty() && matches!(out.last(), Some(Event::Start(Tag::Link { .. }))) {
                    out.pop();
                    skip_link_end = true;
                    if let Some(Event::Text(prev)) = out.last_mut() {
                        *prev = CowStr::from(prev.trim_end().to_string());
                    }
                    continue;
                }
                match text_with_math(&t) {
                    Some(html) => out.push(Event::InlineHtml(CowStr::from(html))),
                    None => out.push(Event::Text(CowStr::from(t))),
                }
            }
            Event::End(TagEnd::Link) if skip_link_end => skip_link_end = false,
            e => out.push(e),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_headings_and_links_render() {
        let html = render("# The model\n\n## Stage 1: time domain\n\nSee [the report](validation.md#parseval) and [x](https://e.org).\n\n| a | b |\n|---|---|\n| σ | 1 |\n");
        assert!(html.contains("<h2 id=\"stage-1\">Stage 1: time domain</h2>"), "{html}");
        assert!(html.contains("<h1 id=\"the-model\">"), "{html}");
        assert!(html.contains("href=\"?doc=validation#parseval\""), "{html}");
        assert!(html.contains("href=\"https://e.org\""), "{html}");
        assert!(html.contains("<table>") && html.contains("<td>σ</td>"), "{html}");
    }

    #[test]
    fn the_documents_render_with_their_sections() {
        let model = render(find("model").unwrap().markdown);
        for id in ["geometry", "stage-1", "stage-2", "stage-3", "validity-range"] {
            assert!(model.contains(&format!("id=\"{id}\"")), "model.md has no section {id}");
        }
        assert!(model.contains("<table>"));
        let report = render(find("validation").unwrap().markdown);
        assert!(report.contains("<table>") && report.contains("id=\"parseval\""));
        assert!(report.contains("href=\"?doc=model\""), "the report's link to model.md points to its page");
        assert!(!report.contains("href=\"model.md\""));
    }

    /// The page's text outside tags, code blocks and code spans (what a reader sees as prose).
    fn prose(html: &str) -> String {
        let mut out = String::new();
        let (mut rest, mut skip) = (html, 0usize);
        while let Some(i) = rest.find('<') {
            if skip == 0 {
                out.push_str(&rest[..i]);
            }
            let j = rest[i..].find('>').map_or(rest.len(), |j| i + j + 1);
            let tag = &rest[i..j];
            if tag.starts_with("<pre") || tag.starts_with("<code") {
                skip += 1;
            } else if tag.starts_with("</pre") || tag.starts_with("</code") {
                skip = skip.saturating_sub(1);
            }
            out.push(' ');
            rest = &rest[j..];
        }
        out.push_str(rest);
        out
    }

    /// The model and validation pages: formulas as MathML (none of the notation's braces left in
    /// the prose), no source paths or API names, and no empty parenthesis where one was left out.
    #[test]
    fn the_pages_show_formulas_as_math_and_no_source_names() {
        for id in ["model", "validation"] {
            let doc = find(id).unwrap().markdown;
            let html = render(doc);
            let text = prose(&html);
            for raw in ["^{", "_{", "src/", "::", "()", "( ,", "(,"] {
                let at: Vec<&str> = text.match_indices(raw).take(3).map(|(i, _)| &text[i.saturating_sub(60)..(i + 40).min(text.len())]).collect();
                assert!(at.is_empty(), "{id}: {raw:?} on the page: {at:#?}");
            }
            let formulas = html.matches("<math>").count();
            let notation = doc.matches("^{").count();
            assert!(formulas >= notation, "{id}: {formulas} formulas for {notation} ^{{…}} in the Markdown");
        }
        assert!(render("The map (`src/ground/map.rs`) and `a_b`.").contains("<p>The map and <code>a_b</code>.</p>"));
        assert!(render("See [`tests/arrows.rs`](../tests/arrows.rs).").contains("<p>See.</p>"));
    }

    /// The places where a page's prose reads as if a word were missing: punctuation after a space,
    /// a double space, an empty or dangling parenthesis, a function word with nothing after it, and
    /// a sentence whose first word was a left-out source name (its verb then starts the sentence).
    fn bare_sentences(markdown: &str) -> Vec<String> {
        let html = render(markdown);
        // Prose per block: formulas as one word, code spans as one word, code blocks left out.
        let mut text = String::new();
        let (mut rest, mut skip) = (html.as_str(), 0usize);
        while let Some(i) = rest.find('<') {
            if skip == 0 {
                text.push_str(&rest[..i]);
            }
            let j = rest[i..].find('>').map_or(rest.len(), |j| i + j + 1);
            let tag = &rest[i..j];
            let block = ["<p", "</p", "<li", "</li", "<td", "</td", "<th", "</th", "<h", "</h", "<br"].iter().any(|b| tag.starts_with(b) && !tag.starts_with("<hr"));
            if tag.starts_with("<pre") || tag.starts_with("<math") || tag.starts_with("<code") {
                if skip == 0 && !tag.starts_with("<pre") {
                    text.push('F');
                }
                skip += 1;
            } else if tag.starts_with("</pre") || tag.starts_with("</math") || tag.starts_with("</code") {
                skip = skip.saturating_sub(1);
            } else if block {
                text.push('\n');
            }
            rest = &rest[j..];
        }
        text.push_str(rest);
        let text = text.replace("&quot;", "\"").replace("&amp;", "&").replace("&lt;", "<").replace("&gt;", ">").replace("&#39;", "'");
        let mut out = vec![];
        let near = |line: &str, i: usize| -> String {
            let a = line.floor_char_boundary(i.saturating_sub(50));
            let b = line.ceil_char_boundary((i + 30).min(line.len()));
            format!("…{}…", &line[a..b])
        };
        const FUNCTION_WORDS: [&str; 16] = ["the", "a", "an", "its", "of", "in", "by", "with", "from", "to", "as", "than", "through", "and", "or", "is"];
        for line in text.lines().map(str::trim) {
            // Two spaces between words (a formula's alignment is not prose).
            let chars: Vec<char> = line.chars().collect();
            if let Some(k) = chars.windows(4).position(|w| w[0].is_alphabetic() && w[1] == ' ' && w[2] == ' ' && w[3].is_alphabetic()) {
                out.push(format!("\"  \": {}", near(line, line.char_indices().nth(k).map_or(0, |c| c.0))));
            }
            for bad in [" ,", " .", " ;", " :", " )", "()", "( ", "(,", "(;", ", or)", " or)", " and)", "→ ,", "→ )"] {
                if let Some(i) = line.find(bad) {
                    // "… ." and ". . ." are the documents' own; a space before a colon in "1 : 2" too.
                    if !(bad == " ." && line[..i].ends_with('…')) {
                        out.push(format!("{bad:?}: {}", near(line, i)));
                    }
                }
            }
            let words: Vec<&str> = line.split(' ').collect();
            for w in words.windows(2) {
                let next = w[1].trim_start_matches(['(', '"']);
                let bare_before_punct = FUNCTION_WORDS.contains(&w[0]) && (next.is_empty() || next.starts_with([',', '.', ';', ':', ')']) || (FUNCTION_WORDS[..4].contains(&w[0]) && next.starts_with('—')));
                let doubled = FUNCTION_WORDS[..4].contains(&w[0]) && FUNCTION_WORDS[..4].contains(&w[1]);
                if bare_before_punct || doubled {
                    out.push(format!("{:?} before {:?}: {}", w[0], w[1], near(line, line.find(&format!("{} {}", w[0], w[1])).unwrap_or(0))));
                }
            }
        }
        // In the Markdown: a source name that is a noun of its sentence (after an article or a verb
        // that needs an object, outside parentheses) or begins one (its paragraph, or after ". ").
        const NOUN_BEFORE: [&str; 12] = ["the", "a", "an", "its", "their", "calls", "replaces", "uses", "through", "than", "as", "via"];
        for para in markdown.split("\n\n") {
            let flat = para.replace('\n', " ");
            for (k, span) in flat.split('`').enumerate() {
                if k % 2 == 0 || !super::super::math::is_source_name(span) {
                    continue;
                }
                let before: String = flat.split('`').take(k).enumerate().filter(|(i, _)| i % 2 == 0).map(|(_, t)| t).collect();
                let open = before.matches('(').count() > before.matches(')').count();
                let word = before.trim_end().rsplit(' ').next().unwrap_or("");
                if !open && before.ends_with(' ') && NOUN_BEFORE.contains(&word) {
                    out.push(format!("a left-out name is a noun of its sentence: …{} `{span}`", &before[before.floor_char_boundary(before.len().saturating_sub(50))..].trim_end()));
                }
            }
        }
        // In the Markdown: a source name that begins a sentence (its paragraph, or after ". ").
        for para in markdown.split("\n\n") {
            let flat = para.replace('\n', " ");
            let mut at = 0;
            while let Some(i) = flat[at..].find('`').map(|i| at + i) {
                let Some(j) = flat[i + 1..].find('`').map(|j| i + 1 + j) else { break };
                let before = flat[..i].trim_end_matches(['*', ' ']);
                let starts = before.is_empty() || before.ends_with(['.', ':', '!', '?']) || before.ends_with(". (") || before.ends_with("* ") || before.ends_with("- ");
                if starts && super::super::math::is_source_name(&flat[i + 1..j]) && !flat[j + 1..].trim_start().starts_with(['(', ')', ',', ';', '.', ':']) {
                    out.push(format!("a sentence starts with a left-out name: {}", &flat[i..flat.ceil_char_boundary((j + 40).min(flat.len()))]));
                }
                at = j + 1;
            }
        }
        out
    }

    /// Both pages read as sentences once source names are left out (issue 28).
    #[test]
    fn the_pages_read_as_sentences_once_source_names_are_left_out() {
        // The checker finds what it is for.
        for md in [
            "The study runs (`a::b` → `c::d`, or `e::f`) as the CLI.",
            "The panel uses the `x::y` of the study.",
            "Two things. `assessment::map` sends each point.",
            "A and  B.",
            "It replaces `a::b` of a number.",
        ] {
            assert!(!bare_sentences(md).is_empty(), "{md}: {:?}", render(md));
        }
        assert_eq!(bare_sentences("The map (`src/ground/map.rs`) and the run, as in (`a::b`).\n\nIt runs (the code is `a::b`)."), Vec::<String>::new());
        for id in ["model", "validation"] {
            let found = bare_sentences(find(id).unwrap().markdown);
            assert!(found.is_empty(), "{id}.md reads badly in {} places:\n{}", found.len(), found.join("\n"));
        }
    }

    #[test]
    fn the_committed_manifest_reads_and_matches_the_report() {
        let m = Manifest::committed().expect("docs/validation/index.json parses as the panel reads it");
        assert!(!m.checks.is_empty());
        let report = find("validation").unwrap().markdown;
        for c in &m.checks {
            assert_eq!(c.figures.len(), c.figure_titles.len(), "{}", c.id);
            assert!(report.contains(&format!("](#{})", c.id)), "{} is in the manifest but not in validation.md", c.id);
        }
    }

    #[test]
    fn the_site_serves_every_file_the_app_fetches() {
        // The app fetches the documents and the manifest at these addresses; index.html must have
        // Trunk copy them into the site, at the same relative paths.
        let index = include_str!("../../index.html");
        for d in &DOCS {
            let link = format!("<link data-trunk rel=\"copy-file\" href=\"docs/{}\" />", d.file);
            assert!(index.contains(&link), "index.html does not copy {} into the site", d.file);
        }
        let (dir, file) = MANIFEST_FILE.split_once('/').unwrap();
        assert!(index.contains(&format!("<link data-trunk rel=\"copy-dir\" href=\"docs/{dir}\" />")), "{dir}/ is not copied");
        assert!(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs").join(dir).join(file).is_file());
    }

    #[test]
    fn addresses_name_a_document() {
        assert_eq!(requested("?doc=model"), Some("model"));
        assert_eq!(requested("?x=1&doc=validation"), Some("validation"));
        assert_eq!(requested("?doc=nope"), None);
        assert_eq!(requested(""), None);
        assert_eq!(heading_id("Known approximations, in one list"), "known-approximations-in-one-list");
    }
}

