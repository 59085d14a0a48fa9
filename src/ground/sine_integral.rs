//! The sine and cosine integrals in the one entire combination the strip's across-track mean
//! needs (`strip::ReceiverWeights::band`):
//!   Q(x) = ∫_0^x (e^{it} − 1)/t dt = −Cin(x) + i Si(x) = Ci(x) − γ_E − ln x + i Si(x),
//! by its power series Σ_{k≥1} (ix)^k/(k·k!) for x ≤ 4, from E1(ix) = −Ci(x) + i(Si(x) − π/2) by the
//! continued fraction of Press et al., Numerical Recipes §6.9 (`cisi`) for 4 < x < 40, and by E1's
//! asymptotic series (e^{−ix}/(ix)) Σ n! (i/x)^n (Abramowitz & Stegun 5.1.51) beyond, truncated at its
//! smallest term (≈ √(2πx) e^{−x} < 1e-16 from x = 40); all to ≈ 1e-15.
//! Those are the reference; [`q_with`] evaluates the same to ≈ 1e-15 faster (a footprint's mean
//! needs a few thousand Q per frequency): the series by Horner in x² with its coefficients
//! tabulated, and e^{ix}E1(ix), smooth and slowly varying, by Chebyshev interpolation on
//! geometric pieces of [4, 5200] made once from the reference (the singularity at x = 0 lies 17
//! half-widths from each piece, so 11 nodes leave ≈ 1e-17).

use num_complex::Complex64;
use std::f64::consts::FRAC_PI_2;
use std::sync::OnceLock;

type C = Complex64;

/// Euler–Mascheroni constant γ_E.
const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// Where the series hands over to the continued fraction, and that to the asymptotic series.
const SERIES_END: f64 = 4.0;
const ASYMPTOTIC_FROM: f64 = 40.0;

/// Chebyshev pieces of e^{ix}E1(ix): [4 r^j, 4 r^{j+1}] for j < PIECES, NODES nodes each; the
/// asymptotic series beyond their end (≈ 4 terms there).
const PIECE_RATIO: f64 = 1.125;
const PIECES: usize = 61;
const NODES: usize = 11;
/// Terms of the series in x² (k ≤ 34: < 1e-18 for x ≤ 4).
const SERIES_TERMS: usize = 17;

struct Tables {
    /// Σ_m re[m] z^m (z = x², m ≥ 1 at index m − 1) and x Σ_m im[m] z^m (m ≥ 0) of the series.
    re: [f64; SERIES_TERMS],
    im: [f64; SERIES_TERMS],
    /// e^{ix}E1(ix) on each piece as a polynomial in u ∈ [−1, 1] (from its Chebyshev
    /// interpolant; Horner's one multiply-add per degree is half Clenshaw's latency).
    poly: Vec<[C; NODES]>,
    /// Each piece's start and 2/width (u = (x − start)·2/width − 1).
    affine: Vec<(f64, f64)>,
    ln_start: f64,
    ln_ratio: f64,
    end: f64,
}

fn tables() -> &'static Tables {
    static T: OnceLock<Tables> = OnceLock::new();
    T.get_or_init(|| {
        // 1/(k·k!) with the signs of i^k: k = 2m (real part), k = 2m + 1 (imaginary part).
        let (mut re, mut im) = ([0.0; SERIES_TERMS], [0.0; SERIES_TERMS]);
        let mut fact = 1.0;
        for k in 1..=(2 * SERIES_TERMS + 1) {
            fact *= k as f64;
            let (m, sign) = (k / 2, if (k / 2) % 2 == 0 { 1.0 } else { -1.0 });
            let c = sign / (k as f64 * fact);
            if k % 2 == 0 {
                re[m - 1] = c;
            } else if m < SERIES_TERMS {
                im[m] = c;
            }
        }
        let affine: Vec<(f64, f64)> = (0..PIECES).map(|j| SERIES_END * PIECE_RATIO.powi(j as i32)).map(|lo| (lo, 2.0 / (lo * (PIECE_RATIO - 1.0)))).collect();
        let u: Vec<f64> = (0..NODES).map(|n| (std::f64::consts::PI * (n as f64 + 0.5) / NODES as f64).cos()).collect();
        let cheb = affine
            .iter()
            .map(|&(lo, scale)| {
                // x = lo + (u + 1)/scale on the piece.
                let f: Vec<C> = u.iter().map(|&u| e_e1_reference(lo + (u + 1.0) / scale)).collect();
                let cheb: [C; NODES] = std::array::from_fn(|k| {
                    let sum: C = (0..NODES).map(|n| f[n] * (std::f64::consts::PI * k as f64 * (n as f64 + 0.5) / NODES as f64).cos()).sum();
                    sum * (if k == 0 { 1.0 } else { 2.0 } / NODES as f64)
                });
                monomial(&cheb)
            })
            .collect();
        Tables { re, im, poly: cheb, affine, ln_start: SERIES_END.ln(), ln_ratio: PIECE_RATIO.ln(), end: SERIES_END * PIECE_RATIO.powi(PIECES as i32) }
    })
}

