//! The Mitigation card's choice in a share link: `~m1.<payload>.<check>` after the scenario's part
//! (beside the uncertainty study's `~u1…`, either order), coded as [`super::link`] codes its part:
//! payload = base64url(deflate(JSON of the [`MitigationLink`])), check = CRC-32 of `m1.<payload>`.
//! It carries the chosen measure presets with their edited values, the mode and the ranking metric;
//! the baseline is always the linked scenario (a pinned baseline does not travel). A damaged part, or
//! one naming an unknown preset, is refused with a reason, and the whole link with it.

use super::link::{decode_part, encode_part};
use super::mitigate::{preset, Mode, PRESETS};
use serde::{Deserialize, Serialize};

/// The format of the mitigation part this build writes.
pub const MITIGATION_LINK_VERSION: u32 = 1;
/// The longest edited value the link carries [characters] (a number as typed stays far below).
pub const MAX_VALUE_LEN: usize = 40;
/// The longest ranking-metric key [characters].
const MAX_KEY_LEN: usize = 64;

/// A chosen preset and the values of its edits, in the preset's order (as text, as typed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkedMeasure {
    pub key: String,
    pub values: Vec<String>,
}

/// What the link says about the Mitigation card.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MitigationLink {
    pub measures: Vec<LinkedMeasure>,
    #[serde(default)]
    pub mode: Mode,
    pub rank_by: String,
}

/// The mitigation part (without the separator) for `link`.
pub fn encode(link: &MitigationLink) -> Result<String, String> {
    encode_part('m', MITIGATION_LINK_VERSION, link)
}

/// The card's choice of a mitigation part (without the separator), or why it cannot be opened.
pub fn decode(part: &str) -> Result<MitigationLink, String> {
    let link: MitigationLink = decode_part('m', MITIGATION_LINK_VERSION, "mitigation study", part)?;
    check(&link)?;
    Ok(link)
}

