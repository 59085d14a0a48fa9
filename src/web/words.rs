//! Words for identifiers: a scenario path as the editors label it (the field registry, the soil
//! table), so that no `soil[0].shear_wave_speed` shows where a user reads. Plain Rust, tested
//! natively.

use super::fields::{groups, main_fields};

/// The soil table's columns in words.
fn soil_quantity(name: &str) -> Option<&'static str> {
    Some(match name {
        "thickness" => "thickness",
        "dilatational_wave_speed" => "compression-wave speed",
        "shear_wave_speed" => "shear-wave speed",
        "density" => "density",
        "loss_factor" => "loss factor",
        _ => return None,
    })
}

/// The label of a scenario path as the editors show it: the field registry's label, "Soil layer
/// 1 shear-wave speed" for the soil table, the group of a field the registry does not list, the
/// path itself when nothing names it.
pub fn path_label(path: &str) -> String {
    let source = super::source_fields::source_fields().into_iter().chain(super::source_fields::roughness_fields());
    if let Some(f) = main_fields().into_iter().chain(groups().into_iter().flat_map(|g| g.fields)).chain(source).find(|f| f.path == path) {
        return f.label.to_string();
    }
    if let Some(rest) = path.strip_prefix("soil[") {
        if let Some((i, field)) = rest.split_once("].") {
            if let (Ok(i), Some(q)) = (i.parse::<usize>(), soil_quantity(field)) {
                return format!("Soil layer {} {q}", i + 1);
            }
        }
        if let Some(i) = rest.strip_suffix(']').and_then(|i| i.parse::<usize>().ok()) {
            return format!("Soil layer {}", i + 1);
        }
    }
    if path == "imported_force" || path.starts_with("imported_force.") {
        return "Uploaded force history".into();
    }
    // A field inside a group the registry lists by its first part ("numerics.…" → "Numerics › …").
    let head = path.split(['.', '[']).next().unwrap_or(path);
    if let Some(g) = groups().into_iter().find(|g| g.id == head) {
        let tail = path[head.len()..].trim_start_matches('.').replace(['_', '.'], " ");
        return if tail.is_empty() { g.title.to_string() } else { format!("{} › {tail}", g.title) };
    }
    path.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_read_as_the_editors_label_them() {
        assert_eq!(path_label("speed"), "Train speed");
        assert_eq!(path_label("receiver.distance"), "Receiver distance");
        assert_eq!(path_label("wheel.lateral_offset"), "Wheelset lateral offset");
        assert_eq!(path_label("soil[0].shear_wave_speed"), "Soil layer 1 shear-wave speed");
        assert_eq!(path_label("soil[2]"), "Soil layer 3");
        assert_eq!(path_label("imported_force.t_s"), "Uploaded force history");
        // Every registry field reads as its label, never as its path.
        for f in main_fields().into_iter().chain(groups().into_iter().flat_map(|g| g.fields)) {
            assert_eq!(path_label(f.path), f.label);
        }
        assert_eq!(path_label("nonsense"), "nonsense");
    }
}
