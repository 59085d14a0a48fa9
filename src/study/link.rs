//! An uncertainty study in a share link, after the scenario's part.
//!
//! A link with a study is `<scenario part>~u1.<payload>.<check>`: the scenario part is the share
//! link of [`crate::scenario::share`] unchanged (so every older link, which has no `~`, opens as
//! before), payload = base64url(deflate(JSON of the [`StudyLink`])) and check = the CRC-32 of
//! `u1.<payload>` as 8 lower-case hex digits, like the scenario part's. A study part that is
//! damaged, of a newer format or asks for an impossible study is refused with a reason, and the
//! whole link with it (the app then keeps its scenario, as for any bad link). The Mitigation
//! card's choice travels the same way as a further part `~m1.<payload>.<check>`
//! (`study::mitigation_link`); the two parts may come in either order.

use super::uncertainty::{Study, MAX_INPUTS, MAX_SAMPLES};
use crate::scenario::{presets, share::crc32};
use base64::Engine as _;
use serde::{Deserialize, Serialize};

/// The format of the study part this build writes.
pub const STUDY_LINK_VERSION: u32 = 1;
/// What separates the scenario part from the study part (not in base64url, not `.`).
pub const SEPARATOR: char = '~';
/// Inflated study parts larger than this are refused [bytes] (a study with 16 inputs of 1000
/// choices each stays far below).
const MAX_INFLATED_LEN: usize = 256 * 1024;

const B64: base64::engine::GeneralPurpose = base64::engine::general_purpose::URL_SAFE_NO_PAD;

/// What the link says about the app's uncertainty panel: the study, and the preset it is
/// compared with ("compare as distributions"), if any.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyLink {
    pub study: Study,
    #[serde(default)]
    pub compare: Option<String>,
}

/// The scenario part and the study part (without the separator) of a fragment.
pub fn split(fragment: &str) -> (&str, Option<&str>) {
    match fragment.split_once(SEPARATOR) {
        Some((scenario, study)) => (scenario, Some(study)),
        None => (fragment, None),
    }
}

/// The parts after the scenario's (what [`split`] leaves), by their letter: the uncertainty
/// study's (`u…`) and the mitigation study's (`m…`, `study::mitigation_link`), each at most once,
/// in either order.
pub fn parts(rest: Option<&str>) -> Result<(Option<&str>, Option<&str>), String> {
    let (mut study, mut mitigation) = (None, None);
    for part in rest.into_iter().flat_map(|r| r.split(SEPARATOR)) {
        let slot = match part.chars().next() {
            Some('u') => &mut study,
            Some('m') => &mut mitigation,
            _ => return Err("the link has a part after the scenario that this crossvib does not know (it starts with neither u nor m)".into()),
        };
        if slot.replace(part).is_some() {
            return Err(format!("the link has two parts starting with {}", &part[..1]));
        }
    }
    Ok((study, mitigation))
}

/// The study part (without the separator) for `link`.
pub fn encode(link: &StudyLink) -> Result<String, String> {
    encode_part('u', STUDY_LINK_VERSION, link)
}

/// `<tag><version>.<payload>.<check>` for `value` (the format in the module docs).
pub(crate) fn encode_part<T: Serialize>(tag: char, version: u32, value: &T) -> Result<String, String> {
    let json = serde_json::to_vec(value).map_err(|e| format!("cannot serialise the study: {e}"))?;
    Ok(sealed(&format!("{tag}{version}"), &json))
}

/// `<head>.<base64url(deflate(bytes))>.<CRC-32 of what precedes the last dot>`: a link part.
fn sealed(head: &str, bytes: &[u8]) -> String {
    let body = format!("{head}.{}", B64.encode(miniz_oxide::deflate::compress_to_vec(bytes, 9)));
    format!("{body}.{:08x}", crc32(body.as_bytes()))
}

/// The study of a study part (without the separator), or why it cannot be opened.
pub fn decode(part: &str) -> Result<StudyLink, String> {
    let link: StudyLink = decode_part('u', STUDY_LINK_VERSION, "uncertainty study", part)?;
    check_study(&link)?;
    Ok(link)
}

