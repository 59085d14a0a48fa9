//! Share links: a URL fragment that stores a preset plus the values changed from it.
//!
//! Format (version 2): `s2.<preset-id>.<check>` when the scenario equals a preset, else
//! `s2.<preset-id>.<payload>.<check>` where payload = base64url(deflate(JSON of the changed values))
//! and check = the CRC-32 (IEEE 802.3) of everything before its dot, as 8 hex digits: a link with a
//! character changed is refused, never read as a different scenario (CRC-32 detects every error
//! burst up to 32 bits). Version 1 links (the same without the check) still open. Objects
//! whose key sets match recurse; anything else (arrays, a switched enum variant) is stored whole. The
//! encoder picks the preset that gives the shortest link. Encoding is deterministic, so
//! decode → encode gives back the same fragment.

use super::{presets, Scenario};
use base64::Engine as _;
use serde_json::{Map, Value};

/// The share format this build writes.
pub const SHARE_VERSION: u32 = 2;
/// Fragments longer than this are rejected unread [bytes].
pub const MAX_FRAGMENT_LEN: usize = 64 * 1024;
/// Inflated payloads larger than this are rejected [bytes].
const MAX_INFLATED_LEN: usize = 4 * 1024 * 1024;

const B64: base64::engine::GeneralPurpose = base64::engine::general_purpose::URL_SAFE_NO_PAD;

/// Why a fragment could not be opened. The message is written for the person who pasted the link.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ShareError(pub String);

impl std::fmt::Display for ShareError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

fn err(msg: impl Into<String>) -> ShareError {
    ShareError(msg.into())
}

/// The fragment (without `#`) for a scenario.
pub fn encode(scenario: &Scenario) -> Result<String, ShareError> {
    let target = serde_json::to_value(scenario).map_err(|e| err(format!("cannot serialise the scenario: {e}")))?;
    let mut best: Option<String> = None;
    for preset in presets::all() {
        let base = serde_json::to_value(preset.scenario()).map_err(|e| err(e.to_string()))?;
        let body = match diff(&base, &target) {
            None => format!("s{SHARE_VERSION}.{}", preset.id),
            Some(d) => {
                let json = serde_json::to_vec(&d).map_err(|e| err(e.to_string()))?;
                let packed = miniz_oxide::deflate::compress_to_vec(&json, 9);
                format!("s{SHARE_VERSION}.{}.{}", preset.id, B64.encode(packed))
            }
        };
        let link = format!("{body}.{:08x}", crc32(body.as_bytes()));
        if best.as_ref().is_none_or(|b| link.len() < b.len()) {
            best = Some(link);
        }
    }
    let link = best.ok_or_else(|| err("no presets are available"))?;
    if link.len() > MAX_FRAGMENT_LEN {
        return Err(err(format!(
            "the scenario holds {} kB of uploaded data, too much for a link (at most {} kB); save it as a JSON file instead",
            link.len() / 1024,
            MAX_FRAGMENT_LEN / 1024
        )));
    }
    Ok(link)
}

/// The scenario of a fragment (with or without the leading `#`), validated. Nothing is changed on
/// failure: the caller keeps its current scenario.
pub fn decode(fragment: &str) -> Result<Scenario, ShareError> {
    let scenario = decode_unvalidated(fragment)?;
    let problems = scenario.validate();
    if let Some(first) = problems.first() {
        return Err(err(format!("the link holds an invalid scenario: {first}{}", if problems.len() > 1 { format!(" (and {} more)", problems.len() - 1) } else { String::new() })));
    }
    Ok(scenario)
}

