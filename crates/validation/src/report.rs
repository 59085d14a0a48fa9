//! The validation report: markdown with a table of every check and a section per stage, and the
//! checks' figures as SVG (drawn by [`crate::plots`]). Deterministic: no timings, no dates, numbers
//! with a few significant digits, so that a test can tell when the committed report is stale.
//!
//! Everything that depends on CONTACT's test bank is marked ([`DATA_MARK`] at the end of a line, or
//! a block between [`DATA_BEGIN`] and [`DATA_END`]), so the staleness test can compare the rest on a
//! machine without the data ([`without_data_parts`]).

use super::{CheckResult, Needs, Stage, Verdict};
use crate::plots::{figure_to_svg, Curve, Figure, PlotStyle};
use serde::{Deserialize, Serialize};

/// Ends a line that depends on the test bank.
pub const DATA_MARK: &str = "<!-- needs: contact-testbank -->";
/// Opens a block that depends on the test bank.
pub const DATA_BEGIN: &str = "<!-- begin needs: contact-testbank -->";
/// Closes it.
pub const DATA_END: &str = "<!-- end needs: contact-testbank -->";

/// Size of the report's figures [px].
pub const FIGURE_SIZE: (u32, u32) = (760, 430);

/// One SVG file of the report.
pub struct FigureFile {
    /// File name inside the figure directory, e.g. `p2-resonance.svg`.
    pub name: String,
    pub svg: String,
    /// Whether it depends on the test bank.
    pub needs_data: bool,
}

pub struct Report {
    pub markdown: String,
    pub figures: Vec<FigureFile>,
    /// The checks as data (`index.json` next to the figures), for the app's "Model & validation" panel.
    pub manifest: Manifest,
}

/// Name of the manifest file in the figure directory.
pub const MANIFEST_NAME: &str = "index.json";

/// The report's checks as data: what the app shows without running them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub checks: Vec<ManifestEntry>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManifestEntry {
    pub id: String,
    /// Section heading of the stage.
    pub stage: String,
    pub title: String,
    pub reference: String,
    pub tolerance: String,
    pub value: String,
    /// "pass", "FAIL" or "skipped: …".
    pub verdict: String,
    /// Figure file names in the figure directory.
    pub figures: Vec<String>,
    /// Figure titles, in the order of `figures`.
    pub figure_titles: Vec<String>,
    /// Whether the check reads CONTACT's test bank.
    pub needs_data: bool,
}

impl Manifest {
    /// Pretty JSON, one check per object (deterministic).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default() + "\n"
    }

    /// The manifest without the checks that read the test bank.
    pub fn without_data_parts(&self) -> Manifest {
        Manifest { checks: self.checks.iter().filter(|c| !c.needs_data).cloned().collect() }
    }
}

