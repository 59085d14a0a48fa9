//! Random numbers and sampling designs for uncertainty studies.
//!
//! The generator is xoshiro256** (Blackman & Vigna 2018) seeded through SplitMix64, from the
//! `rand_xoshiro` crate (`SeedableRng::seed_from_u64`, the seeding the authors recommend): integer
//! arithmetic only, so a seed gives the same stream natively and in WASM. [`Rng`] is the project's
//! one generator (studies, validation fixtures, fuzz tests). The distributions' quantile functions
//! use `libm` (one implementation of `ln`/`exp` on every target) so that the sampled values, not
//! only the uniform numbers, are the same everywhere.

use rand_xoshiro::rand_core::{Rng as _, SeedableRng};
use rand_xoshiro::Xoshiro256StarStar;
use std::fmt;

/// xoshiro256**, seeded by SplitMix64 from one `u64`.
#[derive(Debug, Clone)]
pub struct Rng(Xoshiro256StarStar);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(Xoshiro256StarStar::seed_from_u64(seed))
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform on [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform integer in [0, n) without modulo bias (rejection); 0 for n = 0.
    pub fn below(&mut self, n: u64) -> u64 {
        if n <= 1 {
            return 0;
        }
        let zone = u64::MAX - (u64::MAX % n);
        loop {
            let x = self.next_u64();
            if x < zone {
                return x % n;
            }
        }
    }
}

/// `n` points of a Latin hypercube in [0, 1)^k: in every column each of the `n` equal strata holds
/// exactly one point, at a uniform position inside it; the strata are paired at random (McKay,
/// Beckman & Conover 1979). Rows are samples.
pub fn latin_hypercube(n: usize, k: usize, rng: &mut Rng) -> Vec<Vec<f64>> {
    let mut rows = vec![vec![0.0; k]; n];
    for j in 0..k {
        let mut strata: Vec<usize> = (0..n).collect();
        // Fisher–Yates.
        for i in (1..n).rev() {
            let r = rng.below(i as u64 + 1) as usize;
            strata.swap(i, r);
        }
        for (row, s) in rows.iter_mut().zip(strata) {
            row[j] = (s as f64 + rng.uniform()) / n as f64;
        }
    }
    rows
}

/// The standard normal quantile Φ⁻¹(p) for p in (0, 1): Acklam's rational approximation (relative
/// error < 1.2e-9) refined by one Halley step on Φ, which brings it to ~1e-15.
pub fn normal_quantile(p: f64) -> f64 {
    if !(p > 0.0 && p < 1.0) {
        return if p <= 0.0 { f64::NEG_INFINITY } else if p >= 1.0 { f64::INFINITY } else { f64::NAN };
    }
    const A: [f64; 6] = [-3.969683028665376e1, 2.209460984245205e2, -2.759285104469687e2, 1.383577518672690e2, -3.066479806614716e1, 2.506628277459239];
    const B: [f64; 5] = [-5.447609879822406e1, 1.615858368580409e2, -1.556989798598866e2, 6.680131188771972e1, -1.328068155288572e1];
    const C: [f64; 6] = [-7.784894002430293e-3, -3.223964580411365e-1, -2.400758277161838, -2.549732539343734, 4.374664141464968, 2.938163982698783];
    const D: [f64; 4] = [7.784695709041462e-3, 3.224671290700398e-1, 2.445134137142996, 3.754408661907416];
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5]) / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    const P_LOW: f64 = 0.02425;
    let x = if p < P_LOW {
        tail(libm::sqrt(-2.0 * libm::log(p)))
    } else if p > 1.0 - P_LOW {
        -tail(libm::sqrt(-2.0 * libm::log(1.0 - p)))
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    };
    // Halley: e = Φ(x) − p, u = e √(2π) e^{x²/2}.
    let e = 0.5 * libm::erfc(-x / std::f64::consts::SQRT_2) - p;
    let u = e * libm::sqrt(2.0 * std::f64::consts::PI) * libm::exp(x * x / 2.0);
    x - u / (1.0 + x * u / 2.0)
}

