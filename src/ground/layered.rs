//! Horizontally layered elastic soil in the wavenumber domain: Kausel's stiffness-matrix method for
//! P-SV waves (physics-reference §4), with scaled hyperbolic functions so that no entry overflows for
//! thick layers or high wavenumbers, and rewritten differences (sinh of (k_p − k_s)h, 1 − ps from
//! its exact expansion) so that the quasi-static regime keeps its digits.
//!
//! Conventions: e^{+iωt}; z positive downwards; hysteretic damping as G(1 + iη), λ + 2G likewise.
//! Only the vertical surface compliance G_zz(k, ω) = [K⁻¹]_{zz} is exported. Kausel scales the
//! vertical DOF by i to keep K symmetric; that factor cancels for a vertical load and vertical
//! response.

use crate::error::ChainError;
use crate::linalg::Matrix2;
use crate::scenario::{SoilBase, SoilLayer};
use num_complex::Complex64;

type C = Complex64;

const ZERO: C = C::new(0.0, 0.0);
const ONE: C = C::new(1.0, 0.0);
const I: C = C::new(0.0, 1.0);

/// One soil material with complex moduli.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Complex shear wave speed C_s √(1 + iη) [m/s].
    pub cs: C,
    /// Complex dilatational wave speed C_p √(1 + iη) [m/s].
    pub cp: C,
    /// Density [kg/m³].
    pub rho: f64,
    /// 1/C_s² and 1/C_p² (complex), for the wave parameters of every G_zz evaluation.
    inv_cs2: C,
    inv_cp2: C,
}

impl Material {
    /// From real wave speeds [m/s], density [kg/m³] and loss factor η [-].
    pub fn new(cp: f64, cs: f64, rho: f64, eta: f64) -> Self {
        let f = C::new(1.0, eta).sqrt();
        let (cs, cp) = (f * cs, f * cp);
        Self { cs, cp, rho, inv_cs2: ONE / (cs * cs), inv_cp2: ONE / (cp * cp) }
    }
    /// Complex shear modulus G(1 + iη) [Pa].
    pub fn g(&self) -> C {
        self.cs * self.cs * self.rho
    }
}

/// Layers from the surface down over a halfspace or a rigid base.
#[derive(Debug, Clone, PartialEq)]
pub struct LayeredSoil {
    /// Finite layers: (thickness [m], material), surface first.
    pub layers: Vec<(f64, Material)>,
    /// The halfspace below the last layer; `None` for a rigid base.
    pub halfspace: Option<Material>,
}

impl LayeredSoil {
    /// From the scenario's soil description (already validated).
    pub fn from_scenario(soil: &[SoilLayer], base: SoilBase) -> Result<Self, ChainError> {
        let mut layers = Vec::new();
        let mut halfspace = None;
        for (i, l) in soil.iter().enumerate() {
            let m = Material::new(l.dilatational_wave_speed, l.shear_wave_speed, l.density, l.loss_factor);
            match (l.thickness, base) {
                (Some(h), _) => layers.push((h, m)),
                (None, SoilBase::Halfspace) if i + 1 == soil.len() => halfspace = Some(m),
                _ => return Err(ChainError::stage("ground", format!("soil[{i}].thickness: missing for a layer above the base"))),
            }
        }
        if base == SoilBase::Halfspace && halfspace.is_none() {
            return Err(ChainError::stage("ground", "soil: the last layer must be the halfspace (thickness null)"));
        }
        if layers.is_empty() && halfspace.is_none() {
            return Err(ChainError::stage("ground", "soil: no layers"));
        }
        Ok(Self { layers, halfspace })
    }

    /// A homogeneous halfspace.
    pub fn halfspace(m: Material) -> Self {
        Self { layers: Vec::new(), halfspace: Some(m) }
    }

    /// Lowest real shear wave speed of all materials [m/s].
    pub fn min_shear_speed(&self) -> f64 {
        self.materials().map(|m| m.cs.re).fold(f64::INFINITY, f64::min)
    }

