//! From the geometry stage's gap functions to the contacts of stage 1, and the Hertz constant of the
//! plain-rail contact that stage 2 linearises.

use super::hertz;
use super::integrate::Profile;
use super::system::{ContactInput, Excitation};
use crate::error::ChainError;
use crate::interp::lerp;
use crate::geometry::GeometryOutput;
use crate::scenario::{HertzLaw, RunningDirection, Scenario};

/// Gap used where the geometry gives none (the rail part is absent there) [m].
const NO_CONTACT_GAP: f64 = 1.0;

/// C_H of a plain-rail contact [N/m^1.5] and any caveats. `LocalRadii` takes the radii of the
/// geometry's lowest contact where the wheel enters the crossing region (plain rail); without a
/// geometry it falls back to the default radii.
pub fn plain_hertz_constant(s: &Scenario, geometry: Option<&GeometryOutput>) -> (f64, Vec<String>) {
    let es = hertz::contact_modulus(s.contact.youngs_modulus, s.contact.poisson_ratio);
    let r0 = s.vehicle.wheel_radius;
    let mut warnings = Vec::new();
    let mut from_radii = |rail: f64, wheel: Option<f64>, what: &str| {
        let (c, clamped) = hertz::hertz_constant(r0, rail, wheel, es);
        if clamped {
            warnings.push(format!("{what}: the contact is too flat or conformal for Hertz theory; its curvature was clamped"));
        }
        c
    };
    let c = match &s.contact.law {
        HertzLaw::Constant { hertz_constant } => *hertz_constant,
        HertzLaw::Radii { rail_transverse_radius, wheel_transverse_radius } => {
            from_radii(*rail_transverse_radius, *wheel_transverse_radius, "contact.law")
        }
        HertzLaw::LocalRadii => match geometry.and_then(|g| entry_radii(s, g)) {
            Some((rail, wheel)) => from_radii(rail, wheel, "plain-rail contact"),
            None => {
                let HertzLaw::Radii { rail_transverse_radius, wheel_transverse_radius } = HertzLaw::default() else {
                    return (f64::NAN, warnings);
                };
                let c = from_radii(rail_transverse_radius, wheel_transverse_radius, "contact.law");
                warnings.push("local radii are not available on plain rail; the default radii were used for the linearisation".into());
                c
            }
        },
    };
    (c, warnings)
}

/// Transverse radii (rail, wheel) of the lowest contact at the entry of the crossing region; the wheel
/// radius is `None` where the geometry gives none (a conical tread).
fn entry_radii(s: &Scenario, g: &GeometryOutput) -> Option<(f64, Option<f64>)> {
    let n = g.x_m.len();
    let k = match s.crossing.running_direction {
        RunningDirection::Facing => 0,
        RunningDirection::Trailing => n.checked_sub(1)?,
    };
    let c = g
        .contacts
        .iter()
        .filter(|c| c.gap_m.get(k).is_some_and(|v| v.is_finite()))
        .min_by(|a, b| a.gap_m[k].total_cmp(&b.gap_m[k]))?;
    let (r, w) = (*c.rail_transverse_radius_m.get(k)?, *c.wheel_transverse_radius_m.get(k)?);
    (r.is_finite() && r != 0.0).then_some((r, (w.is_finite() && w != 0.0).then_some(w)))
}

/// A uniform profile from samples on an increasing grid `x` (resampled if the grid is not uniform).
fn profile(x: &[f64], v: &[f64]) -> Option<Profile> {
    let n = x.len();
    if n < 2 || v.len() != n {
        return None;
    }
    let (x0, x1) = (x[0], x[n - 1]);
    let dx = (x1 - x0) / (n - 1) as f64;
    let uniform = x.iter().enumerate().all(|(i, xi)| (xi - (x0 + i as f64 * dx)).abs() <= 1e-6 * dx);
    if uniform {
        return Profile::uniform(x0, dx, v.to_vec());
    }
    if x.windows(2).any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater)) {
        return None;
    }
    let step = x.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min).max((x1 - x0) / 200_000.0);
    let m = ((x1 - x0) / step).ceil() as usize + 1;
    let mut j = 0;
    let values = (0..m)
        .map(|i| {
            let xi = (x0 + i as f64 * step).min(x1);
            while j + 2 < n && x[j + 1] < xi {
                j += 1;
            }
            let t = ((xi - x[j]) / (x[j + 1] - x[j])).clamp(0.0, 1.0);
            lerp(v[j], v[j + 1], t)
        })
        .collect();
    Profile::uniform(x0, step, values)
}