/// Builds the report; figures are linked as `<figure_dir>/<name>` (relative to the markdown file).
pub fn build(results: &[CheckResult], figure_dir: &str) -> Result<Report, String> {
    let mut md = String::new();
    let mut figures = Vec::new();
    let mut manifest = Manifest { checks: Vec::new() };
    let count = |f: &dyn Fn(&Verdict) -> bool| results.iter().filter(|r| f(&r.verdict)).count();
    let (pass, fail, skipped) = (count(&|v| *v == Verdict::Pass), count(&|v| *v == Verdict::Fail), count(&|v| matches!(v, Verdict::Skipped(_))));
    let not_met = count(&|v| matches!(v, Verdict::NotMet(_)));
    md.push_str("# crossvib validation report\n\n");
    md.push_str("<!-- Written by `crossvib report -o docs/validation.md` (`make report`); do not edit by hand. crates/validation/tests/validation.rs fails when it is stale. -->\n\n");
    md.push_str(
        "Every number on this page is computed by crossvib itself, through the same code the app and the command \
         line run: closed forms, independent reference values (with their source), and the seed paper's trends on \
         the presets. The test suite asserts that every check passes (`crates/validation/tests/validation.rs`) and that this page is \
         current. What the model assumes and where it stops being valid is in [model.md](model.md).\n\n",
    );
    md.push_str(
        "Checks that read CONTACT's test bank (the measured UK crossing and profile files in \
         `../shared/data/contact-testbank/`, not shipped with crossvib) say \"skipped: data absent\" on a machine \
         without it.\n\n",
    );
    md.push_str(&format!("**{} checks: {pass} pass, {not_met} not met (explained), {fail} fail, {skipped} skipped.** {DATA_MARK}\n\n", results.len()));
    if not_met > 0 {
        md.push_str(&format!("The checks that miss their target, and why, are listed under [Not met](#{NOT_MET_ANCHOR}).\n\n"));
    }
    md.push_str("| check | stage | reference | tolerance | value | verdict |\n|---|---|---|---|---|---|\n");
    for r in results {
        let c = r.check;
        let mark = if c.needs == Needs::Testbank { format!(" {DATA_MARK}") } else { String::new() };
        md.push_str(&format!(
            "| [{}](#{}) | {} | {} | {} | {} | {} |{mark}\n",
            cell(c.title),
            c.id,
            c.stage.name(),
            cell(c.reference),
            cell(c.tolerance),
            cell(&r.outcome.value),
            verdict_cell(&r.verdict)
        ));
    }
    md.push_str(&not_met_section(results));
    for stage in Stage::ALL {
        let in_stage: Vec<&CheckResult> = results.iter().filter(|r| r.check.stage == stage).collect();
        if in_stage.is_empty() {
            continue;
        }
        md.push_str(&format!("\n## {}\n", stage.heading()));
        for r in in_stage {
            let c = r.check;
            let data = c.needs == Needs::Testbank;
            md.push('\n');
            if data {
                md.push_str(DATA_BEGIN);
                md.push('\n');
            }
            md.push_str(&format!("### <a id=\"{}\"></a>{}\n\n", c.id, c.title));
            md.push_str(&format!("- **Reference:** {}\n", c.reference));
            md.push_str(&format!("- **Tolerance:** {}\n", c.tolerance));
            md.push_str(&format!("- **Value:** {}\n", r.outcome.value));
            md.push_str(&format!("- **Verdict:** {} (`{}`)\n", verdict_cell(&r.verdict), c.id));
            for d in &r.outcome.details {
                md.push_str(&format!("- {d}\n"));
            }
            let n = r.outcome.figures.len();
            let mut entry = ManifestEntry {
                id: c.id.into(),
                stage: stage.heading().into(),
                title: c.title.into(),
                reference: c.reference.into(),
                tolerance: c.tolerance.into(),
                value: r.outcome.value.clone(),
                verdict: r.verdict.label(),
                figures: Vec::new(),
                figure_titles: Vec::new(),
                needs_data: data,
            };
            for (i, f) in r.outcome.figures.iter().enumerate() {
                let name = if n == 1 { format!("{}.svg", c.id) } else { format!("{}-{}.svg", c.id, i + 1) };
                let svg = figure_to_svg(&thinned(f), &PlotStyle::default(), FIGURE_SIZE.0, FIGURE_SIZE.1)?;
                md.push_str(&format!("\n![{}]({figure_dir}/{name})\n", f.title.replace(['[', ']'], "")));
                entry.figures.push(name.clone());
                entry.figure_titles.push(f.title.clone());
                figures.push(FigureFile { name, svg, needs_data: data });
            }
            manifest.checks.push(entry);
            if data {
                md.push_str(DATA_END);
                md.push('\n');
            }
        }
    }
    Ok(Report { markdown: md, figures, manifest })
}

/// The anchor of the report's "Not met" section (README links it).
pub const NOT_MET_ANCHOR: &str = "not-met";

/// The checks whose target is not met, each with its value, its target and the explanation: a
/// section of its own, so that a missed target is never only a row among the passes.
fn not_met_section(results: &[CheckResult]) -> String {
    let mut md = format!("\n## <a id=\"{NOT_MET_ANCHOR}\"></a>Not met\n\n");
    let missed: Vec<(&CheckResult, &String)> = results
        .iter()
        .filter_map(|r| match &r.verdict {
            Verdict::NotMet(why) => Some((r, why)),
            _ => None,
        })
        .collect();
    if missed.is_empty() {
        md.push_str("Every check that ran met its target.\n");
        return md;
    }
    md.push_str(
        "These checks miss their target for the reason given; each still holds a regression guard (a value beyond \
         it fails the suite). They are not counted as passes.\n\n",
    );
    for (r, why) in missed {
        let c = r.check;
        let mark = if c.needs == Needs::Testbank { format!(" {DATA_MARK}") } else { String::new() };
        md.push_str(&format!("- [{}](#{}) (`{}`): {} against the target {}. {}{mark}\n", c.title, c.id, c.id, r.outcome.value, c.tolerance, why));
    }
    md
}

