//! The uncertainty panel's form, as plain Rust (tested natively): the inputs the panel offers with
//! the field's default ranges on a scenario, the rows of a study from a link, the texts of a
//! distribution, and how a range follows another base scenario ("compare as distributions").

use super::fields::{format_number, parse_number};
use crate::scenario::{CrossingGeometry, Scenario, WheelProfile};
use crate::study::sampling::Distribution;
use crate::study::uncertainty::Study;

/// How an input's range follows the base scenario when a study is compared with a preset: a
/// relative range (±10 %) scales with the base's value, an absolute one (±5 mm) moves with it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Follow {
    Scale,
    Shift,
}

/// One input the panel can vary: the field, its display unit, and the distribution [SI].
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub path: String,
    pub label: String,
    pub unit: &'static str,
    /// Display value = SI value × factor.
    pub factor: f64,
    pub follow: Follow,
    pub on: bool,
    pub distribution: Distribution,
    /// Why the field cannot be varied on this scenario (the row is then off and disabled).
    pub unavailable: Option<String>,
}

/// The field's value on `s`, as a number.
pub fn value_at(s: &Scenario, path: &str) -> Option<f64> {
    let mut v = serde_json::to_value(s).ok()?;
    for part in path.split('.') {
        let (name, index) = match part.split_once('[') {
            Some((n, i)) => (n, i.trim_end_matches(']').parse::<usize>().ok()),
            None => (part, None),
        };
        v = v.get(name)?.clone();
        if let Some(i) = index {
            v = v.get(i)?.clone();
        }
    }
    v.as_f64()
}

/// The inputs of the field guide with their default ranges on `s`: wheelset lateral offset
/// ±5 mm, hollow-wear depth 0–3 mm, nose-tip lowering ±1 mm, speed ±10 %, top-layer shear-wave
/// speed ±20 % (all uniform).
pub fn default_rows(s: &Scenario) -> Vec<Row> {
    let uniform = |low: f64, high: f64| Distribution::Uniform { low, high };
    let offset = s.wheel.lateral_offset;
    let mut rows = vec![Row {
        path: "wheel.lateral_offset".into(),
        label: "Wheelset lateral offset".into(),
        unit: "mm",
        factor: 1e3,
        follow: Follow::Shift,
        on: true,
        distribution: uniform((offset - 0.005).max(-0.01), (offset + 0.005).min(0.01)),
        unavailable: None,
    }];
    let (depth_dist, depth_na) = match &s.wheel.profile {
        WheelProfile::HollowWorn { .. } => (uniform(0.0, 0.003), None),
        _ => (uniform(0.0, 0.003), Some("the wheel profile is not hollow-worn: choose \"hollow worn\" in the wheel editor to vary the wear depth".to_string())),
    };
    rows.push(Row { path: "wheel.profile.depth".into(), label: "Hollow-wear depth".into(), unit: "mm", factor: 1e3, follow: Follow::Shift, on: depth_na.is_none(), distribution: depth_dist, unavailable: depth_na });
    let (nose, nose_na) = match &s.crossing.geometry {
        CrossingGeometry::Design(p) => (p.nose_tip_lowering, None),
        _ => (0.0, Some("the crossing is not a parametric design (a measured or sliced crossing has no nose-tip lowering)".to_string())),
    };
    rows.push(Row {
        path: "crossing.geometry.nose_tip_lowering".into(),
        label: "Nose-tip lowering".into(),
        unit: "mm",
        factor: 1e3,
        follow: Follow::Shift,
        on: nose_na.is_none(),
        distribution: uniform((nose - 1e-3).max(0.0), nose + 1e-3),
        unavailable: nose_na,
    });
    rows.push(Row { path: "speed".into(), label: "Speed".into(), unit: "km/h", factor: 3.6, follow: Follow::Scale, on: true, distribution: uniform(0.9 * s.speed, 1.1 * s.speed), unavailable: None });
    let cs = s.soil.first().map_or(0.0, |l| l.shear_wave_speed);
    rows.push(Row {
        path: "soil[0].shear_wave_speed".into(),
        label: "Top-layer shear-wave speed".into(),
        unit: "m/s",
        factor: 1.0,
        follow: Follow::Scale,
        on: true,
        distribution: uniform(0.8 * cs, 1.2 * cs),
        unavailable: None,
    });
    rows
}

/// The rows of a study from a link: the defaults, each set to the study's distribution where the
/// study varies it (others off), and any other field of the study as a row of its own [SI].
pub fn rows_of(study: &Study, s: &Scenario) -> Vec<Row> {
    let mut rows = default_rows(s);
    for r in rows.iter_mut() {
        r.on = false;
    }
    for input in &study.inputs {
        match rows.iter_mut().find(|r| r.path == input.path) {
            Some(r) => {
                r.on = true;
                r.distribution = input.distribution.clone();
            }
            None => rows.push(Row {
                path: input.path.clone(),
                label: super::words::path_label(&input.path),
                unit: "SI",
                factor: 1.0,
                follow: Follow::Shift,
                on: true,
                distribution: input.distribution.clone(),
                unavailable: None,
            }),
        }
    }
    rows
}