/// The sample quantile of `sorted` (ascending, finite) at probability `p` in [0, 1]: linear
/// interpolation between order statistics, Hyndman & Fan's type 7 (R's and NumPy's default):
/// h = (n − 1) p, Q = x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋+1 − x_⌊h⌋). NaN for an empty sample.
pub fn quantile_type7(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// A distribution of one input, as given on the command line (`uniform:A:B`, `normal:MEAN:SD`,
/// `lognormal:MEDIAN:FACTOR`, `choice:V1,V2,..`). Numbers are SI, as in scenario files.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform on [low, high].
    Uniform { low: f64, high: f64 },
    /// Normal with this mean and standard deviation (sd = 0: the mean itself).
    Normal { mean: f64, sd: f64 },
    /// ln X normal with median `median` and geometric standard deviation `factor` (≥ 1): about
    /// 68 % of the values lie within [median/factor, median·factor], 90 % within factor^±1.645.
    Lognormal { median: f64, factor: f64 },
    /// One of the values (numbers or names), each with the same probability.
    Choice { values: Vec<String> },
}

/// A value drawn for one input: a number, or one of a choice's values (as text).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
pub enum Drawn {
    Number(f64),
    Text(String),
}

impl Drawn {
    /// The value as `Scenario::with_field` reads it (numbers round-trip exactly).
    pub fn field_text(&self) -> String {
        match self {
            Drawn::Number(v) => format!("{v:?}"),
            Drawn::Text(t) => t.clone(),
        }
    }
}

impl Distribution {
    /// Parses `uniform:A:B`, `normal:MEAN:SD`, `lognormal:MEDIAN:FACTOR` or `choice:V1,V2,..`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (kind, args) = text.trim().split_once(':').ok_or("expected KIND:ARGS (uniform:A:B, normal:MEAN:SD, lognormal:MEDIAN:FACTOR or choice:V1,V2,..)")?;
        let numbers = |n: usize| -> Result<Vec<f64>, String> {
            let parts: Vec<&str> = args.split(':').map(str::trim).collect();
            if parts.len() != n {
                return Err(format!("{kind} takes {n} numbers separated by `:`"));
            }
            parts
                .iter()
                .map(|p| p.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| format!("`{p}` is not a finite number")))
                .collect()
        };
        let d = match kind.trim() {
            "uniform" => {
                let v = numbers(2)?;
                Distribution::Uniform { low: v[0], high: v[1] }
            }
            "normal" => {
                let v = numbers(2)?;
                Distribution::Normal { mean: v[0], sd: v[1] }
            }
            "lognormal" => {
                let v = numbers(2)?;
                Distribution::Lognormal { median: v[0], factor: v[1] }
            }
            "choice" => Distribution::Choice { values: args.split(',').map(|v| v.trim().to_string()).filter(|v| !v.is_empty()).collect() },
            other => return Err(format!("unknown distribution `{other}` (uniform, normal, lognormal or choice)")),
        };
        d.check()?;
        Ok(d)
    }

    /// Why the parameters do not define a distribution, if they do not.
    pub fn check(&self) -> Result<(), String> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        match self {
            Distribution::Uniform { low, high } if !finite(&[*low, *high]) || low > high => Err("uniform:A:B needs finite A ≤ B".into()),
            Distribution::Normal { mean, sd } if !finite(&[*mean, *sd]) || *sd < 0.0 => Err("normal:MEAN:SD needs a finite mean and SD ≥ 0".into()),
            Distribution::Lognormal { median, factor } if !finite(&[*median, *factor]) || !(*median > 0.0) || !(*factor >= 1.0) => {
                Err("lognormal:MEDIAN:FACTOR needs MEDIAN > 0 and FACTOR ≥ 1".into())
            }
            Distribution::Choice { values } if values.is_empty() => Err("choice needs at least one value".into()),
            Distribution::Choice { values } if values.len() > 1000 => Err("choice takes at most 1000 values".into()),
            _ => Ok(()),
        }
    }

    /// The value at probability `u` in [0, 1) (the inverse of the distribution function).
    pub fn quantile(&self, u: f64) -> Drawn {
        match self {
            Distribution::Uniform { low, high } => Drawn::Number(low + (high - low) * u),
            // sd = 0 returns the mean itself (no 0 × ∞ at u = 0).
            Distribution::Normal { mean, sd } => Drawn::Number(if *sd == 0.0 { *mean } else { mean + sd * normal_quantile(u) }),
            Distribution::Lognormal { median, factor } => {
                Drawn::Number(if *factor == 1.0 { *median } else { median * libm::exp(libm::log(*factor) * normal_quantile(u)) })
            }
            Distribution::Choice { values } => {
                let i = ((u * values.len() as f64) as usize).min(values.len() - 1);
                Drawn::Text(values[i].clone())
            }
        }
    }
}

