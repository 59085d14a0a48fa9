//! The chain's arrows point one way (DESIGN.md, issue 26 item 6): no module of the library imports
//! one further up the chain. Scans the library's non-test code for `crate::<module>` paths.
//!
//! Order, bottom to top: scenario → geometry → dynamics → roughness → ground → assessment → results
//! (the record of every stage's output) → chain (runs the stages) → study (runs chains). The neutral
//! helpers (signal, interp, linalg, receptance, roots, format, error, parallel) import no stage. Above them all,
//! plots and web draw what the chain returns; no stage or helper imports them (their own imports are
//! not checked here). Validation is a crate of its own (crates/validation), which the library cannot
//! import at all.

use std::path::Path;

/// The chain's modules, bottom to top.
const CHAIN: [&str; 10] = ["scenario", "geometry", "dynamics", "roughness", "ground", "building", "assessment", "results", "chain", "study"];
/// Importable by every module; import no chain module.
const NEUTRAL: [&str; 8] = ["signal", "interp", "linalg", "receptance", "roots", "format", "error", "parallel"];
/// Presentation and checks: above the chain.
const ABOVE: [&str; 2] = ["plots", "web"];

/// Where `module` sits: neutral modules at −1, the chain's from 0 up, the presentation above it.
fn rank(module: &str) -> Option<i32> {
    if NEUTRAL.contains(&module) {
        Some(-1)
    } else if let Some(i) = CHAIN.iter().position(|m| *m == module) {
        Some(i as i32)
    } else {
        ABOVE.contains(&module).then_some(CHAIN.len() as i32)
    }
}

/// The code of a Rust file without comments and without the items marked `#[cfg(test)]` (a test
/// may run the whole chain).
fn non_test_code(src: &str) -> String {
    let mut out = String::new();
    let mut lines = src.lines().map(|l| match l.find("//") {
        // A `//` inside a string literal ("http://…") is rare in these paths; strings are not parsed.
        Some(i) => &l[..i],
        None => l,
    });
    while let Some(line) = lines.next() {
        if line.trim() != "#[cfg(test)]" {
            out.push_str(line);
            out.push('\n');
            continue;
        }
        // Skip the next item: to its `;` when it has no body, else to the brace that closes it.
        let mut depth = 0i32;
        let mut opened = false;
        for l in lines.by_ref() {
            for c in l.chars() {
                match c {
                    '{' => (depth, opened) = (depth + 1, true),
                    '}' => depth -= 1,
                    _ => {}
                }
            }
            if (opened && depth <= 0) || (!opened && l.trim_end().ends_with(';')) {
                break;
            }
        }
    }
    out
}

/// The modules a piece of code names as `crate::<module>` (also inside `use crate::{a, b::c}`).
fn imported_modules(code: &str) -> Vec<String> {
    let ident = |s: &str| s.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect::<String>();
    let mut out = Vec::new();
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // The group's top-level names: at depth 0, after `{` or `,`.
            let (mut depth, mut start) = (0, true);
            for (j, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => start = true,
                    c if start && !c.is_whitespace() => {
                        out.push(ident(&group[j..]));
                        start = false;
                    }
                    _ => {}
                }
            }
        } else {
            out.push(ident(rest));
        }
    }
    out
}

/// The upward imports of `module`'s code: (imported module, why it is refused).
fn upward(module: &str, code: &str) -> Vec<String> {
    let Some(own) = rank(module) else { return vec![] };
    if own >= CHAIN.len() as i32 {
        return vec![];
    }
    imported_modules(&non_test_code(code))
        .into_iter()
        .filter(|m| *m != module)
        .filter(|m| match rank(m) {
            Some(r) if own == -1 => r != -1,
            Some(r) => r > own,
            None => false,
        })
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().map(Result::unwrap) {
        let p = entry.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn no_module_imports_one_further_up_the_chain() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut wrong = Vec::new();
    let mut checked = 0;
    for f in &files {
        let rel = f.strip_prefix(&src).unwrap();
        let module = rel.iter().next().unwrap().to_string_lossy().trim_end_matches(".rs").to_string();
        let stem = f.file_stem().unwrap().to_string_lossy();
        // Test modules in their own files (`#[cfg(test)] mod tests;`).
        if stem == "tests" || stem.ends_with("_tests") || rank(&module).is_none_or(|r| r >= CHAIN.len() as i32) {
            continue;
        }
        checked += 1;
        for m in upward(&module, &std::fs::read_to_string(f).unwrap()) {
            wrong.push(format!("{}: crate::{m}", rel.display()));
        }
    }
    assert!(checked > 50, "only {checked} files checked");
    assert!(wrong.is_empty(), "imports up the chain:\n{}", wrong.join("\n"));
}

/// The scan finds an upward import in code, and none in comments or test items.
#[test]
fn the_scan_finds_upward_imports_and_skips_tests_and_comments() {
    let code = "use crate::assessment::fta_general::FtaCurve;\nfn f() { crate::signal::energy_sum_db(&[]); }";
    assert_eq!(upward("ground", code), ["assessment"]);
    assert_eq!(upward("ground", "use crate::{error::ChainError, study::sweep, scenario::{Scenario, X}};"), ["study"]);
    assert_eq!(upward("signal", "use crate::ground::TimeHistory;"), ["ground"]);
    assert_eq!(upward("dynamics", "pub fn g() -> crate::plots::Figure { todo!() }"), ["plots"]);
    assert!(upward("assessment", "use crate::ground::TimeHistory; use crate::signal::fft;").is_empty());
    let tests = "/// See [`crate::chain::Chain`].\nfn a() {} // crate::study\n#[cfg(test)]\nmod tests {\n    use crate::chain::Chain;\n    fn b() { if true { crate::validation::expect_pass(\"x\"); } }\n}\n#[cfg(test)]\nuse crate::chain::Chain;\nfn c() { crate::web::x(); }";
    assert_eq!(upward("ground", tests), ["web"]);
}