/// The excitation of the leading wheelset from the geometry stage: one rail-1 contact per rail part
/// with its gap (and, for `LocalRadii`, its Hertz constant) along x; plain rail on rail 2.
pub fn excitation_from_geometry(s: &Scenario, g: &GeometryOutput) -> Result<(Excitation, Vec<String>), ChainError> {
    let err = |m: String| ChainError::stage("dynamics", m);
    let n = g.x_m.len();
    if n < 2 || g.x_m.iter().any(|x| !x.is_finite()) {
        return Err(err(format!("the geometry has {n} positions; at least 2 finite ones are needed")));
    }
    if g.contacts.is_empty() {
        return Err(err("the geometry has no contact on the crossing rail".into()));
    }
    let (c_plain, mut warnings) = plain_hertz_constant(s, Some(g));
    if !(c_plain.is_finite() && c_plain > 0.0) {
        return Err(err(format!("the plain-rail Hertz constant is {c_plain}")));
    }
    let es = hertz::contact_modulus(s.contact.youngs_modulus, s.contact.poisson_ratio);
    let mut rail1 = Vec::new();
    let mut clamped = 0usize;
    for c in &g.contacts {
        let gap: Vec<f64> = c.gap_m.iter().map(|v| if v.is_finite() { *v } else { NO_CONTACT_GAP }).collect();
        let gap = profile(&g.x_m, &gap)
            .ok_or_else(|| err(format!("contact \"{}\": gap_m must have one value per position of an increasing x_m", c.name)))?;
        let hertz_constant = match s.contact.law {
            HertzLaw::LocalRadii => {
                let radii = c.rail_transverse_radius_m.iter().zip(&c.wheel_transverse_radius_m);
                let ch: Vec<f64> = radii
                    .map(|(r, w)| {
                        if !(r.is_finite() && *r != 0.0) {
                            return c_plain;
                        }
                        let wheel = (w.is_finite() && *w != 0.0).then_some(*w);
                        let (v, cl) = hertz::hertz_constant_tabulated(s.vehicle.wheel_radius, *r, wheel, es);
                        clamped += usize::from(cl);
                        v
                    })
                    .collect();
                profile(&g.x_m, &ch).ok_or_else(|| {
                    err(format!("contact \"{}\": local radii must have one value per position", c.name))
                })?
            }
            _ => Profile::constant(c_plain),
        };
        rail1.push(ContactInput { name: c.name.clone(), gap, hertz_constant });
    }
    if clamped > 0 {
        warnings.push(format!("{clamped} local contact(s) were too flat or conformal for Hertz theory; their curvature was clamped"));
    }
    let rail2 = ContactInput { name: "rail".into(), gap: Profile::constant(0.0), hertz_constant: Profile::constant(c_plain) };
    Ok((Excitation { rail1, rail2, x_range: [g.x_m[0], g.x_m[n - 1]] }, warnings))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::ContactPath;

    #[test]
    fn non_uniform_grids_are_resampled() {
        let x = [0.0, 0.1, 0.3, 0.6];
        let v = [0.0, 1.0, 3.0, 6.0];
        let p = profile(&x, &v).unwrap();
        for xi in [0.05, 0.2, 0.45, 0.6] {
            assert!((p.at(xi) - 10.0 * xi).abs() < 1e-12, "{xi}");
        }
        assert!(profile(&[0.0, 0.0, 1.0], &[1.0, 2.0, 3.0]).is_none());
    }

    #[test]
    fn geometry_becomes_contacts_and_bad_geometry_an_error() {
        let s = Scenario::default();
        let x: Vec<f64> = (0..11).map(|i| i as f64 * 0.1).collect();
        let path = |name: &str, gap: f64| ContactPath {
            name: name.into(),
            gap_m: vec![gap; 11],
            contact_y_m: vec![0.0; 11],
            rail_transverse_radius_m: vec![0.3; 11],
            wheel_transverse_radius_m: vec![f64::NAN; 11],
            ..ContactPath::default()
        };
        let g = GeometryOutput {
            x_m: x.clone(),
            trajectory_m: vec![0.0; 11],
            contacts: vec![path("wing", 0.0), path("nose", f64::NAN)],
            ..GeometryOutput::default()
        };
        let (e, w) = excitation_from_geometry(&s, &g).unwrap();
        assert!(w.is_empty());
        assert_eq!(e.rail1.len(), 2);
        assert_eq!(e.rail1[1].gap.at(0.5), NO_CONTACT_GAP);
        assert_eq!(e.x_range, [0.0, 1.0]);
        let mut bad = g.clone();
        bad.contacts[0].gap_m.pop();
        assert!(excitation_from_geometry(&s, &bad).is_err());
        assert!(excitation_from_geometry(&s, &GeometryOutput::default()).is_err());
        // Local radii: a 0.3 m rail radius gives the table's 9.41e10.
        let mut local = s.clone();
        local.contact.law = HertzLaw::LocalRadii;
        let (e, _) = excitation_from_geometry(&local, &g).unwrap();
        assert!((e.rail1[0].hertz_constant.at(0.3) / 9.41e10 - 1.0).abs() < 0.01);
        assert!((plain_hertz_constant(&local, Some(&g)).0 / 9.41e10 - 1.0).abs() < 0.01);
        let (c, w) = plain_hertz_constant(&local, None);
        assert!((c / 8.60e10 - 1.0).abs() < 0.01 && w.len() == 1);
    }
}