/// The distribution of a row moved from `from` to `to` (the compared preset's base): see [`Follow`].
pub fn rebase(d: &Distribution, follow: Follow, from: Option<f64>, to: Option<f64>) -> Distribution {
    let (Some(a), Some(b)) = (from, to) else { return d.clone() };
    if a == b {
        return d.clone();
    }
    let map = |v: f64| match follow {
        Follow::Scale if a != 0.0 => v * (b / a),
        Follow::Scale => v,
        Follow::Shift => v + (b - a),
    };
    let spread = |v: f64| if follow == Follow::Scale && a != 0.0 { v * (b / a).abs() } else { v };
    match d {
        Distribution::Uniform { low, high } => {
            let (l, h) = (map(*low), map(*high));
            Distribution::Uniform { low: l.min(h), high: l.max(h) }
        }
        Distribution::Normal { mean, sd } => Distribution::Normal { mean: map(*mean), sd: spread(*sd) },
        Distribution::Lognormal { median, factor } => Distribution::Lognormal { median: map(*median).abs(), factor: *factor },
        Distribution::Choice { .. } => d.clone(),
    }
}

/// The two numbers shown for a distribution (display units) and their names.
pub fn shown(d: &Distribution, factor: f64) -> (&'static str, String, &'static str, String) {
    match d {
        Distribution::Uniform { low, high } => ("from", format_number(low * factor), "to", format_number(high * factor)),
        Distribution::Normal { mean, sd } => ("mean", format_number(mean * factor), "SD", format_number(sd * factor)),
        Distribution::Lognormal { median, factor: f } => ("median", format_number(median * factor), "factor", format_number(*f)),
        Distribution::Choice { values } => ("values", values.join(","), "", String::new()),
    }
}

/// A distribution of `kind` from the two texts (display units); the row's own distribution when
/// the texts are what it shows (so that values from a link or the defaults stay exact).
pub fn parse_row(kind: &str, a: &str, b: &str, row: &Row) -> Result<Distribution, String> {
    let (_, sa, _, sb) = shown(&row.distribution, row.factor);
    if kind == kind_of(&row.distribution) && a == sa && b == sb {
        return Ok(row.distribution.clone());
    }
    let num = |t: &str, what: &str| parse_number(t).ok_or_else(|| format!("{}: {what} `{t}` is not a number", row.path));
    let si = |v: f64| v / row.factor;
    let d = match kind {
        "uniform" => Distribution::Uniform { low: si(num(a, "from")?), high: si(num(b, "to")?) },
        "normal" => Distribution::Normal { mean: si(num(a, "mean")?), sd: si(num(b, "SD")?) },
        "lognormal" => Distribution::Lognormal { median: si(num(a, "median")?), factor: num(b, "factor")? },
        _ => Distribution::Choice { values: a.split(',').map(|v| v.trim().to_string()).filter(|v| !v.is_empty()).collect() },
    };
    d.check().map_err(|e| format!("{}: {e}", row.path))?;
    Ok(d)
}

pub fn kind_of(d: &Distribution) -> &'static str {
    match d {
        Distribution::Uniform { .. } => "uniform",
        Distribution::Normal { .. } => "normal",
        Distribution::Lognormal { .. } => "lognormal",
        Distribution::Choice { .. } => "choice",
    }
}