/// What the card could not show: an unknown or repeated preset, a wrong number of values, an overlong
/// or control-character value, a changed switch (`crossing.moveable_point` is the measure itself), an
/// odd metric key. Whether a value is in bounds is the run's question, as for a value typed in.
fn check(link: &MitigationLink) -> Result<(), String> {
    let bad = |what: String| Err(format!("the link's mitigation study is not possible: {what}"));
    if link.measures.len() > PRESETS.len() {
        return bad(format!("it chooses {} measures (at most {} presets exist)", link.measures.len(), PRESETS.len()));
    }
    for (i, m) in link.measures.iter().enumerate() {
        let Some(p) = preset(&m.key) else {
            return bad(format!("measures[{i}]: unknown preset \"{}\"", m.key.chars().take(MAX_KEY_LEN).collect::<String>()));
        };
        if link.measures[..i].iter().any(|o| o.key == m.key) {
            return bad(format!("measures[{i}]: {} is chosen twice", p.key));
        }
        if m.values.len() != p.edits.len() {
            return bad(format!("measures[{i}]: {} has {} values, {} expected", p.key, m.values.len(), p.edits.len()));
        }
        for ((path, default), v) in p.edits.iter().zip(&m.values) {
            if v.chars().count() > MAX_VALUE_LEN || v.chars().any(char::is_control) {
                return bad(format!("{path}: the value is longer than {MAX_VALUE_LEN} characters or holds control characters"));
            }
            if default.parse::<f64>().is_err() && v != default {
                return bad(format!("{path}: the switch is \"{default}\" in this measure"));
            }
        }
    }
    if link.rank_by.is_empty() || link.rank_by.len() > MAX_KEY_LEN || !link.rank_by.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_') {
        return bad("rank_by: not a metric key (lower-case letters, digits and _)".into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{share, Scenario};
    use crate::study::link::{self, SEPARATOR};

    fn choice() -> MitigationLink {
        MitigationLink {
            measures: vec![
                LinkedMeasure { key: "ubm".into(), values: vec!["3.5e7".into(), "0.2".into()] },
                LinkedMeasure { key: "moveable_point".into(), values: vec!["true".into()] },
                LinkedMeasure { key: "soft_usp".into(), values: vec!["66e6".into(), "0.15".into()] },
            ],
            mode: Mode::Full,
            rank_by: "overall_insertion_loss".into(),
        }
    }

    fn part_of(json: &str) -> String {
        link::checked_part("m1", json.as_bytes())
    }

    /// The choice, the uncertainty study beside it in either order, and the scenario all come back.
    #[test]
    fn a_choice_round_trips_exactly_beside_the_uncertainty_study() {
        let scenario = share::encode(&Scenario { speed: 30.0, ..Scenario::default() }).unwrap();
        let m = encode(&choice()).unwrap();
        let study = link::StudyLink {
            study: crate::study::uncertainty::Study {
                inputs: vec![crate::study::uncertainty::Input::parse("speed=uniform:20:30").unwrap()],
                samples: 16,
                seed: 7,
                method: crate::study::sensitivity::Method::Auto,
            },
            compare: None,
        };
        let u = link::encode(&study).unwrap();
        for fragment in [format!("{scenario}~{m}"), format!("{scenario}~{u}~{m}"), format!("{scenario}~{m}~{u}")] {
            let (s, rest) = link::split(&fragment);
            assert_eq!(share::decode(s).unwrap().speed, 30.0);
            let (su, sm) = link::parts(rest).unwrap();
            assert_eq!(decode(sm.unwrap()).unwrap(), choice(), "{fragment}");
            assert_eq!(su.map(|u| link::decode(u).unwrap()), (fragment.matches(SEPARATOR).count() == 2).then(|| study.clone()));
        }
        assert_eq!(encode(&decode(&m).unwrap()).unwrap(), m, "deterministic");
        assert!(m.len() < 200, "{}", m.len());
        // A link with the uncertainty study only (as written before this part existed) is unchanged.
        assert_eq!(link::parts(link::split(&format!("{scenario}{SEPARATOR}{u}")).1).unwrap(), (Some(u.as_str()), None));
        assert_eq!(link::parts(None).unwrap(), (None, None));
    }

    #[test]
    fn bad_mitigation_parts_are_refused_with_a_reason() {
        let good = encode(&choice()).unwrap();
        let cases = [
            (String::new(), "does not start"),
            ("u1.abc.00000000".into(), "does not start"),
            ("m2.abc.00000000".into(), "format 2"),
            ("m1.abc".into(), "missing"),
            (good[..good.len() - 2].to_string(), "missing"),
            (format!("{}A{}", &good[..10], &good[11..]), "does not match"),
            (part_of("{"), "damaged"),
            (part_of(r#"{"measures":[],"rank_by":"x","extra":1}"#), "damaged"),
            (part_of(r#"{"measures":[],"mode":"slow","rank_by":"x"}"#), "damaged"),
            (part_of(r#"{"measures":[{"key":"nope","values":[]}],"rank_by":"x"}"#), "unknown preset \"nope\""),
            (part_of(r#"{"measures":[{"key":"ubm","values":["1","2"]},{"key":"ubm","values":["1","2"]}],"rank_by":"x"}"#), "chosen twice"),
            (part_of(r#"{"measures":[{"key":"ubm","values":["1"]}],"rank_by":"x"}"#), "1 values, 2 expected"),
            (part_of(&format!(r#"{{"measures":[{{"key":"ubm","values":["{}","2"]}}],"rank_by":"x"}}"#, "9".repeat(41))), "longer than 40"),
            (part_of(r#"{"measures":[{"key":"ubm","values":["1\n","2"]}],"rank_by":"x"}"#), "control"),
            (part_of(r#"{"measures":[{"key":"moveable_point","values":["false"]}],"rank_by":"x"}"#), "switch"),
            (part_of(r#"{"measures":[],"rank_by":"Drop table"}"#), "rank_by"),
            (part_of(r#"{"measures":[],"rank_by":""}"#), "rank_by"),
        ];
        for (part, why) in cases {
            let e = decode(&part).unwrap_err();
            assert!(e.contains(why), "{part}: {e}");
        }
        let e = link::parts(Some(&format!("{good}~{good}"))).unwrap_err();
        assert!(e.contains("two parts starting with m"), "{e}");
        assert!(link::parts(Some("x1.abc.00000000")).unwrap_err().contains("does not know"));
        let bomb = link::checked_part("m1", &vec![b' '; 8 << 20]);
        assert!(decode(&bomb).unwrap_err().contains("too large"));
    }

    /// Every single-character corruption of a mitigation part is refused (the CRC-32 catches it).
    #[test]
    fn every_single_character_corruption_of_a_mitigation_part_is_refused() {
        for bad in link::corruptions(&encode(&choice()).unwrap(), 5) {
            if let Ok(l) = decode(&bad) {
                assert_eq!(l, choice(), "{bad} opened as another choice");
            }
        }
    }
}