/// The value of a part written by [`encode_part`], or why it cannot be opened (`what` names the
/// part in the reason: "the link's {what} is damaged: …").
pub(crate) fn decode_part<T: serde::de::DeserializeOwned>(tag: char, current: u32, what: &str, part: &str) -> Result<T, String> {
    let damaged = |why: &str| format!("the link's {what} is damaged: {why}");
    let rest = part.strip_prefix(tag).ok_or_else(|| damaged(&format!("it does not start with {tag}{current}.")))?;
    let version: u32 = rest.split('.').next().and_then(|v| v.parse().ok()).ok_or_else(|| damaged("it has no format version"))?;
    if version == 0 || version > current {
        return Err(format!("the link's {what} has format {version}; this crossvib reads format {current}"));
    }
    let (body, check) = part.rsplit_once('.').filter(|(_, c)| c.len() == 8).ok_or_else(|| damaged("its check code is missing (was it cut short?)"))?;
    if u32::from_str_radix(check, 16).ok() != Some(crc32(body.as_bytes())) || check.chars().any(|c| c.is_ascii_uppercase()) {
        return Err(damaged("its check code does not match its contents (a character was changed or lost)"));
    }
    let payload = body.split_once('.').map(|(_, p)| p).filter(|p| !p.is_empty()).ok_or_else(|| damaged("it holds nothing"))?;
    let packed = B64.decode(payload).map_err(|_| damaged("its data is not valid base64url"))?;
    let json = miniz_oxide::inflate::decompress_to_vec_with_limit(&packed, MAX_INFLATED_LEN).map_err(|e| {
        if e.status == miniz_oxide::inflate::TINFLStatus::HasMoreOutput {
            format!("the link's {what} is too large: it inflates to more than {} kB", MAX_INFLATED_LEN >> 10)
        } else {
            damaged("its data does not decompress")
        }
    })?;
    serde_json::from_slice(&json).map_err(|e| damaged(&crate::error::without_position(&e.to_string())))
}

/// What can be checked without a scenario: the budget, the number of inputs, each distribution
/// and the compared preset (the panel checks the inputs' paths against the scenario).
fn check_study(link: &StudyLink) -> Result<(), String> {
    let bad = |what: String| Err(format!("the link's uncertainty study is not possible: {what}"));
    let s = &link.study;
    if s.inputs.is_empty() || s.inputs.len() > MAX_INPUTS {
        return bad(format!("it varies {} inputs (1 to {MAX_INPUTS} are possible)", s.inputs.len()));
    }
    if s.samples == 0 || s.samples > MAX_SAMPLES {
        return bad(format!("samples: {} is outside 1..={MAX_SAMPLES}", s.samples));
    }
    for input in &s.inputs {
        if let Err(e) = input.distribution.check() {
            return bad(format!("{}: {e}", input.path));
        }
    }
    if let Some(id) = &link.compare {
        if presets::find(id).is_none() {
            return bad(format!("it compares with an unknown preset \"{id}\""));
        }
    }
    Ok(())
}

/// Every single-character substitution of `good` by every `step`-th character of the link alphabet
/// (for the tests that every corruption is refused).
#[cfg(test)]
pub(crate) fn corruptions(good: &str, step: usize) -> Vec<String> {
    let chars: Vec<char> = good.chars().collect();
    let alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_.~";
    let mut out = Vec::new();
    for i in 0..chars.len() {
        for c in alphabet.chars().step_by(step).filter(|&c| c != chars[i]) {
            let mut bad = chars.clone();
            bad[i] = c;
            out.push(bad.into_iter().collect());
        }
    }
    out
}