/// The scenario of a link that is intact (format, check code, size, JSON, value types all read)
/// but not yet validated: the app opens it for repair, with the fields `validate()` names marked,
/// and runs nothing until they are fixed. [`decode`] is this plus validation.
pub fn decode_unvalidated(fragment: &str) -> Result<Scenario, ShareError> {
    let fragment = fragment.trim();
    let fragment = fragment.strip_prefix('#').unwrap_or(fragment);
    if fragment.len() > MAX_FRAGMENT_LEN {
        return Err(err(format!("the link is {} kB long; links over {} kB are not opened", fragment.len() / 1024, MAX_FRAGMENT_LEN / 1024)));
    }
    let rest = fragment.strip_prefix('s').ok_or_else(|| err("this is not a crossvib scenario link (it should start with s2.)"))?;
    // The version first: it says how the rest is checked (a newer format may check itself differently).
    let version: u32 = rest
        .split('.')
        .next()
        .and_then(|v| v.parse().ok())
        .ok_or_else(|| err("the link has no format version"))?;
    if version == 0 {
        return Err(err("the link has format version 0, which never existed"));
    }
    if version > SHARE_VERSION {
        return Err(err(format!(
            "the link was written by a newer crossvib (share format {version}; this version reads up to {SHARE_VERSION})"
        )));
    }
    // From format 2 on the last part is the CRC-32 of the rest: check it before reading anything.
    let rest = if version >= 2 {
        let (body, check) = fragment
            .rsplit_once('.')
            .filter(|(_, c)| c.len() == 8)
            .ok_or_else(|| err("the link is damaged: its check code is missing (was it cut short?)"))?;
        if u32::from_str_radix(check, 16).ok() != Some(crc32(body.as_bytes())) || check.chars().any(|c| c.is_ascii_uppercase()) {
            return Err(err("the link is damaged: its check code does not match its contents (a character was changed or lost)"));
        }
        &body[1..]
    } else {
        rest
    };
    let mut parts = rest.splitn(3, '.').skip(1);
    let preset_id = parts.next().filter(|p| !p.is_empty()).ok_or_else(|| err("the link names no preset"))?;
    let preset = presets::find(preset_id).ok_or_else(|| err(format!("the link names an unknown preset \"{preset_id}\"")))?;
    let mut value = serde_json::to_value(preset.scenario()).map_err(|e| err(e.to_string()))?;
    if let Some(payload) = parts.next() {
        let packed = B64.decode(payload).map_err(|_| err("the link is damaged: its data is not valid base64url (was it cut short?)"))?;
        let json = miniz_oxide::inflate::decompress_to_vec_with_limit(&packed, MAX_INFLATED_LEN).map_err(|e| {
            if e.status == miniz_oxide::inflate::TINFLStatus::HasMoreOutput {
                err(format!("the link's data is too large: it inflates to more than {} MB, far more than any scenario", MAX_INFLATED_LEN >> 20))
            } else {
                err("the link is damaged: its data does not decompress (was it cut short?)")
            }
        })?;
        let patch: Value = serde_json::from_slice(&json).map_err(|e| err(format!("the link is damaged: {}", crate::error::without_position(&e.to_string()))))?;
        let patch = migrate(version, patch)?;
        if !patch.is_object() {
            return Err(err("the link is damaged: its data is not a set of changes"));
        }
        presets::merge(&mut value, &patch);
    }
    let text = value.to_string();
    Scenario::from_json(&text).map_err(|e| err(format!("the link holds a bad value: {e}")))
}

/// Brings a patch written by share format `version` up to the current format. Each later format
/// adds one step here, and a stored link of every older format stays in the tests.
fn migrate(version: u32, patch: Value) -> Result<Value, ShareError> {
    match version {
        // Format 2 added the check code; the patch is the same.
        1 | 2 => Ok(patch),
        v => Err(err(format!("share format {v} is not known"))),
    }
}

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320) of `bytes`, as zlib and PNG compute it
/// (the crc32fast crate).
pub fn crc32(bytes: &[u8]) -> u32 {
    crc32fast::hash(bytes)
}

