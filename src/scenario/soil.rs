//! Horizontally layered soil: layers over a halfspace (or over a rigid base).

use crate::error::Issues;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SoilLayer {
    /// Layer thickness [m]; `null` for the last layer when it is a halfspace.
    pub thickness: Option<f64>,
    /// Dilatational (P) wave speed [m/s].
    pub dilatational_wave_speed: f64,
    /// Shear (S) wave speed [m/s].
    pub shear_wave_speed: f64,
    /// Mass density [kg/m³].
    pub density: f64,
    /// Hysteretic loss factor η of both moduli [-].
    pub loss_factor: f64,
}

impl Default for SoilLayer {
    fn default() -> Self {
        Self { thickness: None, dilatational_wave_speed: 1350.0, shear_wave_speed: 660.0, density: 2000.0, loss_factor: 0.1 }
    }
}

/// What lies below the last layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SoilBase {
    /// The last layer is an elastic halfspace (its thickness is `null`).
    Halfspace,
    /// Every layer has a thickness; the last one rests on rigid bedrock.
    Rigid,
}

impl SoilLayer {
    /// Poisson's ratio implied by the two wave speeds.
    pub fn poisson_ratio(&self) -> f64 {
        let r2 = (self.dilatational_wave_speed / self.shear_wave_speed).powi(2);
        (r2 - 2.0) / (2.0 * (r2 - 1.0))
    }

    /// Shear modulus G = ρ C_s² [Pa] (without damping).
    pub fn shear_modulus(&self) -> f64 {
        self.density * self.shear_wave_speed.powi(2)
    }

    /// Rayleigh-wave speed of a halfspace of this material [m/s]: the root ξ = c_R/c_S in (0.6, 1) of
    /// the Rayleigh equation (2 − ξ²)² = 4 √(1 − ξ² c_S²/c_P²) √(1 − ξ²), by bisection. NaN for
    /// speeds outside the Poisson range.
    pub fn rayleigh_wave_speed(&self) -> f64 {
        let (cs, cp) = (self.shear_wave_speed, self.dilatational_wave_speed);
        if !(cs > 0.0 && cp > cs * 2f64.sqrt() && cs.is_finite() && cp.is_finite()) {
            return f64::NAN;
        }
        let a2 = (cs / cp).powi(2);
        let f = |x: f64| {
            let x2 = x * x;
            (2.0 - x2).powi(2) - 4.0 * (1.0 - x2 * a2).sqrt() * (1.0 - x2).sqrt()
        };
        crate::roots::bisect(0.6, 1.0, 0.0, |x| f(x) < 0.0) * cs
    }

    /// The seed's soft surface layer: 1 m, Cs 190 m/s, Cp 420 m/s (density assumed, the seed omits it).
    pub fn seed_top_layer() -> Self {
        Self { thickness: Some(1.0), dilatational_wave_speed: 420.0, shear_wave_speed: 190.0, density: 1800.0, loss_factor: 0.1 }
    }

    /// The seed's stiffer substratum: Cs 660 m/s, Cp 1350 m/s (density assumed).
    pub fn seed_halfspace() -> Self {
        Self::default()
    }
}

pub(crate) fn validate(path: &str, layers: &[SoilLayer], base: SoilBase, issues: &mut Issues) {
    if layers.is_empty() {
        issues.push(path, "needs at least one layer (the halfspace)");
        return;
    }
    if layers.len() > 20 {
        issues.push(path, format!("has {} layers; at most 20 are accepted", layers.len()));
        return;
    }
    let last = layers.len() - 1;
    for (i, l) in layers.iter().enumerate() {
        let p = |f: &str| format!("{path}[{i}].{f}");
        match (l.thickness, i == last && base == SoilBase::Halfspace) {
            (Some(_), true) => issues.push(p("thickness"), "must be null: the last layer is the halfspace"),
            (None, false) => issues.push(p("thickness"), "must be given for every layer above the halfspace"),
            (Some(h), false) => super::bounds::check(issues, &p("thickness"), h),
            (None, true) => {}
        }
        super::bounds::check(issues, &p("density"), l.density);
        super::bounds::check(issues, &p("loss_factor"), l.loss_factor);
        super::bounds::check(issues, &p("shear_wave_speed"), l.shear_wave_speed);
        super::bounds::check(issues, &p("dilatational_wave_speed"), l.dilatational_wave_speed);
        if l.shear_wave_speed.is_finite()
            && l.dilatational_wave_speed.is_finite()
            && l.shear_wave_speed >= l.dilatational_wave_speed / 2f64.sqrt()
        {
            issues.push(
                p("shear_wave_speed"),
                format!(
                    "must be below {:.0} m/s, the P-wave speed / √2, for a Poisson ratio in [0, 0.5)",
                    l.dilatational_wave_speed / 2f64.sqrt()
                ),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poisson_ratio_from_wave_speeds() {
        let l = SoilLayer { dilatational_wave_speed: 3f64.sqrt() * 100.0, shear_wave_speed: 100.0, ..SoilLayer::default() };
        assert!((l.poisson_ratio() - 0.25).abs() < 1e-12);
    }
}