    /// Highest real shear wave speed [m/s].
    pub fn max_shear_speed(&self) -> f64 {
        self.materials().map(|m| m.cs.re).fold(0.0, f64::max)
    }

    /// Highest real dilatational wave speed [m/s].
    pub fn max_p_speed(&self) -> f64 {
        self.materials().map(|m| m.cp.re).fold(0.0, f64::max)
    }

    /// Smallest loss factor of all materials [-] (from Im(C²)/Re(C²)).
    pub fn min_loss_factor(&self) -> f64 {
        self.materials().map(|m| (m.cs * m.cs).im / (m.cs * m.cs).re).fold(f64::INFINITY, f64::min)
    }

    fn materials(&self) -> impl Iterator<Item = &Material> {
        self.layers.iter().map(|(_, m)| m).chain(self.halfspace.iter())
    }

    /// Vertical surface compliance G_zz(k, ω) [m/Pa · m²] = [m³/N]: the double-Fourier-domain surface
    /// displacement per unit vertical traction, k ≥ 0 [rad/m], ω ≥ 0 [rad/s]. `None` where the
    /// problem is singular (k = 0 and ω = 0 on a halfspace).
    pub fn gzz(&self, k: f64, omega: f64) -> Option<C> {
        let k = k.abs();
        let omega = omega.abs();
        let k = if k < 1e-9 * omega / self.min_shear_speed() { 0.0 } else { k };
        let mut below: Option<Matrix2> = self.halfspace.as_ref().map(|m| halfspace_stiffness(m, k, omega));
        for (h, m) in self.layers.iter().rev() {
            let (k11, k12, k22) = layer_stiffness(m, *h, k, omega)?;
            below = Some(match below {
                None => k11,
                Some(kb) => {
                    let inv = (k22 + kb).inverse()?;
                    k11 - k12 * inv * k12.transpose()
                }
            });
        }
        let ks = below?;
        let d = ks.det();
        let g = ks[0][0] / d;
        (g.is_finite() && !is_zero(d)).then_some(g)
    }
}

/// z == 0 exactly (what `z.norm() == 0.0` tests, without the hypot).
#[inline]
fn is_zero(z: C) -> bool {
    z.re == 0.0 && z.im == 0.0
}

/// Principal-branch root with Re ≥ 0, algebraically (one real root of |z| and one of (|z| ± Re z)/2,
/// instead of the polar form's hypot, atan2 and sin_cos: this runs in every G_zz evaluation).
#[inline]
fn root_re_pos(z: C) -> C {
    let mut r = (z.re * z.re + z.im * z.im).sqrt();
    if !r.is_finite() || r < f64::MIN_POSITIVE {
        r = z.norm();
    }
    if r == 0.0 {
        return C::new(0.0, 0.0);
    }
    let t = (0.5 * (r + z.re.abs())).sqrt();
    if z.re >= 0.0 {
        C::new(t, z.im / (2.0 * t))
    } else {
        C::new(z.im.abs() / (2.0 * t), t.copysign(z.im))
    }
}

/// x = ω²/(k²C²) for each wave type, and the (p, s) of Kausel's notation.
struct Waves {
    xp: C,
    xs: C,
    p: C,
    s: C,
    /// 1 − p s, from its exact expansion (accurate when x → 0).
    one_m_ps: C,
}

fn waves(m: &Material, k: f64, omega: f64) -> Waves {
    let w2k2 = omega * omega / (k * k);
    let xp = m.inv_cp2 * w2k2;
    let xs = m.inv_cs2 * w2k2;
    let p = root_re_pos(ONE - xp);
    let s = root_re_pos(ONE - xs);
    let one_m_ps = (xp + xs - xp * xs) / (ONE + p * s);
    Waves { xp, xs, p, s, one_m_ps }
}