/// The values of `target` that differ from `base`, or `None` when they are equal.
fn diff(base: &Value, target: &Value) -> Option<Value> {
    if base == target {
        return None;
    }
    match (base, target) {
        (Value::Object(b), Value::Object(t)) if b.len() == t.len() && b.keys().all(|k| t.contains_key(k)) => {
            let mut out = Map::new();
            for (k, tv) in t {
                if let Some(d) = b.get(k).and_then(|bv| diff(bv, tv)) {
                    out.insert(k.clone(), d);
                }
            }
            Some(Value::Object(out))
        }
        _ => Some(target.clone()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{SoilLayer, WheelProfile};

    #[test]
    fn default_link_is_short() {
        let link = encode(&Scenario::default()).unwrap();
        assert_eq!(link, format!("s2.reference.{:08x}", crc32(b"s2.reference")));
        assert!(link.len() < 100);
    }

    /// An intact link with a value validation refuses: `decode` refuses it naming the field,
    /// `decode_unvalidated` gives its scenario (for repair), a damaged link neither.
    #[test]
    fn an_intact_link_with_a_bad_value_opens_unvalidated_for_repair() {
        let patch = serde_json::json!({ "speed": -5.0 });
        let packed = miniz_oxide::deflate::compress_to_vec(patch.to_string().as_bytes(), 6);
        let body = format!("s2.reference.{}", B64.encode(packed));
        let link = format!("{body}.{:08x}", crc32(body.as_bytes()));
        assert!(decode(&link).unwrap_err().to_string().contains("speed"));
        let s = decode_unvalidated(&link).unwrap();
        assert_eq!(s.speed, -5.0);
        assert!(s.validate().iter().any(|e| e.path == "speed"));
        let damaged = format!("{}x{}", &link[..link.len() - 12], &link[link.len() - 11..]);
        assert!(decode_unvalidated(&damaged).is_err());
    }

    #[test]
    fn preset_links_name_the_preset() {
        for p in presets::all() {
            let body = format!("s2.{}", p.id);
            assert_eq!(encode(&p.scenario()).unwrap(), format!("{body}.{:08x}", crc32(body.as_bytes())));
        }
    }

    #[test]
    fn edited_scenarios_round_trip_exactly() {
        let mut s = Scenario { speed: 31.123456789012345, ..Scenario::default() };
        s.receiver.distance = 24.0;
        s.soil.insert(1, SoilLayer { thickness: Some(2.5), ..SoilLayer::seed_top_layer() });
        s.wheel.profile = WheelProfile::HollowWorn { depth: 0.0013, width: 0.055, centre: 0.001 };
        let link = encode(&s).unwrap();
        let back = decode(&format!("#{link}")).unwrap();
        assert_eq!(back, s);
        assert_eq!(encode(&back).unwrap(), link);
        assert!(link.len() < 300, "{link}");
    }

    #[test]
    fn switching_an_enum_variant_back_round_trips() {
        // From the worn-wheel preset back to S1002: the stored object must replace, not merge.
        let mut s = presets::find("worn-wheel").unwrap().scenario();
        s.wheel.profile = WheelProfile::S1002;
        s.speed = 30.0;
        assert_eq!(decode(&encode(&s).unwrap()).unwrap(), s);
    }

    #[test]
    fn bad_links_are_rejected_with_a_reason() {
        let good = {
            encode(&Scenario { speed: 30.0, ..Scenario::default() }).unwrap()
        };
        let cases = [
            ("", "not a crossvib"),
            ("hello", "not a crossvib"),
            ("s2.reference.00000000", "does not match"),
            ("s9.reference.00000000", "newer crossvib"),
            ("s1.nope", "unknown preset"),
            ("s2.reference", "missing"),
            ("s1", "no preset"),
            ("s1.reference.%%%", "base64url"),
            ("s1.reference.AAAA", "decompress"),
        ];
        for (link, why) in cases {
            let e = decode(link).unwrap_err();
            assert!(e.0.contains(why), "{link}: {e}");
        }
        let truncated = &good[..good.len() - 4];
        assert!(decode(truncated).is_err());
        // A newer format is named as such, with or without a check code of ours.
        let body = "s9.reference";
        let e = decode(&format!("{body}.{:08x}", crc32(body.as_bytes()))).unwrap_err();
        assert!(e.0.contains("newer crossvib"), "{e}");
        assert!(decode(body).unwrap_err().0.contains("newer crossvib"));
        let huge = format!("s1.reference.{}", "A".repeat(MAX_FRAGMENT_LEN));
        assert!(decode(&huge).unwrap_err().0.contains("not opened"));
    }

    #[test]
    fn a_decompression_bomb_is_named_too_large() {
        // 45 MB of spaces deflate to about 45 kB: a short link that would fill the memory.
        let packed = miniz_oxide::deflate::compress_to_vec(&vec![b' '; 45 << 20], 10);
        let link = format!("s1.reference.{}", B64.encode(&packed));
        assert!(link.len() < MAX_FRAGMENT_LEN, "{}", link.len());
        let e = decode(&link).unwrap_err().to_string();
        assert!(e.contains("too large") && e.contains("4 MB"), "{e}");
    }

    #[test]
    fn invalid_values_in_a_link_are_named() {
        let patch = serde_json::json!({"speed": -3.0});
        let packed = miniz_oxide::deflate::compress_to_vec(patch.to_string().as_bytes(), 9);
        let link = format!("s1.reference.{}", B64.encode(packed));
        let e = decode(&link).unwrap_err();
        assert!(e.0.contains("speed"), "{e}");
    }

    /// Links written by older share formats must keep opening. This one was written by share
    /// format 1 (crossvib 0.1, 2026-12-13): the reference case at 100 km/h, receiver at 20 m.
    #[test]
    fn stored_format_1_link_opens() {
        let link = STORED_V1_LINK;
        let s = decode(link).unwrap();
        assert!((s.speed - 100.0 / 3.6).abs() < 1e-12);
        assert_eq!(s.receiver.distance, 20.0);
    }

    /// The check code is the standard CRC-32: its check value for "123456789" is 0xCBF43926
    /// (the catalogue of parametrised CRC algorithms, CRC-32/ISO-HDLC).
    #[test]
    fn crc32_has_the_standard_check_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
    }

    /// Issue 14: one of 300 single-character corruptions of an unchecked link turned the top soil
    /// layer's P-wave speed from 420 into 820 m/s. Every corruption of a checked link is refused (or,
    /// when a corrupted character is not part of what is read, gives the same scenario).
    #[test]
    fn every_single_character_corruption_of_a_link_is_refused() {
        let mut s = Scenario { speed: 30.0, ..Scenario::default() };
        s.soil[0].dilatational_wave_speed = 420.5;
        s.receiver.distance = 24.0;
        let link = encode(&s).unwrap();
        let alphabet: Vec<char> = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_.".chars().collect();
        let chars: Vec<char> = link.chars().collect();
        let mut tried = 0;
        let mut rng = 0x9E37_79B9_7F4A_7C15u64;
        while tried < 300 {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            let (i, c) = ((rng % chars.len() as u64) as usize, alphabet[((rng >> 32) % alphabet.len() as u64) as usize]);
            if chars[i] == c {
                continue;
            }
            let mut bad = chars.clone();
            bad[i] = c;
            let bad: String = bad.into_iter().collect();
            match decode(&bad) {
                Err(e) => assert!(!e.0.is_empty()),
                Ok(t) => assert_eq!(t, s, "{bad} opened as a different scenario"),
            }
            tried += 1;
        }
    }

    const STORED_V1_LINK: &str = "s1.reference.q1YqSk1OzSxLLVKyqlZKySwuScxLTlWyMjLQM6jVUSouSE1NAfLM9cyRgUUtAA";
}
