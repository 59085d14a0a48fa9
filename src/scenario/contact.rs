//! The wheel–rail contact law.

use crate::error::Issues;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Contact {
    pub law: HertzLaw,
    /// Force law of the time-domain contacts (stage 1).
    pub model: ContactModel,
    /// Young's modulus of wheel and rail steel [Pa].
    pub youngs_modulus: f64,
    /// Poisson's ratio of wheel and rail steel [-].
    pub poisson_ratio: f64,
}

impl Default for Contact {
    fn default() -> Self {
        Self { law: HertzLaw::default(), model: ContactModel::Hertz, youngs_modulus: 210e9, poisson_ratio: 0.3 }
    }
}

/// Force–penetration law of every time-domain contact; both lose contact when the penetration is not
/// positive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactModel {
    /// F = C_H δ^1.5 (non-linear Hertz).
    Hertz,
    /// F = k_H δ with k_H = 1.5 C_H^(2/3) P0^(1/3) (the linearised spring of stage 2's linear model).
    Linearised,
}

/// Where the Hertz constant C_H of F = C_H δ^1.5 comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum HertzLaw {
    /// From the wheel rolling radius and fixed transverse radii (Johnson's elliptical Hertz contact).
    /// The default rail radius of 0.2 m reproduces the seed's k_H = 1.11 GN/m at the benchmark's
    /// static wheel load; the 60E1 crown radius of 0.3 m would give 1.18 GN/m.
    Radii {
        /// Transverse radius of the rail head at the contact [m], convex positive.
        rail_transverse_radius: f64,
        /// Transverse radius of the wheel tread [m], convex positive; `null` for a conical tread.
        wheel_transverse_radius: Option<f64>,
    },
    /// From the local transverse radii found by the contact search, contact by contact, along the crossing.
    LocalRadii,
    /// A given Hertz constant [N/m^1.5].
    Constant { hertz_constant: f64 },
}

impl Default for HertzLaw {
    fn default() -> Self {
        HertzLaw::Radii { rail_transverse_radius: 0.2, wheel_transverse_radius: None }
    }
}

impl Contact {
    pub(crate) fn validate(&self, path: &str, issues: &mut Issues) {
        super::bounds::check(issues, &format!("{path}.youngs_modulus"), self.youngs_modulus);
        super::bounds::check(issues, &format!("{path}.poisson_ratio"), self.poisson_ratio);
        let l = format!("{path}.law");
        match &self.law {
            HertzLaw::Radii { rail_transverse_radius, wheel_transverse_radius } => {
                super::bounds::check(issues, &format!("{l}.rail_transverse_radius"), *rail_transverse_radius);
                if let Some(r) = wheel_transverse_radius {
                    // Convex or concave, at least 5 mm in magnitude.
                    let path = format!("{l}.wheel_transverse_radius");
                    if r.is_finite() && r.abs() < 0.005 {
                        issues.push(path, "must be at least 5 mm in magnitude");
                    } else {
                        super::bounds::check(issues, &path, *r);
                    }
                }
            }
            HertzLaw::LocalRadii => {}
            HertzLaw::Constant { hertz_constant } => {
                super::bounds::check(issues, &format!("{l}.hertz_constant"), *hertz_constant);
            }
        }
    }
}