/// 2×2 halfspace stiffness at its surface (Kausel §4.2 and the special cases of StiffElement).
fn halfspace_stiffness(m: &Material, k: f64, omega: f64) -> Matrix2 {
    let g = m.g();
    if k == 0.0 {
        let f = I * omega * m.rho;
        return Matrix2::new(f * m.cs, ZERO, ZERO, f * m.cp);
    }
    if omega == 0.0 {
        let a2 = (m.cs / m.cp).powi(2);
        let f = g * (2.0 * k) / (ONE + a2);
        return Matrix2::new(f, f * a2, f * a2, f);
    }
    let w = waves(m, k, omega);
    // (1 − s²) / (2 (1 − ps)) with 1 − s² = x_s exactly.
    let r = w.xs / (w.one_m_ps * 2.0);
    let f = g * (2.0 * k);
    Matrix2::new(f * r * w.p, f * (ONE - r), f * (ONE - r), f * r * w.s)
}

/// sinh(z) accurate for small |z|.
fn sinh_small(z: C) -> C {
    if z.norm_sqr() < 0.01 {
        let z2 = z * z;
        z * (ONE + z2 / 6.0 * (ONE + z2 / 20.0 * (ONE + z2 / 42.0 * (ONE + z2 / 72.0))))
    } else {
        z.sinh()
    }
}

