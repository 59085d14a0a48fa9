//! Setting one field of a scenario by its path (`speed`, `soil[0].shear_wave_speed`,
//! `crossing.running_direction`): what the CLI's parameter sweeps use. The value is read as the
//! field's own kind (a number for numbers and automatic `null`s, a name for choices), and the edited
//! scenario is validated as a whole.

use super::Scenario;
use crate::error::FieldError;
use serde_json::Value;

impl Scenario {
    /// A copy of the scenario with the field at `path` set to `value` (SI units, as in scenario
    /// files); every problem is named by its path.
    pub fn with_field(&self, path: &str, value: &str) -> Result<Scenario, Vec<FieldError>> {
        let bad = |reason: String| vec![FieldError::new(path, reason)];
        let mut root = serde_json::to_value(self).map_err(|e| bad(e.to_string()))?;
        let slot = locate(&mut root, path).map_err(bad)?;
        *slot = match slot {
            Value::Number(n) if n.is_u64() || n.is_i64() => {
                let v: i64 = value.trim().parse().map_err(|_| bad(format!("`{value}` is not a whole number")))?;
                Value::from(v)
            }
            Value::Number(_) | Value::Null => {
                let v: f64 = value.trim().parse().map_err(|_| bad(format!("`{value}` is not a number")))?;
                serde_json::Number::from_f64(v).map(Value::Number).ok_or_else(|| bad(format!("`{value}` is not a finite number")))?
            }
            Value::String(_) => Value::String(value.trim().to_string()),
            Value::Bool(_) => Value::Bool(value.trim().parse().map_err(|_| bad(format!("`{value}` is not true or false")))?),
            Value::Array(_) | Value::Object(_) => {
                return Err(bad("is a group of fields, not one value: name a field inside it".into()));
            }
        };
        Scenario::parse_valid(&root.to_string())
    }
}

/// The JSON value at `a.b[2].c` in `root`.
fn locate<'a>(root: &'a mut Value, path: &str) -> Result<&'a mut Value, String> {
    if path.trim().is_empty() {
        return Err("no field named".into());
    }
    let mut at = root;
    for part in path.split('.') {
        let (name, indices) = split_indices(part)?;
        at = match at {
            Value::Object(map) => map.get_mut(name).ok_or_else(|| format!("the scenario has no field `{name}` here"))?,
            _ => return Err(format!("`{name}` is inside a value that has no fields")),
        };
        for i in indices {
            at = match at {
                Value::Array(items) => {
                    let n = items.len();
                    items.get_mut(i).ok_or_else(|| format!("index {i} is out of range (there are {n})"))?
                }
                _ => return Err(format!("`{name}` is not a list")),
            };
        }
    }
    Ok(at)
}

/// `soil[1]` → ("soil", [1]).
fn split_indices(part: &str) -> Result<(&str, Vec<usize>), String> {
    let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
    if name.is_empty() {
        return Err("an empty field name".into());
    }
    let mut indices = Vec::new();
    while !rest.is_empty() {
        let close = rest.find(']').ok_or_else(|| format!("`{part}`: a `[` without `]`"))?;
        let index = rest.get(1..close).and_then(|t| t.parse().ok()).ok_or_else(|| format!("`{part}`: the index must be a whole number"))?;
        indices.push(index);
        rest = &rest[close + 1..];
        if !rest.is_empty() && !rest.starts_with('[') {
            return Err(format!("`{part}`: unexpected text after `]`"));
        }
    }
    Ok((name, indices))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::RunningDirection;

    #[test]
    fn numbers_choices_and_list_items_are_set_by_path() {
        let s = Scenario::default();
        assert_eq!(s.with_field("speed", "44.44").unwrap().speed, 44.44);
        let soft = s.with_field("soil[0].shear_wave_speed", "150").unwrap();
        assert_eq!(soft.soil[0].shear_wave_speed, 150.0);
        assert_eq!(soft.soil[1], s.soil[1]);
        let t = s.with_field("crossing.running_direction", "trailing").unwrap();
        assert_eq!(t.crossing.running_direction, RunningDirection::Trailing);
        // An automatic value (null) takes a number.
        let dt = s.with_field("numerics.dynamics.time_step", "5e-5").unwrap();
        assert_eq!(dt.numerics.dynamics.time_step, Some(5e-5));
        // Counts stay whole numbers.
        assert_eq!(s.with_field("vehicle.vehicles", "3").unwrap().vehicle.vehicles, 3);
        assert!(s.with_field("vehicle.vehicles", "2.5").unwrap_err()[0].reason.contains("whole number"));
    }

    #[test]
    fn bad_paths_and_values_are_named_not_panics() {
        let s = Scenario::default();
        let reason = |p: &str, v: &str| {
            let e = s.with_field(p, v).unwrap_err();
            assert!(!e.is_empty());
            format!("{}: {}", e[0].path, e[0].reason)
        };
        assert!(reason("sped", "10").contains("no field `sped`"));
        assert!(reason("speed", "fast").contains("not a number"));
        assert!(reason("speed", "inf").starts_with("speed"));
        assert!(reason("speed", "500").contains("speed"), "{}", reason("speed", "500"));
        assert!(reason("soil[9].density", "1").contains("out of range"));
        assert!(reason("soil[x].density", "1").contains("whole number"));
        assert!(reason("soil", "1").contains("group of fields"));
        assert!(reason("speed.x", "1").contains("no fields"));
        assert!(reason("crossing.running_direction", "sideways").starts_with("crossing.running_direction"));
        assert!(reason("", "1").contains("no field"));
        assert!(reason("soil[0", "1").contains("without"));
    }

    #[test]
    fn random_paths_and_values_never_panic() {
        let s = Scenario::default();
        let pieces = ["soil", "[", "]", "0", "1", "99", ".", "speed", "x", "[-1]", "[1e3]", "]]", "receiver", "distance", "é", " "];
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = |n: usize| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % n as u64) as usize
        };
        for _ in 0..2000 {
            let path: String = (0..1 + next(6)).map(|_| pieces[next(pieces.len())]).collect();
            let value = ["1", "nan", "-0", "1e400", "", "trailing", "true"][next(7)];
            let _ = s.with_field(&path, value);
        }
    }
}