#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::presets;
    use crate::study::sensitivity::Method;
    use crate::study::uncertainty::Input;

    fn study_of(rows: &[Row]) -> Study {
        let inputs = rows.iter().filter(|r| r.on && r.unavailable.is_none()).map(|r| Input { path: r.path.clone(), distribution: r.distribution.clone() }).collect();
        Study { inputs, samples: 8, seed: 1, method: Method::Lhs }
    }

    /// The defaults are the field guide's ranges, and a study of them can run on every preset.
    #[test]
    fn the_default_rows_are_the_field_guides_ranges_and_valid_on_every_preset() {
        let s = Scenario::default();
        let rows = default_rows(&s);
        let d = |p: &str| rows.iter().find(|r| r.path == p).unwrap().distribution.clone();
        assert_eq!(d("wheel.lateral_offset"), Distribution::Uniform { low: -0.005, high: 0.005 });
        assert_eq!(d("speed"), Distribution::Uniform { low: 0.9 * s.speed, high: 1.1 * s.speed });
        assert_eq!(d("soil[0].shear_wave_speed"), Distribution::Uniform { low: 0.8 * s.soil[0].shear_wave_speed, high: 1.2 * s.soil[0].shear_wave_speed });
        let nose = match &s.crossing.geometry {
            CrossingGeometry::Design(p) => p.nose_tip_lowering,
            _ => unreachable!(),
        };
        assert_eq!(d("crossing.geometry.nose_tip_lowering"), Distribution::Uniform { low: nose - 1e-3, high: nose + 1e-3 });
        // A new wheel has no wear depth to vary: the row says why and stays off.
        let wear = rows.iter().find(|r| r.path == "wheel.profile.depth").unwrap();
        assert!(!wear.on && wear.unavailable.as_deref().is_some_and(|w| w.contains("hollow")));
        for p in presets::all() {
            let base = p.scenario();
            let rows = default_rows(&base);
            assert_eq!(study_of(&rows).check(&base), Vec::<String>::new(), "{}", p.id);
            if matches!(base.wheel.profile, WheelProfile::HollowWorn { .. }) {
                assert!(rows.iter().any(|r| r.path == "wheel.profile.depth" && r.on), "{}", p.id);
            }
        }
    }

    #[test]
    fn a_linked_study_becomes_rows_exactly() {
        let s = Scenario::default();
        let st = Study {
            inputs: vec![Input::parse("speed=normal:22.3:0.7").unwrap(), Input::parse("receiver.distance=uniform:12:20").unwrap()],
            samples: 5,
            seed: 2,
            method: Method::Auto,
        };
        let rows = rows_of(&st, &s);
        let back = study_of(&rows);
        assert_eq!(back.inputs, st.inputs, "the same inputs in the same order");
        assert!(rows.iter().find(|r| r.path == "receiver.distance").is_some_and(|r| r.unit == "SI"));
    }

    /// Unedited texts give the row's own distribution (values from a link stay exact); edited
    /// texts are read in display units; bad texts are named by the field.
    #[test]
    fn texts_are_read_in_display_units_and_unedited_ones_keep_the_exact_values() {
        let s = Scenario { speed: 22.22222222222222, ..Scenario::default() };
        let row = default_rows(&s).into_iter().find(|r| r.path == "speed").unwrap();
        let (_, a, _, b) = shown(&row.distribution, row.factor);
        assert_eq!((a.as_str(), b.as_str()), ("72", "88"));
        assert_eq!(parse_row("uniform", &a, &b, &row).unwrap(), row.distribution);
        assert_eq!(parse_row("uniform", "36", "72", &row).unwrap(), Distribution::Uniform { low: 10.0, high: 20.0 });
        assert_eq!(parse_row("normal", "72", "3.6", &row).unwrap(), Distribution::Normal { mean: 20.0, sd: 1.0 });
        assert!(parse_row("uniform", "x", "72", &row).unwrap_err().starts_with("speed: from"));
        assert!(parse_row("uniform", "80", "72", &row).unwrap_err().starts_with("speed: uniform"));
        assert_eq!(parse_row("choice", "s1002, hollow_worn", "", &row).unwrap(), Distribution::Choice { values: vec!["s1002".into(), "hollow_worn".into()] });
    }

    /// A relative range scales with the other base's value, an absolute one moves with it.
    #[test]
    fn ranges_follow_the_compared_base() {
        let u = Distribution::Uniform { low: 20.0, high: 24.0 };
        assert_eq!(rebase(&u, Follow::Scale, Some(22.0), Some(44.0)), Distribution::Uniform { low: 40.0, high: 48.0 });
        assert_eq!(rebase(&u, Follow::Shift, Some(22.0), Some(23.0)), Distribution::Uniform { low: 21.0, high: 25.0 });
        assert_eq!(rebase(&u, Follow::Shift, Some(22.0), Some(22.0)), u);
        assert_eq!(rebase(&u, Follow::Scale, None, Some(1.0)), u);
        let n = Distribution::Normal { mean: 10.0, sd: 1.0 };
        assert_eq!(rebase(&n, Follow::Scale, Some(10.0), Some(20.0)), Distribution::Normal { mean: 20.0, sd: 2.0 });
        assert_eq!(rebase(&n, Follow::Shift, Some(10.0), Some(20.0)), Distribution::Normal { mean: 20.0, sd: 1.0 });
        // The speed of the 160 km/h preset: the ±10 % range goes with it.
        let fast = presets::find("speed-160").unwrap().scenario();
        let base = Scenario::default();
        assert!((value_at(&fast, "speed").unwrap() - 44.44444444444444).abs() < 1e-12);
        assert_eq!(value_at(&base, "soil[0].shear_wave_speed"), Some(base.soil[0].shear_wave_speed));
        assert_eq!(value_at(&base, "nonsense.path"), None);
    }
}