/// Blocks K11 (top–top), K12 (top–bottom) and K22 (bottom–bottom) of a layer of thickness h.
fn layer_stiffness(m: &Material, h: f64, k: f64, omega: f64) -> Option<(Matrix2, Matrix2, Matrix2)> {
    let g = m.g();
    if k == 0.0 {
        if omega == 0.0 {
            // Static k = 0: a uniaxial column.
            let a = g / h;
            let b = a * (m.cp / m.cs).powi(2);
            return Some((Matrix2::new(a, ZERO, ZERO, b), Matrix2::new(-a, ZERO, ZERO, -b), Matrix2::new(a, ZERO, ZERO, b)));
        }
        let (cot_s, csc_s) = cot_csc(C::new(omega * h, 0.0) / m.cs);
        let (cot_p, csc_p) = cot_csc(C::new(omega * h, 0.0) / m.cp);
        let f = omega * m.rho;
        let k11 = Matrix2::new(m.cs * cot_s * f, ZERO, ZERO, m.cp * cot_p * f);
        let k12 = Matrix2::new(-m.cs * csc_s * f, ZERO, ZERO, -m.cp * csc_p * f);
        return Some((k11, k12, k11));
    }
    if omega == 0.0 {
        return Some(layer_static(m, h, k));
    }
    let w = waves(m, k, omega);
    let (p, s) = (w.p, w.s);
    let ps = p * s;
    let kph = p * (k * h);
    let ksh = s * (k * h);
    // Exponential scale of everything: e^{-(a_p + a_s)} with a = Re(k h p), Re(k h s) ≥ 0.
    let (ap, as_) = (kph.re.max(0.0), ksh.re.max(0.0));
    let half = -(ap + as_) / 2.0;
    let ep = (-ap).exp();
    let es = (-as_).exp();
    // δ = (k_p − k_s) h from the difference of squares (accurate when both are close).
    let delta = (w.xs - w.xp) * (k * h) / (p + s);
    let sum = (kph + ksh) / 2.0;
    // Two phases give all four: e^{i Im sum}, e^{i Im δ/2}, and their product and quotient
    // e^{i Im k_p h}, e^{i Im k_s h} (sin_cos is the costly part of this function, above all in wasm).
    let (sa, ca) = sum.im.sin_cos();
    let (sb, cb) = (delta.im / 2.0).sin_cos();
    let (phase_sum, phase_d) = (C::new(ca, sa), C::new(cb, sb));
    let (cp_, sp_) = scaled_cosh_sinh(phase_sum * phase_d, ep * ep);
    let (cs_, ss_) = scaled_cosh_sinh(phase_sum * phase_d.conj(), es * es);
    // e^{±δ/2 − (ap+as)/2}, both bounded.
    let (ea, eb) = (phase_d * (delta.re / 2.0 + half).exp(), phase_d.conj() * (-delta.re / 2.0 + half).exp());
    // sinh(δ/2) e^{-(ap+as)/2} and sinh/cosh((k_p + k_s)h/2) e^{-(ap+as)/2}: all bounded.
    let sh_d = if delta.norm_sqr() < 0.04 { sinh_small(delta / 2.0) * half.exp() } else { (ea - eb) / 2.0 };
    // e^{±sum − (ap+as)/2}: Re(sum) = (ap + as)/2 exactly (Re p, Re s ≥ 0), so e_plus is a pure
    // phase and e_minus = e^{−ap} e^{−as} times its conjugate.
    let e_plus = phase_sum;
    let e_minus = phase_sum.conj() * (ep * es);
    let ch_sum = (e_plus + e_minus) / 2.0;
    let sh_sum = (e_plus - e_minus) / 2.0;
    let sh2 = sh_d * sh_d; // e^{-(ap+as)} sinh²(δ/2)
    let spss = sp_ * ss_;
    let omps = w.one_m_ps;
    // D e^{-(ap+as)} = −4 e sinh²(δ/2) + ((1−ps)²/ps) Ŝp Ŝs
    let d = -sh2 * 4.0 + omps * omps / ps * spss;
    if is_zero(d) || !d.is_finite() {
        return None;
    }
    let s1 = g * k * w.xs; // kG(1 − s²)
    let s2 = g * k * (ONE + ONE - w.xs); // kG(1 + s²)
    let sinh_delta_e = sh_d * ((ea + eb) / 2.0) * 2.0; // e^{-(ap+as)} sinh(δ)
    // Ĉp Ŝs − ps Ŝp Ĉs = −e sinh δ + (1 − ps) Ŝp Ĉs
    let n11 = -sinh_delta_e + omps * sp_ * cs_;
    // Ŝp Ĉs − ps Ĉp Ŝs = e sinh δ + (1 − ps) Ĉp Ŝs
    let n22 = sinh_delta_e + omps * cp_ * ss_;
    // e − Ĉp Ĉs + ps Ŝp Ŝs = −2 e sinh²(δ/2) − (1 − ps) Ŝp Ŝs
    let n12 = -sh2 * 2.0 - omps * spss;
    let f = s1 / d;
    let (inv_s, inv_p) = (ONE / s, ONE / p);
    let k11 = f * n11 * inv_s;
    let k22 = f * n22 * inv_p;
    let k12 = f * n12 + s2;
    // Ŝp e_s − Ŝs e_p = 2 cosh(Σ) sinh(δ/2) e; Ĉp e_s − Ĉs e_p = 2 sinh(Σ) sinh(δ/2) e
    let dsh = ch_sum * sh_d * 2.0;
    let dch = sh_sum * sh_d * 2.0;
    let a11 = (dsh - omps * sp_ * es) * inv_s; // (ps Ŝp e_s − Ŝs e_p)/s
    let a22 = (-dsh - omps * ss_ * ep) * inv_p; // (ps Ŝs e_p − Ŝp e_s)/p
    let k12m = Matrix2::new(f * a11, f * dch, -f * dch, f * a22);
    let top = Matrix2::new(k11, k12, k12, k22);
    let bottom = Matrix2::new(k11, -k12, -k12, k22);
    let all_finite = [k11, k12, k22, a11, a22, dch].iter().all(|z| z.is_finite());
    all_finite.then_some((top, k12m, bottom))
}

/// (cosh z e^{-Re z}, sinh z e^{-Re z}) for Re z ≥ 0, given e^{i Im z} and e2 = e^{−2 Re z}.
fn scaled_cosh_sinh(phase: C, e2: f64) -> (C, C) {
    let (sn, cs) = (phase.im, phase.re);
    let ch = C::new((1.0 + e2) * cs, (1.0 - e2) * sn) / 2.0;
    let sh = C::new((1.0 - e2) * cs, (1.0 + e2) * sn) / 2.0;
    (ch, sh)
}

