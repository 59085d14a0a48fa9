//! The field a JSON parse error stopped at, from the error's position in the text: the path
//! `a.b[2].c` that a reader of a form or a link can act on.
//!
//! Found by scanning the text up to the byte where serde_json reports the error, rather than by
//! wrapping the deserializer (serde_path_to_error): a wrapper is a second copy of every
//! `Deserialize` of the scenario in each wasm (0.16 MB of the app's code, 0.20 MB of the
//! worker's: issue 27's downloads). serde_json puts a data error (wrong type, unknown or missing
//! field, a value out of its set) just after the token it read last: after a value, the value's
//! member; after a key, that key; after a closing brace, the object it closed.

/// One step of a path: a member of an object or an element of an array.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    /// An object, with the key read last (empty before the first) and whether it has a member
    /// `kind` (an internally tagged enum's tag: the scenario's only values read whole first).
    Member(String, bool),
    /// An array, with the element being read (`None` before the first).
    Element(Option<usize>),
}

/// The text read up to a byte.
struct Scan {
    /// The path (serde_path_to_error's notation: members by `.`, elements by `[i]`) of the value
    /// being read; empty at the top level.
    path: String,
    /// The value closed last was an object with a member `kind`.
    closed_tagged: bool,
}

/// The text read up to byte `at` of `text`.
fn scan(text: &str, at: usize) -> Scan {
    let bytes = &text.as_bytes()[..at.min(text.len())];
    let mut stack: Vec<Step> = Vec::new();
    let (mut i, mut expect_key, mut closed_tagged) = (0, false, false);
    while i < bytes.len() {
        match bytes[i] {
            b'"' => {
                let start = i + 1;
                i = start;
                while i < bytes.len() && bytes[i] != b'"' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
                if expect_key {
                    if let Some(Step::Member(k, tagged)) = stack.last_mut() {
                        *k =
                            String::from_utf8_lossy(&bytes[start..i.min(bytes.len())]).into_owned();
                        *tagged |= k == "kind";
                    }
                    expect_key = false;
                } else {
                    element_starts(&mut stack);
                }
            }
            b'{' => {
                element_starts(&mut stack);
                stack.push(Step::Member(String::new(), false));
                expect_key = true;
            }
            b'[' => {
                element_starts(&mut stack);
                stack.push(Step::Element(None));
            }
            b'}' | b']' => {
                closed_tagged = matches!(stack.pop(), Some(Step::Member(_, true)));
                expect_key = false;
            }
            b',' => match stack.last_mut() {
                Some(Step::Member(..)) => expect_key = true,
                Some(Step::Element(n)) => *n = Some(n.map_or(1, |n| n + 1)),
                None => {}
            },
            c if !c.is_ascii_whitespace() && c != b':' => element_starts(&mut stack),
            _ => {}
        }
        i += 1;
    }
    let mut path = String::new();
    for step in &stack {
        match step {
            Step::Member(k, _) if !k.is_empty() => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
            }
            Step::Element(Some(n)) => path.push_str(&format!("[{n}]")),
            _ => {}
        }
    }
    Scan {
        path,
        closed_tagged,
    }
}

/// A value begins: in an array, the first element when none had begun.
fn element_starts(stack: &mut [Step]) {
    if let Some(Step::Element(n @ None)) = stack.last_mut() {
        *n = Some(0);
    }
}

/// The path of the field that serde_json's error at (`line`, `column`) of `text` is about (empty
/// at the top level or without a position).
///
/// A data error sits just after the token read last, with one exception: an internally tagged
/// enum is read whole before its tag and fields are checked, so an error in it comes out of the
/// enclosing object or array, which has read its own closing bracket first when the enum was its
/// last value. Such a bracket, just after a tagged object's, is stepped back over. (A missing
/// field of an object whose last member is a tagged enum would then be named one level too deep:
/// the scenario's objects with required fields hold numbers only.)
pub fn path_of_error(text: &str, line: usize, column: usize) -> String {
    if line == 0 {
        return String::new();
    }
    let at = offset_of(text, line, column);
    let bytes = text.as_bytes();
    let last = |end: usize| {
        bytes[..end]
            .iter()
            .rposition(|c| !c.is_ascii_whitespace())
            .filter(|&b| matches!(bytes[b], b'}' | b']'))
    };
    let here = scan(text, at);
    if let Some(b) = last(at).filter(|&b| !here.closed_tagged && last(b).is_some()) {
        let before = scan(text, b);
        if before.closed_tagged {
            return before.path;
        }
    }
    here.path
}