/// The monomial coefficients (in u) of Σ_k c_k T_k(u): T_k's own coefficients are integers (exact).
fn monomial(c: &[C; NODES]) -> [C; NODES] {
    let mut out = [C::default(); NODES];
    let (mut prev, mut cur) = ([0.0; NODES], [0.0; NODES]);
    prev[0] = 1.0; // T_0
    cur[1] = 1.0; // T_1
    for (k, ck) in c.iter().enumerate() {
        let t = if k == 0 { prev } else { cur };
        for (o, &tm) in out.iter_mut().zip(&t) {
            *o += ck * tm;
        }
        if k >= 1 {
            // T_{k+1} = 2u T_k − T_{k−1}.
            let mut next = [0.0; NODES];
            for m in 0..NODES {
                next[m] = if m > 0 { 2.0 * cur[m - 1] } else { 0.0 } - prev[m];
            }
            (prev, cur) = (cur, next);
        }
    }
    out
}

/// e^{ix}E1(ix) by the reference: the continued fraction below 40, the asymptotic series beyond.
fn e_e1_reference(x: f64) -> C {
    if x < ASYMPTOTIC_FROM { continued_fraction(x) } else { asymptotic(x) }
}

/// Q(x) = ∫_0^x (e^{it} − 1)/t dt (odd in Si, even in Cin: Q(−x) = conj Q(x)).
pub fn q(x: f64) -> C {
    q_with(x, crate::signal::cis(x))
}

/// [`q`] with e^{ix} given (the caller has it).
pub fn q_with(x: f64, e_ix: C) -> C {
    q_with_ln(x, e_ix, x.abs().ln())
}

/// [`q_with`] with ln|x| given too (the caller has ln|ν| and ln γ of x = νγ; unused for |x| ≤ 4).
pub fn q_with_ln(x: f64, e_ix: C, ln_abs_x: f64) -> C {
    let a = x.abs();
    let e = if x < 0.0 { e_ix.conj() } else { e_ix };
    let t = tables();
    let v = if a <= SERIES_END {
        let z = a * a;
        let (mut re, mut im) = (0.0, 0.0);
        for m in (0..SERIES_TERMS).rev() {
            re = re * z + t.re[m];
            im = im * z + t.im[m];
        }
        C::new(re * z, im * a)
    } else {
        let ln_a = ln_abs_x;
        let e_e1 = if a < t.end {
            let j = (((ln_a - t.ln_start) / t.ln_ratio) as usize).min(PIECES - 1);
            // u ∈ [−1, 1] on the piece.
            let (c, (lo, scale)) = (&t.poly[j], t.affine[j]);
            let u = (a - lo) * scale - 1.0;
            let (mut re, mut im) = (0.0, 0.0);
            for k in (0..NODES).rev() {
                re = re * u + c[k].re;
                im = im * u + c[k].im;
            }
            C::new(re, im)
        } else {
            asymptotic(a)
        };
        from_e1_ln(ln_a, e_e1, e)
    };
    if x < 0.0 { v.conj() } else { v }
}

/// [`q`] by the reference branches (the tables' source and check).
pub fn q_reference(x: f64) -> C {
    let a = x.abs();
    let e = crate::signal::cis(a);
    let v = if a <= SERIES_END { series(a) } else { from_e1(a, e_e1_reference(a), e) };
    if x < 0.0 { v.conj() } else { v }
}

/// Σ_{k≥1} (ix)^k/(k·k!) in real arithmetic (even k real, odd k imaginary, signs alternating):
/// 34 terms leave < 1e-16 for x ≤ 4 (4^34/34! < 1e-18).
fn series(x: f64) -> C {
    let (mut re, mut im, mut t) = (0.0, 0.0, 1.0); // t = x^k/k!
    for k in 1..=34u32 {
        t *= x / f64::from(k);
        let add = t / f64::from(k);
        match k % 4 {
            1 => im += add,
            2 => re -= add,
            3 => im -= add,
            _ => re += add,
        }
    }
    C::new(re, im)
}