/// (cot z, csc z) without overflow for large |Im z|.
fn cot_csc(z: C) -> (C, C) {
    if z.im >= 0.0 {
        let q = (I * z * 2.0).exp(); // |q| ≤ 1
        let den = q - ONE;
        (I * (q + ONE) / den, I * 2.0 * (I * z).exp() / den)
    } else {
        let q = (-I * z * 2.0).exp();
        let den = ONE - q;
        (I * (ONE + q) / den, I * 2.0 * (-I * z).exp() / den)
    }
}

/// Static layer (ω = 0, k > 0), after Kausel's StiffElement.
fn layer_static(m: &Material, h: f64, k: f64) -> (Matrix2, Matrix2, Matrix2) {
    let g = m.g();
    let a2 = (m.cs / m.cp).powi(2);
    let kh = k * h;
    let e = (-kh).exp();
    let e2 = e * e;
    let ch = (1.0 + e2) / 2.0; // cosh(kh) e^{-kh}
    let sh = (1.0 - e2) / 2.0;
    let opa = ONE + a2;
    let oma = ONE - a2;
    let d = opa * opa * (sh * sh) - oma * oma * (kh * kh * e2);
    let f = g * (2.0 * k);
    let t11 = (opa * (ch * sh) - oma * (kh * e2)) / d;
    let t12 = -opa * (sh * sh) / d + ONE;
    let t22 = (opa * (ch * sh) + oma * (kh * e2)) / d;
    let k11 = Matrix2::new(t11, t12, t12, t22) * f;
    let k22 = Matrix2::new(t11, -t12, -t12, t22) * f;
    let b11 = (oma * (kh * ch * e) - opa * (sh * e)) / d;
    let b12 = oma * (kh * sh * e) / d;
    let b22 = -(oma * (kh * ch * e) + opa * (sh * e)) / d;
    let k12 = Matrix2::new(b11, b12, -b12, b22) * f;
    (k11, k12, k22)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: C, b: C) -> f64 {
        (a - b).norm() / b.norm()
    }

    fn stiff() -> Material {
        Material::new(1350.0, 660.0, 2000.0, 0.1)
    }

    #[test]
    fn static_layer_on_halfspace_matches_dynamic_limit() {
        let soil = LayeredSoil { layers: vec![(1.0, Material::new(420.0, 190.0, 1800.0, 0.1))], halfspace: Some(stiff()) };
        for k in [0.01, 0.5, 3.0, 40.0] {
            let s = soil.gzz(k, 0.0).unwrap();
            let d = soil.gzz(k, 1e-5 * k * 190.0).unwrap();
            assert!(rel(d, s) < 1e-6, "k={k}: {d} vs {s}");
        }
    }

    #[test]
    fn thick_layers_and_high_wavenumbers_do_not_overflow() {
        let soil = LayeredSoil {
            layers: vec![(200.0, Material::new(420.0, 190.0, 1800.0, 0.1)), (150.0, stiff())],
            halfspace: Some(stiff()),
        };
        let omega = 2.0 * std::f64::consts::PI * 1000.0;
        for k in [1e-3, 1.0, 33.0, 1e3, 1e5] {
            let g = soil.gzz(k, omega).unwrap();
            assert!(g.is_finite() && g.norm() > 0.0, "k={k}: {g}");
        }
        // k ≫ ω/C: the top layer acts as a halfspace, quasi-statically.
        let top = LayeredSoil::halfspace(Material::new(420.0, 190.0, 1800.0, 0.1));
        let k = 1e5;
        assert!(rel(soil.gzz(k, omega).unwrap(), top.gzz(k, omega).unwrap()) < 1e-12);
    }

    /// Static plane-strain surface compliance by an independent route: the first-order ODE of
    /// u_x = U sin kx, u_z = W cos kx, τ_xz = T sin kx, σ_zz = S cos kx (z down),
    ///   U' = T/G + kW,  W' = (S − λkU)/M,  T' = k²(M − λ²/M) U + (kλ/M) S,  S' = −kT  (M = λ + 2G),
    /// integrated by RK4 from a rigid base far below (20/k under the last interface, where the
    /// halfspace's field has decayed by e^{−20}) up to the surface, where T = 0 and S = −1 (a unit
    /// downward traction). Returns W(0) [m³/N].
    fn static_compliance_by_ode(layers: &[(f64, Material)], halfspace: &Material, k: f64) -> C {
        type Y = [C; 4];
        let deriv = |m: &Material, y: &Y| -> Y {
            let g = m.g();
            let mm = m.cp * m.cp * m.rho;
            let lam = mm - g * 2.0;
            [y[2] / g + y[1] * k, (y[3] - lam * k * y[0]) / mm, (mm - lam * lam / mm) * (k * k) * y[0] + lam * k / mm * y[3], -y[2] * k]
        };
        let step = |m: &Material, y: &Y, h: f64| -> Y {
            let add = |a: &Y, b: &Y, s: f64| -> Y { [a[0] + b[0] * s, a[1] + b[1] * s, a[2] + b[2] * s, a[3] + b[3] * s] };
            let k1 = deriv(m, y);
            let k2 = deriv(m, &add(y, &k1, h / 2.0));
            let k3 = deriv(m, &add(y, &k2, h / 2.0));
            let k4 = deriv(m, &add(y, &k3, h));
            let mut out = *y;
            for i in 0..4 {
                out[i] += (k1[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]) * (h / 6.0);
            }
            out
        };
        let propagate = |m: &Material, y: &mut Y, thickness: f64| {
            let n = ((thickness * k / 0.005).ceil() as usize).max(4);
            let h = -thickness / n as f64; // upwards
            for _ in 0..n {
                *y = step(m, y, h);
            }
        };
        let mut sols: [Y; 2] = [[C::default(), C::default(), ONE, C::default()], [C::default(), C::default(), C::default(), ONE]];
        for y in sols.iter_mut() {
            propagate(halfspace, y, 20.0 / k);
            for (h, m) in layers.iter().rev() {
                propagate(m, y, *h);
            }
        }
        // a y1 + b y2 with T(0) = 0, S(0) = −1.
        let [y1, y2] = sols;
        let det = y1[2] * y2[3] - y2[2] * y1[3];
        let a = y2[2] / det;
        let b = -y1[2] / det;
        a * y1[1] + b * y2[1]
    }

    #[test]
    fn static_layered_compliance_matches_an_independent_ode_solution() {
        let top = Material::new(420.0, 190.0, 1800.0, 0.1);
        let hs = stiff();
        // The ODE route on a homogeneous halfspace is Boussinesq's (1 − ν)/(G k).
        let nu = SoilLayer::seed_halfspace().poisson_ratio();
        for k in [0.05, 1.0, 8.0] {
            let want = (1.0 - nu) / (hs.g() * k);
            let got = static_compliance_by_ode(&[], &hs, k);
            assert!(rel(got, want) < 1e-8, "halfspace k={k}: {got} vs {want}");
        }
        // The seed soil, and a three-layer soil, against the stiffness-matrix assembly.
        let mid = Material::new(800.0, 350.0, 1900.0, 0.05);
        for layers in [vec![(1.0, top)], vec![(1.0, top), (2.5, mid)]] {
            let soil = LayeredSoil { layers: layers.clone(), halfspace: Some(hs) };
            for k in [0.02, 0.3, 1.0, 2.5, 6.0, 20.0] {
                let want = static_compliance_by_ode(&layers, &hs, k);
                let got = soil.gzz(k, 0.0).unwrap();
                assert!(rel(got, want) < 1e-8, "{} layers, k={k}: {got} vs ODE {want}", layers.len());
            }
        }
    }
}