impl fmt::Display for Distribution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Distribution::Uniform { low, high } => write!(f, "uniform:{low:?}:{high:?}"),
            Distribution::Normal { mean, sd } => write!(f, "normal:{mean:?}:{sd:?}"),
            Distribution::Lognormal { median, factor } => write!(f, "lognormal:{median:?}:{factor:?}"),
            Distribution::Choice { values } => write!(f, "choice:{}", values.join(",")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first outputs of xoshiro256** for the states SplitMix64 makes from seeds 0, 42 and 2024:
    /// the authors' C code (splitmix64.c, xoshiro256starstar.c, compiled with gcc 12), which the
    /// hand-written generator this crate used before `rand_xoshiro` also gave, so seeds keep their
    /// studies.
    #[test]
    fn the_generator_matches_the_reference_c_code() {
        for (seed, want) in [
            (0, [0x99EC_5F36_CB75_F2B4, 0xBF6E_1F78_4956_452A, 0x1A5F_849D_4933_E6E0, 0x6AA5_94F1_262D_2D2C]),
            (42, [0x1578_0B2E_0C2E_C716, 0x6104_D986_6D11_3A7E, 0xAE17_5332_39E4_99A1, 0xECB8_AD47_03B3_60A1]),
            (2024, [0x0E48_715A_13D7_772E, 0xC837_F3EE_8A7A_1065, 0x1272_314B_15EE_5001, 0x28E3_23A6_ABE2_A46B]),
        ] {
            let mut r = Rng::new(seed);
            assert_eq!([(); 4].map(|_| r.next_u64()), want, "seed {seed}");
        }
    }

    #[test]
    fn uniform_numbers_have_the_moments_of_u01() {
        let mut r = Rng::new(42);
        let n = 200_000;
        let x: Vec<f64> = (0..n).map(|_| r.uniform()).collect();
        assert!(x.iter().all(|v| (0.0..1.0).contains(v)));
        let mean = x.iter().sum::<f64>() / n as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
        // Standard errors: 1/√(12 n) = 6.5e-4 for the mean, ≈ 2e-4 for the variance.
        assert!((mean - 0.5).abs() < 3e-3, "{mean}");
        assert!((var - 1.0 / 12.0).abs() < 1e-3, "{var}");
        let mut counts = [0usize; 7];
        for _ in 0..70_000 {
            counts[r.below(7) as usize] += 1;
        }
        // 10 000 expected per value, standard deviation ≈ 93.
        assert!(counts.iter().all(|c| (9_600..10_400).contains(c)), "{counts:?}");
    }

    #[test]
    fn a_latin_hypercube_has_one_point_per_stratum_in_every_column() {
        let mut r = Rng::new(7);
        let (n, k) = (37, 4);
        let rows = latin_hypercube(n, k, &mut r);
        for j in 0..k {
            let mut strata: Vec<usize> = rows.iter().map(|row| (row[j] * n as f64).floor() as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..n).collect::<Vec<_>>());
        }
        // Columns are paired at random, not in the same order.
        assert_ne!(rows.iter().map(|r| (r[0] * n as f64) as usize).collect::<Vec<_>>(), rows.iter().map(|r| (r[1] * n as f64) as usize).collect::<Vec<_>>());
    }

    #[test]
    fn the_normal_quantile_matches_tabulated_values() {
        // Φ⁻¹ to 16 digits (e.g. Abramowitz & Stegun 26.2; any table of the standard normal).
        for (p, x) in [
            (0.5, 0.0),
            (0.975, 1.959963984540054),
            (0.95, 1.6448536269514722),
            (0.05, -1.6448536269514722),
            (0.8413447460685429, 1.0),
            (0.001, -3.090232306167813),
            (1e-10, -6.361340902404056),
        ] {
            let q = normal_quantile(p);
            assert!((q - x).abs() < 2e-14 * x.abs().max(1.0), "Φ⁻¹({p}) = {q}, table {x}");
        }
        assert_eq!(normal_quantile(0.0), f64::NEG_INFINITY);
        assert!(normal_quantile(f64::NAN).is_nan());
    }

    #[test]
    fn type7_quantiles_interpolate_between_order_statistics() {
        let x = [1.0, 2.0, 4.0, 8.0, 16.0];
        // h = 4 p: p = 0.1 → h = 0.4 → 1 + 0.4·1; p = 0.5 → x_2; p = 0.95 → h = 3.8 → 8 + 0.8·8.
        assert_eq!(quantile_type7(&x, 0.0), 1.0);
        assert!((quantile_type7(&x, 0.1) - 1.4).abs() < 1e-15);
        assert_eq!(quantile_type7(&x, 0.5), 4.0);
        assert!((quantile_type7(&x, 0.95) - 14.4).abs() < 1e-14);
        assert_eq!(quantile_type7(&x, 1.0), 16.0);
        // NumPy: np.percentile([3, 1, 2, 10], [5, 50, 95]) = [1.15, 2.5, 8.95].
        let y = [1.0, 2.0, 3.0, 10.0];
        for (p, q) in [(0.05, 1.15), (0.5, 2.5), (0.95, 8.95)] {
            assert!((quantile_type7(&y, p) - q).abs() < 1e-12, "{p}: {}", quantile_type7(&y, p));
        }
        assert!(quantile_type7(&[], 0.5).is_nan());
        assert_eq!(quantile_type7(&[3.0], 0.95), 3.0);
    }

    #[test]
    fn distributions_parse_check_and_map_probabilities() {
        assert_eq!(Distribution::parse("uniform:-0.005:0.005").unwrap(), Distribution::Uniform { low: -0.005, high: 0.005 });
        assert_eq!(Distribution::parse("choice:a, b").unwrap(), Distribution::Choice { values: vec!["a".into(), "b".into()] });
        for bad in ["uniform:2:1", "normal:0:-1", "lognormal:0:2", "lognormal:1:0.5", "uniform:1", "poisson:3", "normal:x:1", "choice:", "uniform:0:inf", "42"] {
            assert!(Distribution::parse(bad).is_err(), "{bad}");
        }
        let u = Distribution::Uniform { low: 2.0, high: 4.0 };
        assert_eq!(u.quantile(0.25), Drawn::Number(2.5));
        let n = Distribution::Normal { mean: 10.0, sd: 2.0 };
        let Drawn::Number(v) = n.quantile(0.975) else { panic!() };
        assert!((v - (10.0 + 2.0 * 1.959963984540054)).abs() < 1e-12);
        let l = Distribution::Lognormal { median: 3.0, factor: 2.0 };
        assert_eq!(l.quantile(0.5), Drawn::Number(3.0));
        let Drawn::Number(v) = l.quantile(0.8413447460685429) else { panic!() };
        assert!((v - 6.0).abs() < 1e-12, "one geometric SD above the median: {v}");
        let c = Distribution::Choice { values: vec!["x".into(), "y".into(), "z".into()] };
        assert_eq!([0.0, 0.34, 0.999].map(|u| c.quantile(u).field_text()), ["x", "y", "z"]);
        assert_eq!(Distribution::Normal { mean: 5.0, sd: 0.0 }.quantile(0.0), Drawn::Number(5.0));
        for d in [u, n, l, c] {
            assert_eq!(Distribution::parse(&d.to_string()).unwrap(), d);
        }
    }
}