/// e^{ix} E1(ix) by the modified Lentz continued fraction (x > 2).
fn continued_fraction(x: f64) -> C {
    let mut b = C::new(1.0, x);
    let mut c = C::new(1e300, 0.0);
    let mut d = b.inv();
    let mut h = d;
    for i in 2..200 {
        let a = -((i - 1) as f64).powi(2);
        b += 2.0;
        d = (d * a + b).inv();
        c = b + c.inv() * a;
        let del = c * d;
        h *= del;
        if (del.re - 1.0).abs() + del.im.abs() < 1e-16 {
            break;
        }
    }
    h
}

/// e^{ix} E1(ix) ≈ (1/(ix)) Σ_{n=0}^{N} n! (i/x)^n, up to the smallest term (x ≥ 40).
fn asymptotic(x: f64) -> C {
    let (mut re, mut im, mut t) = (1.0, 0.0, 1.0); // t = n!/x^n
    for n in 1..(x as u32) {
        let next = t * f64::from(n) / x;
        if next >= t || next < 1e-17 {
            break;
        }
        t = next;
        match n % 4 {
            1 => im += t,
            2 => re -= t,
            3 => im -= t,
            _ => re += t,
        }
    }
    // (re + i im)/(ix) = (im − i re)/x
    C::new(im / x, -re / x)
}

/// Q from e^{ix} E1(ix) and e^{ix}: Ci = −Re E1, Si = π/2 + Im E1.
fn from_e1(x: f64, e_e1: C, e_ix: C) -> C {
    from_e1_ln(x.ln(), e_e1, e_ix)
}

fn from_e1_ln(ln_x: f64, e_e1: C, e_ix: C) -> C {
    let e1 = e_e1 * e_ix.conj();
    let (ci, si) = (-e1.re, FRAC_PI_2 + e1.im);
    C::new(ci - EULER_GAMMA - ln_x, si)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Si and Ci against Abramowitz & Stegun Table 5.1 (15 digits given there for x = 1, 5, 10).
    #[test]
    fn si_and_ci_match_the_tables() {
        for (x, si, ci) in [(1.0, 0.946_083_070_367_183, 0.337_403_922_900_968), (5.0, 1.549_931_244_944_674, -0.190_029_749_656_644), (10.0, 1.658_347_594_218_874, -0.045_456_433_004_455)] {
            let v = q(x);
            let got_ci = v.re + EULER_GAMMA + f64::ln(x);
            assert!((v.im - si).abs() < 2e-15, "Si({x}) = {} against {si}", v.im);
            assert!((got_ci - ci).abs() < 2e-15, "Ci({x}) = {got_ci} against {ci}");
        }
    }

    /// The three branches agree where they meet, and Q′(x) = (e^{ix} − 1)/x (central differences).
    #[test]
    fn the_branches_agree_and_the_derivative_is_the_integrand() {
        let cf = |x: f64| from_e1(x, continued_fraction(x), C::new(x.cos(), x.sin()));
        for x in [2.5, 3.0, 4.0, 6.0] {
            assert!((series(x) - cf(x)).norm() < 1e-14, "{x}: {} vs {}", series(x), cf(x));
        }
        for x in [40.0, 55.0, 120.0] {
            let asy = from_e1(x, asymptotic(x), C::new(x.cos(), x.sin()));
            assert!((asy - cf(x)).norm() < 1e-14, "{x}: {asy} vs {}", cf(x));
        }
        for x in [0.01f64, 0.7, 3.9, 4.1, 17.0, 39.9, 40.1, 250.0, 3000.0] {
            let h = 1e-4 * x.clamp(1.0, 10.0);
            let fd = (q(x + h) - q(x - h)) / (2.0 * h);
            let want = (C::new(0.0, x).exp() - 1.0) / x;
            assert!((fd - want).norm() < 1e-7, "{x}: {fd} vs {want}");
        }
        assert_eq!(q(0.0), C::default());
        assert_eq!(q(-2.0), q(2.0).conj());
    }

    /// The fast evaluation is the reference's (series, continued fraction, asymptotic series) on a
    /// fine sweep over 0 … 6000, through every piece and across every hand-over.
    #[test]
    fn the_fast_q_is_the_reference() {
        let mut worst = (0.0f64, 0.0);
        for i in 0..=40000 {
            let x = if i <= 30000 { 1e-4 + 0.01 * i as f64 } else { 300.0 * 1.0003f64.powi(i - 30000) };
            let d = (q(x) - q_reference(x)).norm();
            if d > worst.0 {
                worst = (d, x);
            }
        }
        assert!(worst.0 < 2e-15, "largest difference {:.2e} at x = {}", worst.0, worst.1);
    }
}