/// The figure files a previous report listed in its manifest (`text`) that `report` does not draw:
/// the only files `report -o` removes, so that a file it did not write survives. Names that are not
/// a plain `*.svg` file name are ignored.
pub fn stale_figures(previous_manifest: &str, report: &Report) -> Vec<String> {
    let Ok(previous) = serde_json::from_str::<Manifest>(previous_manifest) else {
        return Vec::new();
    };
    let mut stale: Vec<String> = previous
        .checks
        .iter()
        .flat_map(|c| c.figures.iter())
        .filter(|name| name.ends_with(".svg") && !name.contains(['/', '\\']) && !name.starts_with('.'))
        .filter(|name| !report.figures.iter().any(|f| &f.name == *name))
        .cloned()
        .collect();
    stale.sort();
    stale.dedup();
    stale
}

/// Writes the report to `out` and its figures and manifest into `figure_dir`, after removing the
/// figures of the previous manifest there that this report no longer draws ([`stale_figures`]).
/// An error is `path: reason`.
pub fn write(report: &Report, out: &std::path::Path, figure_dir: &std::path::Path) -> Result<(), String> {
    std::fs::create_dir_all(figure_dir).map_err(|e| format!("{}: cannot create: {e}", figure_dir.display()))?;
    let manifest_path = figure_dir.join(MANIFEST_NAME);
    if let Ok(previous) = std::fs::read_to_string(&manifest_path) {
        for name in stale_figures(&previous, report) {
            let _ = std::fs::remove_file(figure_dir.join(name));
        }
    }
    let write = |path: &std::path::Path, text: &str| std::fs::write(path, text).map_err(|e| format!("{}: cannot write: {e}", path.display()));
    for f in &report.figures {
        write(&figure_dir.join(&f.name), &f.svg)?;
    }
    write(&manifest_path, &report.manifest.to_json())?;
    write(out, &report.markdown)
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn verdict_cell(v: &Verdict) -> String {
    match v {
        Verdict::Pass => "pass".into(),
        Verdict::Fail => "**FAIL**".into(),
        Verdict::NotMet(why) => format!("not met: {why}"),
        Verdict::Skipped(why) => format!("skipped: {why}"),
    }
}

/// The figure with dense curves reduced to the minimum and maximum of each of 800 runs of
/// consecutive points: the same picture at the report's resolution (peaks kept), a smaller file.
fn thinned(f: &Figure) -> Figure {
    const BUCKETS: usize = 800;
    let mut f = f.clone();
    let window = match (f.x.scale, f.x.fixed_range) {
        (crate::plots::Scale::Linear, Some((a, b))) => Some((a.min(b), a.max(b))),
        _ => None,
    };
    for c in &mut f.curves {
        if let Some((lo, hi)) = window {
            // Only what the axis shows, so the thinning keeps its resolution there.
            let pad = 0.01 * (hi - lo);
            c.points.retain(|p| !p.0.is_finite() || (p.0 >= lo - pad && p.0 <= hi + pad));
        }
        if c.markers || c.points.len() <= 3 * BUCKETS {
            continue;
        }
        c.points = min_max(c, BUCKETS);
    }
    f
}

fn min_max(c: &Curve, buckets: usize) -> Vec<(f64, f64)> {
    let n = c.points.len();
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for b in 0..buckets {
        let (lo, hi) = (b * n / buckets, ((b + 1) * n / buckets).min(n));
        let run = &c.points[lo..hi];
        let finite = || run.iter().enumerate().filter(|(_, p)| p.0.is_finite() && p.1.is_finite());
        if run.iter().any(|p| !(p.0.is_finite() && p.1.is_finite())) {
            // Keep the gap (a break in the line) where the run has one.
            out.extend(run.iter().copied());
            continue;
        }
        let (imin, _) = finite().fold((0, f64::INFINITY), |a, (i, p)| if p.1 < a.1 { (i, p.1) } else { a });
        let (imax, _) = finite().fold((0, f64::NEG_INFINITY), |a, (i, p)| if p.1 > a.1 { (i, p.1) } else { a });
        let (a, b) = if imin <= imax { (imin, imax) } else { (imax, imin) };
        out.push(run[a]);
        if b != a {
            out.push(run[b]);
        }
    }
    out
}

/// The markdown without the lines and blocks that depend on the test bank.
pub fn without_data_parts(md: &str) -> String {
    let mut out = String::new();
    let mut skipping = false;
    for l in md.lines() {
        if l == DATA_BEGIN {
            skipping = true;
            continue;
        }
        if l == DATA_END {
            skipping = false;
            continue;
        }
        if skipping || l.ends_with(DATA_MARK) {
            continue;
        }
        out.push_str(l);
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_parts_are_removed() {
        let md = format!("a\nrow {DATA_MARK}\nb\n{DATA_BEGIN}\nx\ny\n{DATA_END}\nc\n");
        assert_eq!(without_data_parts(&md), "a\nb\nc\n");
    }

    fn missing(_: &super::super::Context) -> Result<super::super::Outcome, String> {
        Err("not run".into())
    }

    static MISSED: super::super::Check = super::super::Check {
        id: "missed-check",
        stage: Stage::Ground,
        title: "A check that misses its target",
        reference: "a closed form",
        tolerance: "within 3 dB",
        needs: Needs::Nothing,
        run: missing,
    };

    fn result(verdict: Verdict) -> CheckResult {
        CheckResult { check: &MISSED, verdict, outcome: super::super::Outcome::new("5.6 dB", false) }
    }

    /// A check whose target is not met is listed, with its value, target and reason, in the "Not
    /// met" section the summary links; a report without one says so there.
    #[test]
    fn not_met_checks_have_their_own_section() {
        let md = build(&[result(Verdict::NotMet("Table 1's rail EI".into()))], "validation").unwrap().markdown;
        let at = md.find("## <a id=\"not-met\"></a>Not met").expect("the section");
        let section = &md[at..md[at + 1..].find("\n## ").map_or(md.len(), |e| e + at + 1)];
        assert!(section.contains("- [A check that misses its target](#missed-check) (`missed-check`): 5.6 dB against the target within 3 dB. Table 1's rail EI"), "{section}");
        assert!(md.contains("listed under [Not met](#not-met)"));
        let md = build(&[result(Verdict::Pass)], "validation").unwrap().markdown;
        assert!(md.contains("Every check that ran met its target.") && !md.contains("listed under [Not met]"));
    }

    /// `report -o` removes the figures its previous manifest listed and no longer draws, nothing else:
    /// a foreign .svg beside them survives, and a manifest naming a path outside is ignored.
    #[test]
    fn writing_removes_only_the_figures_it_wrote_before() {
        let dir = std::env::temp_dir().join(format!("crossvib-report-{}", std::process::id()));
        let fig_dir = dir.join("validation");
        std::fs::create_dir_all(&fig_dir).unwrap();
        let entry = |figures: &[&str]| ManifestEntry {
            id: "c".into(),
            stage: "s".into(),
            title: "t".into(),
            reference: "r".into(),
            tolerance: "t".into(),
            value: "v".into(),
            verdict: "pass".into(),
            figures: figures.iter().map(|s| s.to_string()).collect(),
            figure_titles: Vec::new(),
            needs_data: false,
        };
        let previous = Manifest { checks: vec![entry(&["old.svg", "kept.svg", "../outside.svg"])] };
        std::fs::write(fig_dir.join(MANIFEST_NAME), previous.to_json()).unwrap();
        for name in ["old.svg", "kept.svg", "foreign.svg"] {
            std::fs::write(fig_dir.join(name), "<svg/>").unwrap();
        }
        std::fs::write(dir.join("outside.svg"), "<svg/>").unwrap();
        let report = Report {
            markdown: "# r\n".into(),
            figures: vec![FigureFile { name: "kept.svg".into(), svg: "<svg>new</svg>".into(), needs_data: false }],
            manifest: Manifest { checks: vec![entry(&["kept.svg"])] },
        };
        assert_eq!(stale_figures(&previous.to_json(), &report), ["old.svg"]);
        write(&report, &dir.join("r.md"), &fig_dir).unwrap();
        assert!(!fig_dir.join("old.svg").exists());
        assert!(fig_dir.join("foreign.svg").exists() && dir.join("outside.svg").exists());
        assert_eq!(std::fs::read_to_string(fig_dir.join("kept.svg")).unwrap(), "<svg>new</svg>");
        assert_eq!(std::fs::read_to_string(fig_dir.join(MANIFEST_NAME)).unwrap(), report.manifest.to_json());
        assert!(stale_figures("not json", &report).is_empty());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn thinning_keeps_the_peak() {
        let points: Vec<(f64, f64)> = (0..10_000).map(|i| (i as f64, if i == 5_555 { 9.0 } else { (i as f64 * 0.01).sin() })).collect();
        let c = super::super::line(0, "x", crate::plots::LineKind::Solid, points);
        let t = min_max(&c, 800);
        assert!(t.len() <= 1600 && t.iter().any(|p| p.1 == 9.0));
    }
}