/// A part `<head>.<payload of bytes>.<check>` with a correct check code (for hostile payloads).
#[cfg(test)]
pub(crate) fn checked_part(head: &str, bytes: &[u8]) -> String {
    sealed(head, bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{share, Scenario};
    use crate::study::sensitivity::Method;
    use crate::study::uncertainty::Input;

    fn link() -> StudyLink {
        StudyLink {
            study: Study {
                inputs: vec![
                    Input::parse("wheel.lateral_offset=uniform:-0.005:0.005").unwrap(),
                    Input::parse("speed=normal:22.22222222222222:1.1111111111111112").unwrap(),
                ],
                samples: 64,
                seed: 18_446_744_073_709_551_615,
                method: Method::Auto,
            },
            compare: Some("speed-160".into()),
        }
    }

    #[test]
    fn a_study_round_trips_exactly_after_the_scenario_part() {
        let scenario = share::encode(&Scenario { speed: 30.0, ..Scenario::default() }).unwrap();
        let fragment = format!("{scenario}{SEPARATOR}{}", encode(&link()).unwrap());
        let (s, u) = split(&fragment);
        assert_eq!(s, scenario);
        assert_eq!(share::decode(s).unwrap().speed, 30.0);
        assert_eq!(decode(u.unwrap()).unwrap(), link());
        assert_eq!(encode(&decode(u.unwrap()).unwrap()).unwrap(), u.unwrap(), "deterministic");
        assert!(fragment.len() < 400, "{}", fragment.len());
    }

    /// Links without a study (every link written before the study part existed) have no `~`.
    #[test]
    fn links_without_a_study_are_unchanged() {
        let old = share::encode(&Scenario::default()).unwrap();
        assert_eq!(split(&old), (old.as_str(), None));
        assert!(!old.contains(SEPARATOR));
    }

    #[test]
    fn bad_study_parts_are_refused_with_a_reason() {
        let good = encode(&link()).unwrap();
        let body = |json: &str| checked_part("u1", json.as_bytes());
        let cases = [
            (String::new(), "does not start"),
            ("x1.abc.00000000".to_string(), "does not start"),
            ("u9.abc.00000000".to_string(), "format 9"),
            ("u1.abc".to_string(), "missing"),
            (good[..good.len() - 3].to_string(), "missing"),
            (format!("{}A{}", &good[..10], &good[11..]), "does not match"),
            (good.to_uppercase().replacen("U1", "u1", 1), "does not match"),
            (body("{"), "damaged"),
            (body(r#"{"study":{"inputs":[],"samples":4,"seed":1,"method":"lhs"}}"#), "varies 0 inputs"),
            (body(r#"{"study":{"inputs":[{"path":"speed","distribution":{"kind":"uniform","low":2,"high":1}}],"samples":4,"seed":1,"method":"lhs"}}"#), "speed: uniform"),
            (body(r#"{"study":{"inputs":[{"path":"speed","distribution":{"kind":"uniform","low":1,"high":2}}],"samples":0,"seed":1,"method":"lhs"}}"#), "samples: 0"),
            (body(r#"{"study":{"inputs":[{"path":"speed","distribution":{"kind":"uniform","low":1,"high":2}}],"samples":4,"seed":1,"method":"lhs"},"compare":"nope"}"#), "unknown preset"),
            (body(r#"{"study":{"inputs":[{"path":"speed","distribution":{"kind":"uniform","low":1,"high":2}}],"samples":4,"seed":1,"method":"best"}}"#), "damaged"),
            (body(r#"{"study":{"inputs":[{"path":"speed","distribution":{"kind":"uniform","low":1,"high":2}}],"samples":4,"seed":1,"method":"lhs"},"extra":1}"#), "damaged"),
        ];
        for (part, why) in cases {
            let e = decode(&part).unwrap_err();
            assert!(e.contains(why), "{part}: {e}");
        }
        // A decompression bomb is named too large, not inflated.
        let bomb = checked_part("u1", &vec![b' '; 8 << 20]);
        assert!(decode(&bomb).unwrap_err().contains("too large"));
    }

    /// Every single-character corruption of a study part is refused (the CRC-32 catches it).
    #[test]
    fn every_single_character_corruption_of_a_study_part_is_refused() {
        for bad in corruptions(&encode(&link()).unwrap(), 7) {
            if let Ok(l) = decode(&bad) {
                assert_eq!(l, link(), "{bad} opened as another study");
            }
        }
    }
}
