//! The documents' formulas as MathML, and their source names left out, for the site's pages
//! ([`super::docs::render`]). The Markdown writes formulas in a TeX-like plain notation:
//! superscripts `e^{−iβx}`, `r^−1/2`, subscripts `C_H`, `τ_k`, `∫_{t0−τ}^{t0}`. On a page they
//! become `<msup>`, `<msub>` and `<msubsup>` (MathML Core, which Chromium and Firefox render
//! natively); everything else stays text. Code spans naming the source (`src/…`, `crate::…`, a
//! Rust path) are for the repository's readers: the pages leave them out, with the words around
//! them tidied ([`drop_source_names`]).

/// A paragraph's text with its formulas as inline MathML (the rest HTML-escaped), or `None` when
/// it has no formula.
pub fn text_with_math(text: &str) -> Option<String> {
    let mut out = String::new();
    let mut any = false;
    for (piece, is_space) in words(text) {
        if is_space {
            out.push_str(&escape(piece));
            continue;
        }
        match formula(piece) {
            Some((lead, math, trail)) => {
                any = true;
                out.push_str(&escape(lead));
                out.push_str("<math>");
                out.push_str(&math);
                out.push_str("</math>");
                out.push_str(&escape(trail));
            }
            None => out.push_str(&escape(piece)),
        }
    }
    any.then_some(out)
}