/// The byte offset of serde_json's (line, column): lines from 1, the column in bytes from the line's
/// start.
fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    (start + column).min(text.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path_at(text: &str, at: usize) -> String {
        scan(text, at).path
    }

    #[test]
    fn paths_of_positions() {
        let t = r#"{"a": {"b": [1, {"c": "x"}]}, "d": 2}"#;
        let at = |s: &str| t.find(s).unwrap() + s.len();
        assert_eq!(path_at(t, 0), "");
        assert_eq!(path_at(t, at(r#""a""#)), "a");
        assert_eq!(path_at(t, at("[1")), "a.b[0]");
        assert_eq!(path_at(t, at(r#""c": "x""#)), "a.b[1].c");
        assert_eq!(path_at(t, at(r#""x"}"#)), "a.b[1]");
        assert_eq!(path_at(t, at("]")), "a.b");
        assert_eq!(path_at(t, at("]}")), "a");
        assert_eq!(path_at(t, at(r#""d": 2"#)), "d");
        // Strings with escapes, braces and commas inside them are strings.
        let t = r#"{"k\"{,": [",]", 3]}"#;
        assert_eq!(path_at(t, t.len() - 2), r#"k\"{,[1]"#);
        assert_eq!(offset_of("ab\ncd\nef", 3, 1), 7);
        assert_eq!(offset_of("ab", 9, 9), 2);
    }
}

#[cfg(test)]
mod against_serde_path_to_error {
    use crate::scenario::Scenario;
    use serde_json::Value;

    /// serde_path_to_error's path of the error in `text` ("scenario" at the top level).
    fn reference(text: &str) -> Option<String> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let r: Result<Scenario, _> = serde_path_to_error::deserialize(de);
        r.err().map(|e| match e.path().to_string() {
            p if p == "." => "scenario".to_string(),
            p => p,
        })
    }

    /// Every leaf of `v` with its JSON pointer.
    fn leaves(v: &Value, at: String, out: &mut Vec<(String, Value)>) {
        match v {
            Value::Object(m) => {
                out.push((at.clone(), v.clone()));
                m.iter()
                    .for_each(|(k, x)| leaves(x, format!("{at}/{k}"), out));
            }
            Value::Array(a) => {
                out.push((at.clone(), v.clone()));
                a.iter()
                    .enumerate()
                    .for_each(|(i, x)| leaves(x, format!("{at}/{i}"), out));
            }
            _ => out.push((at, v.clone())),
        }
    }

    /// `v` as text with every object's members in reverse order (a tagged enum first, not last).
    fn reversed(v: &Value) -> String {
        match v {
            Value::Object(m) => format!(
                "{{ {} }}",
                m.iter()
                    .rev()
                    .map(|(k, x)| format!("{k:?} :\n{}", reversed(x)))
                    .collect::<Vec<_>>()
                    .join(" ,\n")
            ),
            Value::Array(a) => {
                format!("[{}]", a.iter().map(reversed).collect::<Vec<_>>().join(","))
            }
            _ => v.to_string(),
        }
    }

    /// Errors about a closed object or array itself, and in a tagged enum's content.
    #[test]
    fn errors_about_a_container_name_it() {
        let cases = [
            (
                r#"{"wheel": {"profile": {"kind": "measured", "points": [[0.0, 0.0], [1.0]]}}}"#,
                "wheel.profile",
            ),
            (
                r#"{"wheel": {"profile": {"kind": "hollow_worn", "depth": 0.001, "width": 0.05}}}"#,
                "wheel.profile",
            ),
            (
                r#"{"wheel": {"profile": {"kind": "hollow_worn", "depth": 0.001, "width": 0.05}, "lateral_offset": 0}}"#,
                "wheel.profile",
            ),
            (
                r#"{"wheel": {"lateral_offset": [1]}}"#,
                "wheel.lateral_offset",
            ),
            (
                r#"{"speed": 20, "wheel": {"profile": {"kind": "no_such"}}}"#,
                "wheel.profile.kind",
            ),
        ];
        for (text, want) in cases {
            let got = Scenario::from_json(text).unwrap_err();
            assert_eq!(reference(text).as_deref(), Some(want), "{text}");
            assert_eq!(got.path, want, "{text}: {got}");
        }
    }

    /// Bad scenarios made from every preset: each leaf of the wrong type, an unknown member in each
    /// object, an unknown variant for each string, each array replaced by a number; as compact,
    /// pretty and member-reversed text. The field named is serde_path_to_error's in every one.
    #[test]
    fn the_field_named_is_the_one_serde_path_to_error_names() {
        let mut cases = 0;
        for preset in crate::scenario::presets::all() {
            let base = serde_json::to_value(preset.scenario()).unwrap();
            let mut ls = Vec::new();
            leaves(&base, String::new(), &mut ls);
            for (ptr, leaf) in ls {
                let bad: Vec<Value> = match &leaf {
                    Value::Number(_) | Value::Bool(_) => vec![Value::from("x")],
                    Value::String(_) => vec![Value::from(7), Value::from("no_such_value")],
                    Value::Array(_) => vec![Value::from(3)],
                    Value::Object(_) => vec![Value::from(3), Value::Null],
                    Value::Null => vec![Value::from("x")],
                };
                let mut variants: Vec<Value> = bad
                    .into_iter()
                    .map(|b| {
                        let mut v = base.clone();
                        *v.pointer_mut(&ptr).unwrap() = b;
                        v
                    })
                    .collect();
                if let Value::Object(_) = leaf {
                    let mut v = base.clone();
                    v.pointer_mut(&ptr)
                        .unwrap()
                        .as_object_mut()
                        .unwrap()
                        .insert("zz_unknown".into(), Value::from(1));
                    variants.push(v);
                }
                for v in variants {
                    for text in [
                        v.to_string(),
                        serde_json::to_string_pretty(&v).unwrap(),
                        reversed(&v),
                    ] {
                        let Some(want) = reference(&text) else {
                            continue;
                        };
                        let got = Scenario::from_json(&text).unwrap_err();
                        assert_eq!(
                            got.path,
                            want,
                            "{}: {ptr}: {got} in {}",
                            preset.id,
                            &text[..text.len().min(3000)]
                        );
                        cases += 1;
                    }
                }
            }
        }
        assert!(cases > 10_000, "{cases} bad scenarios");
    }
}
