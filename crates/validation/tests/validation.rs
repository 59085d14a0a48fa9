//! The validation registry as tests: every check passes (or is skipped for absent data), and the
//! committed report `docs/validation.md` with its figures in `docs/validation/` is what
//! `crossvib report` writes today (`make report` regenerates it).

use crossvib_validation::{self as validation, report, CheckResult, Context, Verdict};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// All checks, run once for both tests of this file.
fn results() -> &'static (bool, Vec<CheckResult>) {
    static RUN: OnceLock<(bool, Vec<CheckResult>)> = OnceLock::new();
    RUN.get_or_init(|| {
        let ctx = Context::default();
        if !ctx.has_testbank() {
            eprintln!("SKIPPED: CONTACT's test bank is absent; the checks that need it are not run");
        }
        (ctx.has_testbank(), validation::run_all(&ctx, 2))
    })
}

/// The repository's docs/ (this crate is crates/validation/).
fn docs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs")
}

#[test]
fn every_check_passes() {
    let (_, all) = results();
    let mut failed = Vec::new();
    for r in all {
        eprintln!("{:28} {:10} {}", r.check.id, r.verdict.label(), r.outcome.value);
        if r.verdict == Verdict::Fail {
            failed.push(format!("{}: {}\n  {}", r.check.id, r.outcome.value, r.outcome.details.join("\n  ")));
        }
    }
    assert!(failed.is_empty(), "{} check(s) failed:\n{}", failed.len(), failed.join("\n"));
}

/// The first line where `a` and `b` differ, for the failure message.
fn first_difference(a: &str, b: &str) -> String {
    for (i, (x, y)) in a.lines().zip(b.lines()).enumerate() {
        if x != y {
            return format!("line {}:\n  committed: {x}\n  now:       {y}", i + 1);
        }
    }
    format!("the lengths differ ({} vs {} lines)", a.lines().count(), b.lines().count())
}

#[test]
fn committed_report_is_current() {
    let (with_data, all) = results();
    let now = report::build(all, "validation").expect("the report builds");
    let path = docs().join("validation.md");
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    let (a, b) = if *with_data {
        (committed.clone(), now.markdown.clone())
    } else {
        // Without the test bank only what does not depend on it can be compared.
        (report::without_data_parts(&committed), report::without_data_parts(&now.markdown))
    };
    assert!(a == b, "docs/validation.md is stale: run `make report` and commit it ({})", first_difference(&a, &b));
    let dir = docs().join("validation");
    let mut stale = Vec::new();
    for f in &now.figures {
        if f.needs_data && !with_data {
            continue;
        }
        if std::fs::read_to_string(dir.join(&f.name)).ok().as_deref() != Some(f.svg.as_str()) {
            stale.push(f.name.clone());
        }
    }
    if *with_data {
        for e in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            if name.ends_with(".svg") && !now.figures.iter().any(|f| f.name == name) {
                stale.push(format!("{name} (no longer drawn)"));
            }
        }
    }
    assert!(stale.is_empty(), "figures in docs/validation/ are stale: run `make report` and commit them: {}", stale.join(", "));
    // The app's "Model & validation" panel reads the manifest.
    let committed: Option<report::Manifest> =
        std::fs::read_to_string(dir.join(report::MANIFEST_NAME)).ok().and_then(|t| serde_json::from_str(&t).ok());
    let (a, b) = if *with_data {
        (committed, Some(now.manifest.clone()))
    } else {
        (committed.map(|m| m.without_data_parts()), Some(now.manifest.without_data_parts()))
    };
    assert!(a == b, "docs/validation/{} is stale: run `make report` and commit it", report::MANIFEST_NAME);
}

/// The app reads the manifest with its own struct (it does not link this crate): what it reads is
/// what the report wrote, field by field.
#[test]
fn the_apps_manifest_reader_reads_what_the_report_writes() {
    let (_, all) = results();
    let now = report::build(all, "validation").expect("the report builds");
    let read = crossvib::web::docs::Manifest::parse(&now.manifest.to_json()).expect("the app parses the manifest");
    assert_eq!(read.checks.len(), now.manifest.checks.len());
    for (a, w) in read.checks.iter().zip(&now.manifest.checks) {
        assert_eq!(
            (&a.id, &a.stage, &a.title, &a.reference, &a.value, &a.verdict, &a.figures, &a.figure_titles),
            (&w.id, &w.stage, &w.title, &w.reference, &w.value, &w.verdict, &w.figures, &w.figure_titles)
        );
    }
}