/// The text split into words and the whitespace between them; a brace group (`e^{−iω(x + a)/c}`)
/// keeps its spaces.
fn words(text: &str) -> Vec<(&str, bool)> {
    let mut out = vec![];
    let (mut start, mut depth, mut space) = (0, 0i32, None::<bool>);
    for (i, c) in text.char_indices() {
        let is_space = c.is_whitespace() && depth == 0;
        match c {
            '{' => depth += 1,
            '}' => depth = (depth - 1).max(0),
            _ => {}
        }
        if space.is_some_and(|s| s != is_space) {
            out.push((&text[start..i], space.unwrap_or(false)));
            start = i;
        }
        space = Some(is_space);
    }
    if start < text.len() {
        out.push((&text[start..], space.unwrap_or(false)));
    }
    out
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// A letter or digit of a formula's names (Latin, Greek, digits, primes, sub/superscript digits).
fn name_char(c: char) -> bool {
    c.is_alphanumeric() || c == '′'
}

/// A word with a formula: (text before, the MathML of the formula, text after), `None` when the
/// word has none or looks like an identifier (`passages_night`, `MAX_SAMPLES`).
fn formula(word: &str) -> Option<(&str, String, &str)> {
    let chars: Vec<(usize, char)> = word.char_indices().collect();
    let first = chars.iter().position(|&(_, c)| c == '^' || c == '_')?;
    // The formula starts at its first name before the first script (or a closing bracket's group).
    let mut start = first;
    while start > 0 && name_char(chars[start - 1].1) {
        start -= 1;
    }
    if start == first {
        // `…]^{−1}`, `(…)^2`, `∫_{a}^{b}`: the bracket or the integral sign is the base.
        if first > 0 && matches!(chars[first - 1].1, ')' | ']' | '∫') {
            start = first - 1;
        } else {
            return None;
        }
    }
    let at = |k: usize| chars.get(k).map_or(word.len(), |&(i, _)| i);
    let (math, end) = scripted(word, &chars, start, first)?;
    // The formula runs on to the word's end when only names and operators follow it.
    let rest = &word[at(end)..];
    let (tail_math, trail) = match rest.find(|c: char| matches!(c, ',' | ';' | ':' | '.' | ')' | '(')) {
        _ if rest.is_empty() => (String::new(), rest),
        Some(0) => (String::new(), rest),
        _ if rest.contains(['^', '_']) => match formula(rest) {
            Some((lead, m, t)) => (format!("{}{m}", tokens(lead)), t),
            None => (String::new(), rest),
        },
        _ => (String::new(), rest),
    };
    Some((&word[..at(start)], format!("{math}{tail_math}"), trail))
}

/// The scripted name at `chars[start..]` whose first script operator is at `op`: its MathML and
/// the index after it; `None` for an identifier-like word.
fn scripted(word: &str, chars: &[(usize, char)], start: usize, op: usize) -> Option<(String, usize)> {
    let at = |k: usize| chars.get(k).map_or(word.len(), |&(i, _)| i);
    let base = &word[at(start)..at(op)];
    let (mut sub, mut sup, mut k) = (None::<String>, None::<String>, op);
    while let Some(&(_, c)) = chars.get(k) {
        let slot = match c {
            '_' if sub.is_none() && sup.is_none() => &mut sub,
            '^' if sup.is_none() => &mut sup,
            _ => break,
        };
        let (content, next) = script(word, chars, k + 1, c == '^')?;
        *slot = Some(content);
        k = next;
    }
    // A subscripted word (`passages_night`, `MAX_SAMPLES`) is an identifier, not a formula.
    let long = |s: &Option<String>, n: usize| s.as_ref().is_some_and(|s| s.chars().count() > n);
    if sup.is_none() && (base.chars().count() > 3 || long(&sub, 4)) || matches!(chars.get(k), Some(&(_, '_'))) {
        return None;
    }
    let base = tokens(base);
    let inner = |s: &str| if s.contains(['^', '_']) { text_math(s) } else { tokens(s) };
    let row = |s: &str| format!("<mrow>{}</mrow>", inner(s));
    let m = match (&sub, &sup) {
        (Some(b), Some(p)) => format!("<msubsup><mrow>{base}</mrow>{}{}</msubsup>", row(b), row(p)),
        (Some(b), None) => format!("<msub><mrow>{base}</mrow>{}</msub>", row(b)),
        (None, Some(p)) => format!("<msup><mrow>{base}</mrow>{}</msup>", row(p)),
        (None, None) => return None,
    };
    Some((m, k))
}

/// A script after `^` or `_` at `chars[k..]`: a brace group, or (unbraced) a name, after `^` with
/// a sign and a fraction (`r^−1/2`). Its text and the index after it.
fn script(word: &str, chars: &[(usize, char)], k: usize, sup: bool) -> Option<(String, usize)> {
    let at = |k: usize| chars.get(k).map_or(word.len(), |&(i, _)| i);
    if chars.get(k)?.1 == '{' {
        let mut depth = 0;
        for (j, &(_, c)) in chars.iter().enumerate().skip(k) {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        return Some((word[at(k + 1)..at(j)].to_string(), j + 1));
                    }
                }
                _ => {}
            }
        }
        return None;
    }
    let mut j = k;
    if sup && matches!(chars.get(j), Some(&(_, '−' | '-' | '+'))) {
        j += 1;
    }
    while let Some(&(_, c)) = chars.get(j) {
        if name_char(c) || (sup && c == '/' && chars.get(j + 1).is_some_and(|n| n.1.is_ascii_digit())) {
            j += 1;
        } else {
            break;
        }
    }
    (j > k && (j > k + 1 || !matches!(chars[k].1, '−' | '-' | '+'))).then(|| (word[at(k)..at(j)].to_string(), j))
}

/// The MathML of a group's text that has scripts of its own (`t0−τ` has none; `e^{iγd}e^{±iγb}`).
fn text_math(s: &str) -> String {
    let mut out = String::new();
    for (piece, space) in words(s) {
        if space {
            continue;
        }
        match formula(piece) {
            Some((lead, m, trail)) => out.push_str(&format!("{}{m}{}", tokens(lead), tokens(trail))),
            None => out.push_str(&tokens(piece)),
        }
    }
    out
}

/// Plain formula text as MathML tokens: letters `<mi>`, numbers `<mn>`, the rest `<mo>`.
fn tokens(s: &str) -> String {
    let mut out = String::new();
    let mut number = String::new();
    let flush = |number: &mut String, out: &mut String| {
        if !number.is_empty() {
            out.push_str(&format!("<mn>{}</mn>", escape(number)));
            number.clear();
        }
    };
    for c in s.chars() {
        if c.is_ascii_digit() || (c == '.' && !number.is_empty()) {
            number.push(c);
            continue;
        }
        flush(&mut number, &mut out);
        if c.is_whitespace() {
            continue;
        }
        let e = escape(&c.to_string());
        if c.is_alphabetic() || c == '′' {
            out.push_str(&format!("<mi>{e}</mi>"));
        } else {
            out.push_str(&format!("<mo>{e}</mo>"));
        }
    }
    flush(&mut number, &mut out);
    out
}

/// A code span that names the source: a file under `src/`, `crates/`, `tests/`, `benches/`, a `.rs`
/// or `.py` file, or a Rust path (`chain::run`, `crate::…`).
pub fn is_source_name(code: &str) -> bool {
    let c = code.trim();
    ["src/", "crates/", "tests/", "benches/"].iter().any(|p| c.starts_with(p)) || c.ends_with(".rs") || c.ends_with(".py") || c.contains("::")
}

/// The text with a repository path written out in prose (`crates/validation/src/x.json`, the
/// report's provenance notes) reduced to its file name, a Rust path to its last name.
pub fn file_names_only(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for (word, _) in words(text) {
        let bare = word.trim_start_matches(['(', '[']);
        let lead = &word[..word.len() - bare.len()];
        if ["src/", "crates/", "tests/", "benches/"].iter().any(|p| bare.starts_with(p)) {
            out.push_str(lead);
            out.push_str(bare.rsplit('/').next().unwrap_or(bare));
        } else if bare.contains("::") {
            // A Rust path: its last name (`study::sampling::Rng`: Rng), a function's module
            // (`assessment::criteria::limits()`: criteria).
            let mut names = bare.rsplit("::");
            let last = names.next().unwrap_or(bare);
            out.push_str(lead);
            match (last.find("()"), names.next()) {
                (Some(i), Some(module)) => {
                    out.push_str(module);
                    out.push_str(&last[i + 2..]);
                }
                _ => out.push_str(last),
            }
        } else {
            out.push_str(word);
        }
    }
    out
}

/// The marker a left-out code span leaves in a paragraph's text until [`drop_source_names`] tidies it.
pub const GAP: char = '\u{E000}';

/// A paragraph's text with its left-out names ([`GAP`]) removed and the words around them tidied:
/// a list of names is one gap, an empty parenthesis goes, a separator or a preposition left before
/// or after a gap goes with it.
pub fn drop_source_names(text: &str) -> String {
    let g = GAP;
    let mut s = text.to_string();
    // A preposition left before a gap goes with it (before the separators are tidied).
    let mut rules: Vec<(String, &str)> = vec![];
    for p in ["in", "of", "by", "from", "see", "with", "at", "is"] {
        rules.push((format!(" {p} {g}"), ""));
        rules.push((format!("({p} {g}"), "("));
    }
    rules.extend([
        (format!("{g}, {g}"), "\u{E000}"),
        (format!("{g}, and {g}"), "\u{E000}"),
        (format!("{g} and {g}"), "\u{E000}"),
        (format!("{g} or {g}"), "\u{E000}"),
        (format!("{g}/{g}"), "\u{E000}"),
        (format!("{g}; {g}"), "\u{E000}"),
        (format!("{g} + {g}"), "\u{E000}"),
        (format!(" ({g})"), ""),
        (format!("({g})"), ""),
        (format!("({g}, "), "("),
        (format!("({g}; "), "("),
        (format!("({g}: "), "("),
        (format!(", {g})"), ")"),
        (format!("; {g})"), ")"),
        (format!("({g} "), "("),
        (format!(", {g},"), ","),
        (format!(", {g}"), ""),
        (format!("{g}, "), ""),
    ]);

    loop {
        let before = s.clone();
        for (from, to) in &rules {
            s = s.replace(from.as_str(), to);
        }
        if s == before {
            break;
        }
    }
    s = s.replace(g, "");
    loop {
        let before = s.clone();
        for (from, to) in [("()", ""), ("  ", " "), (" ,", ","), (" .", "."), (" ;", ";"), (" :", ":"), (" )", ")"), ("( ", "("), ("(; ", "("), ("(, ", "(")] {
            s = s.replace(from, to);
        }
        if s == before {
            break;
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The notation's cases against MathML written out by hand.
    #[test]
    fn scripts_become_mathml() {
        let m = |t: &str| text_with_math(t).unwrap_or_else(|| panic!("no formula in {t}"));
        assert_eq!(m("e^{−iβx}"), "<math><msup><mrow><mi>e</mi></mrow><mrow><mo>−</mo><mi>i</mi><mi>β</mi><mi>x</mi></mrow></msup></math>");
        assert_eq!(m("k_H = (3/2) C_H^{2/3}"), "<math><msub><mrow><mi>k</mi></mrow><mrow><mi>H</mi></mrow></msub></math> = (3/2) <math><msubsup><mrow><mi>C</mi></mrow><mrow><mi>H</mi></mrow><mrow><mn>2</mn><mo>/</mo><mn>3</mn></mrow></msubsup></math>");
        assert_eq!(m("A r^−1/2,"), "A <math><msup><mrow><mi>r</mi></mrow><mrow><mo>−</mo><mn>1</mn><mo>/</mo><mn>2</mn></mrow></msup></math>,");
        // A bracket as the base; a space inside the braces stays in the formula; trailing punctuation is text.
        assert_eq!(m("R_C]^{−1} u0"), "<math><msub><mrow><mi>R</mi></mrow><mrow><mi>C</mi></mrow></msub><msup><mrow><mo>]</mo></mrow><mrow><mo>−</mo><mn>1</mn></mrow></msup></math> u0");
        assert_eq!(m("(≈ e^{−ωd/c});"), "(≈ <math><msup><mrow><mi>e</mi></mrow><mrow><mo>−</mo><mi>ω</mi><mi>d</mi><mo>/</mo><mi>c</mi></mrow></msup></math>);");
        assert!(m("Σ_j e^{−iω(x_r + a_j)/c} / c").contains("<msup><mrow><mi>e</mi></mrow><mrow><mo>−</mo><mi>i</mi><mi>ω</mi><mo>(</mo><msub><mrow><mi>x</mi></mrow><mrow><mi>r</mi></mrow></msub><mo>+</mo><msub>"));
        assert!(m("KB_Fmax").contains("<msub><mrow><mi>K</mi><mi>B</mi></mrow><mrow><mi>F</mi><mi>m</mi><mi>a</mi><mi>x</mi></mrow></msub>"));
        assert_eq!(m("√((1/τ)∫_{t0−τ}^{t0}"), "√((1/τ)<math><msubsup><mrow><mo>∫</mo></mrow><mrow><mi>t</mi><mn>0</mn><mo>−</mo><mi>τ</mi></mrow><mrow><mi>t</mi><mn>0</mn></mrow></msubsup></math>");
        // Identifiers and plain text are not formulas; text is escaped once.
        for t in ["passages_night", "MAX_SAMPLES", "a_b_c", "no formula < here", "_x", "x^"] {
            assert_eq!(text_with_math(t), None, "{t}");
        }
        assert_eq!(m("a < x_r & b"), "a &lt; <math><msub><mrow><mi>x</mi></mrow><mrow><mi>r</mi></mrow></msub></math> &amp; b");
    }

    #[test]
    fn source_names_are_left_out_with_the_words_around_them() {
        assert_eq!(file_names_only("inputs in crates/validation/src/a.json, from (src/b.json)."), "inputs in a.json, from (b.json).");
        assert_eq!(file_names_only("one generator, study::sampling::Rng) and"), "one generator, Rng) and");
        assert_eq!(file_names_only("every limit of assessment::criteria::limits() against"), "every limit of criteria against");
        assert_eq!(file_names_only("(x::f()),"), "(x),");
        assert!(is_source_name("src/web/estimate.rs") && is_source_name("assessment::map") && is_source_name("tests/arrows.rs") && is_source_name("x.py"));
        assert!(!is_source_name("fta_lv_max_vdb") && !is_source_name("map.metric") && !is_source_name("crossvib map"));
        let g = GAP;
        let cases = [
            (format!("The curves ({g}, added to the distance by {g}, Results x)."), "The curves (added to the distance, Results x)."),
            (format!("Bounds live in {g}."), "Bounds live."),
            (format!("The map ({g}) and the run."), "The map and the run."),
            (format!("Checks ({g}, {g} and {g}) pass."), "Checks pass."),
            (format!("see the code (in {g})."), "see the code."),
        ];
        for (text, want) in cases {
            assert_eq!(drop_source_names(&text), want, "{text}");
        }
    }
}
