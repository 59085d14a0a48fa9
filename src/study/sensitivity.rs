//! Sampling designs in the unit hypercube and the sensitivity estimators that read them.
//!
//! * **Sobol** (Saltelli's scheme, Saltelli et al. 2010, *Comput. Phys. Commun.* 181:259): two
//!   independent Latin hypercubes A and B of `base` rows and, for each input i, the matrix A_B^(i)
//!   (A with column i from B): base·(k + 2) runs. First-order index S_i = V_i / V with
//!   V_i = (1/N) Σ f(B)(f(A_B^(i)) − f(A)) (Saltelli 2010, Table 2 b); total index
//!   S_Ti = (1/2N) Σ (f(A) − f(A_B^(i)))² / V (Jansen 1999, Table 2 f); V the variance over A ∪ B.
//! * **Morris** (radial one-at-a-time design of Campolongo, Saltelli & Cariboni 2011): the same A
//!   and A_B^(i) without B: r·(k + 1) runs, elementary effects
//!   EE_i = (f(A_B^(i)) − f(A)) / (B_i − A_i) in probability units, μ*_i = mean |EE_i| and σ_i.
//! * **LHS**: one Latin hypercube, no ranking.
//!
//! How sure the indices are: Sobol indices carry 95 % bootstrap intervals (the base rows resampled
//! with replacement, [`BOOTSTRAP_RESAMPLES`] times from the study's seed: deterministic; Archer,
//! Saltelli & Sobol' 1997), Morris μ* its standard error s(|EE|)/√r. A budget below
//! [`SOBOL_MIN_BASE`] base rows or [`MORRIS_MIN_TRAJECTORIES`] trajectories is flagged in the
//! [`Plan`], before anything runs.
//!
//! Points are probabilities u in [0, 1)^k; a distribution's quantile function turns them into input
//! values. Every point of a design is a draw from the joint distribution of the inputs (each column
//! of A_B^(i) is a column of A or of B), so percentiles are taken over all the runs of a design.

use super::sampling::{latin_hypercube, quantile_type7, Rng};
use serde::{Deserialize, Serialize};

/// How the inputs are sampled and ranked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Sobol when the budget gives at least [`SOBOL_MIN_BASE`] base rows, Morris otherwise (at least
    /// [`MORRIS_MIN_TRAJECTORIES`] trajectories), plain LHS below that.
    Auto,
    Lhs,
    Sobol,
    Morris,
}

impl Method {
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.trim() {
            "auto" => Ok(Method::Auto),
            "lhs" => Ok(Method::Lhs),
            "sobol" => Ok(Method::Sobol),
            "morris" => Ok(Method::Morris),
            other => Err(format!("unknown method `{other}` (auto, lhs, sobol or morris)")),
        }
    }
}

/// The smallest base sample the automatic choice accepts for Sobol indices, and below which an
/// explicit Sobol study is flagged: the estimators' standard error is of order 1/√N (Saltelli et al.
/// 2010 §3, Fig. 2–3: errors of 0.1–0.3 at N ≤ 32 on their test functions), as large as the
/// indices themselves below it.
pub const SOBOL_MIN_BASE: usize = 32;
/// The fewest Morris trajectories (base rows) for a ranking: r = 4–10 is the usual screening
/// budget (Morris 1991 used r = 4; Campolongo, Cariboni & Saltelli 2007 §3, Saltelli et al. 2008
/// *Global Sensitivity Analysis: The Primer* §3.3). Fewer are flagged; `auto` needs this many.
pub const MORRIS_MIN_TRAJECTORIES: usize = 4;
/// Bootstrap resamples of the base rows for the Sobol indices' 95 % intervals.
pub const BOOTSTRAP_RESAMPLES: usize = 300;
/// A 95 % interval half-width above which an index is flagged as unstable.
pub const UNSTABLE_HALF_WIDTH: f64 = 0.1;

/// What a study will run, known before it runs: the method (`auto` resolved), the base rows, the
/// runs, why they differ from the budget, and whether the indices will be flagged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub method: Method,
    /// The budget asked for (`--samples`).
    pub asked: usize,
    pub base: usize,
    pub runs: usize,
    /// Runs per base row (Sobol k + 2, Morris k + 1, LHS 1).
    pub per_row: usize,
    /// How the runs follow from the budget, in words.
    pub why: String,
    /// Why the indices will not be stable, when the budget is below the method's rule.
    pub warning: Option<String>,
}

impl Default for Plan {
    fn default() -> Self {
        Plan { method: Method::Lhs, asked: 0, base: 0, runs: 0, per_row: 1, why: String::new(), warning: None }
    }
}

/// The plan of `method` for `k` inputs within `budget` runs; refused when the method cannot run
/// at all (Sobol or Morris below 2 base rows, no inputs, no budget).
pub fn plan(method: Method, budget: usize, k: usize) -> Result<Plan, String> {
    if k == 0 {
        return Err("no inputs to vary".into());
    }
    let method = match method {
        Method::Auto if budget / (k + 2) >= SOBOL_MIN_BASE => Method::Sobol,
        Method::Auto if budget / (k + 1) >= MORRIS_MIN_TRAJECTORIES => Method::Morris,
        Method::Auto => Method::Lhs,
        m => m,
    };
    if method == Method::Lhs {
        if budget == 0 {
            return Err("needs at least one sample".into());
        }
        return Ok(Plan { method, asked: budget, base: budget, runs: budget, per_row: 1, why: format!("lhs: {budget} runs, one per Latin-hypercube row"), warning: None });
    }
    let (per_row, what, rows) = if method == Method::Sobol { (k + 2, "A, B and one A_B^(i) per input", "base rows") } else { (k + 1, "A and one A_B^(i) per input", "trajectories") };
    let base = budget / per_row;
    if base < 2 {
        return Err(format!("{} with {k} inputs needs at least {} samples ({per_row} runs per base row, 2 rows)", name(method), 2 * per_row));
    }
    let runs = base * per_row;
    let unused = budget - runs;
    let why = format!(
        "{}: {runs} runs = {base} {rows} × {per_row} ({what}, k = {k}){}",
        name(method),
        if unused > 0 { format!("; {unused} of the {budget} asked left unused (not a multiple of {per_row})") } else { String::new() }
    );
    let (min, rule) = if method == Method::Sobol {
        (SOBOL_MIN_BASE, "the indices' sampling error ≈ 1/√N is then as large as the indices (Saltelli et al. 2010)")
    } else {
        (MORRIS_MIN_TRAJECTORIES, "screening takes r = 4–10 trajectories (Campolongo et al. 2007)")
    };
    let warning = (base < min).then(|| {
        format!("{base} {rows}, fewer than {min}: {rule}; the indices are flagged as unstable — ask for at least {} samples", min * per_row)
    });
    Ok(Plan { method, asked: budget, base, runs, per_row, why, warning })
}

/// A design: its method (never `Auto`), the base size (rows of A), and its points in run order:
/// Sobol A, B, A_B^(1) … A_B^(k); Morris A, A_B^(1) … A_B^(k); LHS the hypercube.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    pub method: Method,
    pub base: usize,
    pub k: usize,
    pub points: Vec<Vec<f64>>,
    /// Morris: the rows of B (not run, but the steps are B_i − A_i).
    b: Vec<Vec<f64>>,
    /// The seed of the design, which also seeds the bootstrap of the Sobol indices.
    seed: u64,
}

impl Design {
    /// The design of `method` for `k` inputs within `budget` runs, from `seed`.
    pub fn new(method: Method, budget: usize, k: usize, seed: u64) -> Result<Design, String> {
        let Plan { method, base, .. } = plan(method, budget, k)?;
        let mut rng = Rng::new(seed);
        let (base, points, b) = match method {
            Method::Lhs => (budget, latin_hypercube(budget, k, &mut rng), vec![]),
            Method::Sobol | Method::Morris => {
                let a = latin_hypercube(base, k, &mut rng);
                let b = latin_hypercube(base, k, &mut rng);
                let mut points = a.clone();
                if method == Method::Sobol {
                    points.extend(b.iter().cloned());
                }
                for i in 0..k {
                    points.extend(a.iter().zip(&b).map(|(ra, rb)| {
                        let mut r = ra.clone();
                        r[i] = rb[i];
                        r
                    }));
                }
                (base, points, if method == Method::Morris { b } else { vec![] })
            }
            Method::Auto => unreachable!("resolved above"),
        };
        Ok(Design { method, base, k, points, b, seed })
    }

    pub fn runs(&self) -> usize {
        self.points.len()
    }

    /// The ranking of the inputs for one output `y` (one value per point, in run order); `None`
    /// for LHS. Non-finite outputs leave the indices out with the reason.
    pub fn analyse(&self, y: &[f64]) -> Option<Result<Vec<InputIndex>, String>> {
        if self.method == Method::Lhs {
            return None;
        }
        if y.len() != self.points.len() {
            return Some(Err(format!("{} outputs for {} runs", y.len(), self.points.len())));
        }
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Some(Err(format!("run {i} has no finite value")));
        }
        let n = self.base;
        let fa = &y[..n];
        Some(Ok(match self.method {
            Method::Sobol => {
                let mut idx = sobol(fa, &y[n..2 * n], &y[2 * n..], self.k);
                for (i, (s, t)) in sobol_bootstrap(fa, &y[n..2 * n], &y[2 * n..], self.k, BOOTSTRAP_RESAMPLES, self.seed).into_iter().enumerate() {
                    idx[i].indices.first_order_ci = s;
                    idx[i].indices.total_ci = t;
                }
                idx
            }
            Method::Morris => morris(fa, &y[n..], &self.points[..n], &self.b, self.k),
            _ => unreachable!("LHS returned above"),
        }))
    }
}

/// Name of a resolved method in the output.
pub fn name(method: Method) -> &'static str {
    match method {
        Method::Auto => "auto",
        Method::Lhs => "lhs",
        Method::Sobol => "sobol",
        Method::Morris => "morris",
    }
}

/// The sensitivity of one output to one input.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Indices {
    /// Sobol: first-order and total indices (`None` when the output does not vary).
    pub first_order: Option<f64>,
    pub total: Option<f64>,
    /// Morris: mean absolute elementary effect and the standard deviation of the effects
    /// [output unit per unit of probability].
    pub mu_star: Option<f64>,
    pub sigma: Option<f64>,
    /// Sobol: 95 % bootstrap intervals of S_i and S_Ti (percentile method over the resamples).
    #[serde(default)]
    pub first_order_ci: Option<[f64; 2]>,
    #[serde(default)]
    pub total_ci: Option<[f64; 2]>,
    /// Morris: the standard error of μ*, s(|EE_i|)/√r [as μ*].
    #[serde(default)]
    pub mu_star_se: Option<f64>,
}

/// The [`Indices`] of input `input` (its index in the study's list).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputIndex {
    pub input: usize,
    #[serde(flatten)]
    pub indices: Indices,
}

impl std::ops::Deref for InputIndex {
    type Target = Indices;
    fn deref(&self) -> &Indices {
        &self.indices
    }
}

impl Indices {
    /// Morris σ/μ*: a σ large against μ* marks an input acting non-linearly or through
    /// interactions rather than additively (Morris 1991; a ratio above 1 is the usual reading);
    /// `None` without μ* > 0.
    pub fn sigma_over_mu_star(&self) -> Option<f64> {
        self.sigma.zip(self.mu_star.filter(|m| *m > 0.0)).map(|(s, m)| s / m)
    }

    /// What makes these indices unreliable, in words: an index outside [0, 1] by more than its
    /// 95 % interval (an estimate no variance decomposition can give: too few runs), or an
    /// interval wider than ±[`UNSTABLE_HALF_WIDTH`].
    pub fn flags(&self) -> Vec<String> {
        let mut out = vec![];
        for (sym, v, ci) in [("S_i", self.first_order, self.first_order_ci), ("S_Ti", self.total, self.total_ci)] {
            let (Some(v), Some([lo, hi])) = (v, ci) else { continue };
            if lo > 1.0 || hi < 0.0 {
                out.push(format!("{sym} = {v:.3} lies outside [0, 1] beyond its 95 % interval [{lo:.3}, {hi:.3}]: too few runs for this output"));
            } else if (hi - lo) / 2.0 > UNSTABLE_HALF_WIDTH {
                out.push(format!("{sym}: 95 % interval [{lo:.3}, {hi:.3}] wider than ±{UNSTABLE_HALF_WIDTH}: unstable"));
            }
        }
        out
    }
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Sobol indices from f(A), f(B) and the k blocks of f(A_B^(i)) (each `fa.len()` long).
pub fn sobol(fa: &[f64], fb: &[f64], fab: &[f64], k: usize) -> Vec<InputIndex> {
    let n = fa.len();
    let both: Vec<f64> = fa.iter().chain(fb).copied().collect();
    let m = mean(&both);
    let var = both.iter().map(|v| (v - m).powi(2)).sum::<f64>() / both.len() as f64;
    (0..k)
        .map(|i| {
            let fi = &fab[i * n..(i + 1) * n];
            let vi = fb.iter().zip(fi).zip(fa).map(|((b, ab), a)| b * (ab - a)).sum::<f64>() / n as f64;
            let vti = fa.iter().zip(fi).map(|(a, ab)| (a - ab).powi(2)).sum::<f64>() / (2 * n) as f64;
            let ok = var > 0.0;
            InputIndex { input: i, indices: Indices { first_order: ok.then(|| vi / var), total: ok.then(|| vti / var), ..Indices::default() } }
        })
        .collect()
}

/// A 95 % interval [low, high], `None` where there is none.
pub type Interval = Option<[f64; 2]>;

/// 95 % bootstrap intervals of the Sobol indices: the base rows j resampled with replacement
/// (the same j in f(A), f(B) and every f(A_B^(i)), so a resample is a design of its own),
/// [`sobol`] on each of `resamples` resamples, and the 2.5 and 97.5 % type-7 percentiles of the
/// estimates (Archer, Saltelli & Sobol' 1997, *J. Stat. Comput. Simul.* 58:99). Deterministic:
/// the resamples come from `seed`. Per input (S_i interval, S_Ti interval); `None` where the
/// output does not vary.
pub fn sobol_bootstrap(fa: &[f64], fb: &[f64], fab: &[f64], k: usize, resamples: usize, seed: u64) -> Vec<(Interval, Interval)> {
    let n = fa.len();
    let mut rng = Rng::new(seed ^ 0xB007_57A9);
    let mut s: Vec<Vec<f64>> = vec![vec![]; k];
    let mut t: Vec<Vec<f64>> = vec![vec![]; k];
    let (mut ra, mut rb, mut rab) = (vec![0.0; n], vec![0.0; n], vec![0.0; n * k]);
    for _ in 0..resamples {
        for j in 0..n {
            let r = rng.below(n as u64) as usize;
            ra[j] = fa[r];
            rb[j] = fb[r];
            for i in 0..k {
                rab[i * n + j] = fab[i * n + r];
            }
        }
        for (i, x) in sobol(&ra, &rb, &rab, k).into_iter().enumerate() {
            s[i].extend(x.first_order);
            t[i].extend(x.total);
        }
    }
    let interval = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v.len() * 2 > resamples).then(|| [quantile_type7(&v, 0.025), quantile_type7(&v, 0.975)])
    };
    s.into_iter().zip(t).map(|(s, t)| (interval(s), interval(t))).collect()
}

/// Morris μ* and σ from f(A), the blocks f(A_B^(i)) and the probabilities of A and B.
pub fn morris(fa: &[f64], fab: &[f64], a: &[Vec<f64>], b: &[Vec<f64>], k: usize) -> Vec<InputIndex> {
    let n = fa.len();
    (0..k)
        .map(|i| {
            let ee: Vec<f64> = (0..n)
                .filter_map(|j| {
                    let step = b[j][i] - a[j][i];
                    (step != 0.0).then(|| (fab[i * n + j] - fa[j]) / step)
                })
                .collect();
            let sd = |x: &[f64]| {
                let m = mean(x);
                (x.len() > 1).then(|| (x.iter().map(|e| (e - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt())
            };
            let (mu_star, sigma, mu_star_se) = if ee.is_empty() {
                (None, None, None)
            } else {
                let abs: Vec<f64> = ee.iter().map(|e| e.abs()).collect();
                (Some(mean(&abs)), sd(&ee), sd(&abs).map(|s| s / (abs.len() as f64).sqrt()))
            };
            InputIndex { input: i, indices: Indices { mu_star, sigma, mu_star_se, ..Indices::default() } }
        })
        .collect()
}

/// The Ishigami function f = sin x1 + a sin² x2 + b x3⁴ sin x1 on [−π, π]³ (Ishigami & Homma
/// 1990), the usual test of sensitivity estimators, and its closed-form indices
/// (S1, S2, S3, ST1, ST2, ST3): V = a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2, V1 = (1 + bπ⁴/5)²/2,
/// V2 = a²/8, V3 = 0, V13 = 8b²π⁸/225 (Sobol' & Levitan 1999).
pub fn ishigami(x: [f64; 3], a: f64, b: f64) -> f64 {
    x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
}

pub fn ishigami_indices(a: f64, b: f64) -> ([f64; 3], [f64; 3]) {
    let pi4 = std::f64::consts::PI.powi(4);
    let v = a * a / 8.0 + b * pi4 / 5.0 + b * b * pi4 * pi4 / 18.0 + 0.5;
    let v1 = 0.5 * (1.0 + b * pi4 / 5.0).powi(2);
    let v2 = a * a / 8.0;
    let v13 = 8.0 * b * b * pi4 * pi4 / 225.0;
    ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
}

/// The Ishigami function on the points of a design (u ∈ [0, 1)³ → x = −π + 2π u).
pub fn ishigami_outputs(d: &Design, a: f64, b: f64) -> Vec<f64> {
    let pi = std::f64::consts::PI;
    d.points.iter().map(|u| ishigami([-pi + 2.0 * pi * u[0], -pi + 2.0 * pi * u[1], -pi + 2.0 * pi * u[2]], a, b)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_closed_form_ishigami_indices_are_the_published_ones() {
        // Saltelli et al. (2010) §4 and Sobol' & Levitan (1999): a = 7, b = 0.1.
        let (s, st) = ishigami_indices(7.0, 0.1);
        for (got, want) in s.iter().zip([0.3139, 0.4424, 0.0]).chain(st.iter().zip([0.5576, 0.4424, 0.2437])) {
            assert!((got - want).abs() < 1e-4, "{got} vs {want}");
        }
    }

    /// Saltelli/Jansen on Ishigami with N = 4096 base rows (20 480 function calls): the achieved
    /// errors are a few 0.01 (the estimators' standard error at this N is ≈ 0.01–0.02), so 0.05.
    #[test]
    fn sobol_indices_of_ishigami_match_the_closed_form() {
        let d = Design::new(Method::Sobol, 4096 * 5, 3, 2024).unwrap();
        assert_eq!((d.method, d.base, d.runs()), (Method::Sobol, 4096, 4096 * 5));
        let y = ishigami_outputs(&d, 7.0, 0.1);
        let idx = d.analyse(&y).unwrap().unwrap();
        let (s, st) = ishigami_indices(7.0, 0.1);
        for i in 0..3 {
            let (s1, t) = (idx[i].first_order.unwrap(), idx[i].total.unwrap());
            assert!((s1 - s[i]).abs() < 0.05, "S{} = {s1} vs {}", i + 1, s[i]);
            assert!((t - st[i]).abs() < 0.05, "ST{} = {t} vs {}", i + 1, st[i]);
        }
    }

    /// The elementary effects of a linear function are its slopes, whatever the steps.
    #[test]
    fn morris_ranks_a_linear_function_by_its_slopes() {
        // f = 3 u1 + 1 u2 + 0 u3 in probability units: EE are exactly the slopes, σ = 0.
        let d = Design::new(Method::Morris, 40, 3, 9).unwrap();
        assert_eq!((d.method, d.base), (Method::Morris, 10));
        let y: Vec<f64> = d.points.iter().map(|u| 3.0 * u[0] + u[1]).collect();
        let idx = d.analyse(&y).unwrap().unwrap();
        for (i, slope) in [3.0, 1.0, 0.0].iter().enumerate() {
            assert!((idx[i].mu_star.unwrap() - slope).abs() < 1e-12, "{:?}", idx[i]);
            assert!(idx[i].sigma.unwrap() < 1e-12);
        }
    }

    #[test]
    fn the_automatic_choice_follows_the_budget() {
        assert_eq!(Design::new(Method::Auto, 32 * 5, 3, 1).unwrap().method, Method::Sobol);
        assert_eq!(Design::new(Method::Auto, 32 * 5 - 1, 3, 1).unwrap().method, Method::Morris);
        assert_eq!(Design::new(Method::Auto, 7, 3, 1).unwrap().method, Method::Lhs);
        assert!(Design::new(Method::Sobol, 9, 3, 1).is_err());
        assert!(Design::new(Method::Lhs, 0, 3, 1).is_err());
        assert!(Design::new(Method::Lhs, 5, 0, 1).is_err());
        assert!(Design::new(Method::Lhs, 5, 2, 1).unwrap().analyse(&[0.0; 5]).is_none());
    }

    /// The runs are known before the design is drawn: 16 samples with 4 inputs give Sobol 12 runs
    /// (2 base rows × 6) and Morris 15 (3 trajectories × 5), each saying why and flagged below the
    /// rule; the design has exactly the planned runs.
    #[test]
    fn plans_state_the_runs_and_why_before_anything_runs() {
        let sobol = plan(Method::Sobol, 16, 4).unwrap();
        assert_eq!((sobol.base, sobol.runs, sobol.per_row), (2, 12, 6));
        assert!(sobol.why.contains("12 runs = 2 base rows × 6") && sobol.why.contains("4 of the 16 asked left unused"), "{}", sobol.why);
        assert!(sobol.warning.as_deref().is_some_and(|w| w.contains("fewer than 32") && w.contains("at least 192 samples")), "{:?}", sobol.warning);
        let morris = plan(Method::Morris, 16, 4).unwrap();
        assert_eq!((morris.base, morris.runs), (3, 15));
        assert!(morris.why.contains("1 of the 16 asked left unused") && morris.warning.as_deref().is_some_and(|w| w.contains("fewer than 4")), "{morris:?}");
        let enough = plan(Method::Morris, 20, 4).unwrap();
        assert_eq!((enough.runs, enough.warning.clone()), (20, None));
        assert!(!enough.why.contains("unused"));
        assert_eq!(plan(Method::Auto, 16, 4).unwrap().method, Method::Lhs, "auto takes Morris only from 4 trajectories");
        assert_eq!(plan(Method::Auto, 20, 4).unwrap().method, Method::Morris);
        assert_eq!(plan(Method::Lhs, 16, 4).unwrap().runs, 16);
        for (m, budget) in [(Method::Sobol, 16), (Method::Morris, 16), (Method::Auto, 200), (Method::Lhs, 7)] {
            assert_eq!(Design::new(m, budget, 4, 1).unwrap().runs(), plan(m, budget, 4).unwrap().runs);
        }
        assert!(plan(Method::Sobol, 11, 4).is_err() && plan(Method::Lhs, 0, 4).is_err());
    }

    /// The bootstrap intervals of Saltelli's and Jansen's estimators on Ishigami: at N = 4096 every
    /// one holds the closed-form index, and over 40 seeds at N = 256 they hold it about 95 % of the
    /// time (achieved 0.93 of 240 intervals; binomial SD ±0.014) and are about twice as wide as at
    /// N = 1024 (1/√N).
    #[test]
    fn sobol_bootstrap_intervals_hold_the_closed_form_indices() {
        let (s, st) = ishigami_indices(7.0, 0.1);
        let d = Design::new(Method::Sobol, 4096 * 5, 3, 2024).unwrap();
        let idx = d.analyse(&ishigami_outputs(&d, 7.0, 0.1)).unwrap().unwrap();
        for x in &idx {
            let ([a, b], [c, e]) = (x.first_order_ci.unwrap(), x.total_ci.unwrap());
            eprintln!("N = 4096: S_{} {:.4} [{a:.4}, {b:.4}] (exact {:.4}), S_T {:.4} [{c:.4}, {e:.4}] (exact {:.4})", x.input + 1, x.first_order.unwrap(), s[x.input], x.total.unwrap(), st[x.input]);
            assert!((b - a) / 2.0 < 0.05 && (e - c) / 2.0 < 0.05, "{x:?}");
        }
        let (mut held, mut all, mut width) = (0, 0, [0.0; 2]);
        for seed in 0..40 {
            for (w, n) in width.iter_mut().zip([256, 1024]) {
                let d = Design::new(Method::Sobol, n * 5, 3, seed).unwrap();
                let idx = d.analyse(&ishigami_outputs(&d, 7.0, 0.1)).unwrap().unwrap();
                for i in 0..3 {
                    for (ci, truth) in [(idx[i].first_order_ci.unwrap(), s[i]), (idx[i].total_ci.unwrap(), st[i])] {
                        *w += ci[1] - ci[0];
                        if n == 256 {
                            all += 1;
                            held += usize::from(ci[0] <= truth && truth <= ci[1]);
                        }
                    }
                }
            }
        }
        let coverage = held as f64 / all as f64;
        eprintln!("coverage {held}/{all}, width ratio {}", width[0] / width[1]);
        assert!((0.88..=0.99).contains(&coverage), "coverage {coverage}");
        let ratio = width[0] / width[1];
        assert!((1.7..=2.3).contains(&ratio), "width ratio {ratio}");
    }

    /// What makes an index unreliable: outside [0, 1] beyond its interval (the 61.9), or
    /// an interval wider than ±0.1; and a 12-run Sobol study of Ishigami flags its budget.
    #[test]
    fn indices_outside_the_unit_interval_or_unstable_are_flagged() {
        let at = |v: f64, ci: [f64; 2]| Indices { first_order: Some(v), first_order_ci: Some(ci), ..Indices::default() };
        assert!(at(61.9, [20.0, 90.0]).flags()[0].contains("outside [0, 1]"));
        assert!(at(-3.4, [-6.0, -0.5]).flags()[0].contains("outside [0, 1]"));
        assert!(at(-0.05, [-0.3, 0.2]).flags()[0].contains("unstable"), "inside [0, 1] within its interval, but wide");
        assert!(at(0.5, [0.45, 0.55]).flags().is_empty());
        assert!(at(1.03, [0.95, 1.08]).flags().is_empty(), "above 1 by less than its interval");
        let p = plan(Method::Sobol, 12, 3).unwrap();
        assert_eq!(p.runs, 10);
        assert!(p.warning.is_some());
    }

    /// Morris on f = u1²: the elementary effect of a step a → b is (b² − a²)/(b − a) = a + b, so
    /// μ* = E[a + b] = 1 and s(|EE|) = √(1/6) (a, b independent uniforms); se(μ*) = s/√r. With
    /// r = 400 the standard error is within 5 % of √(1/6)/√r (the SD of a sample SD is ≈ 3.5 %).
    #[test]
    fn the_standard_error_of_mu_star_is_the_sd_of_the_effects_over_root_r() {
        let d = Design::new(Method::Morris, 400 * 3, 2, 4).unwrap();
        let y: Vec<f64> = d.points.iter().map(|u| u[0] * u[0]).collect();
        let idx = d.analyse(&y).unwrap().unwrap();
        let want = (1.0f64 / 6.0).sqrt() / 400f64.sqrt();
        let se = idx[0].mu_star_se.unwrap();
        assert!((se / want - 1.0).abs() < 0.05, "{se} vs {want}");
        assert!((idx[0].mu_star.unwrap() - 1.0).abs() < 2.0 * se);
        assert_eq!(idx[1].mu_star_se, Some(0.0), "u2 does not act: every effect is 0");
        // σ/μ* of a + b: √(1/6)/1 = 0.41 (within the sample SD's 5 %); none where μ* = 0.
        assert!((idx[0].sigma_over_mu_star().unwrap() - (1.0f64 / 6.0).sqrt()).abs() < 0.05 * 0.41, "{:?}", idx[0].sigma_over_mu_star());
        assert_eq!(idx[1].sigma_over_mu_star(), None);
    }

    /// The A_B^(i) blocks take column i from B and the rest from A; the same seed gives the same
    /// design.
    #[test]
    fn saltelli_matrices_mix_a_and_b_one_column_at_a_time() {
        let d = Design::new(Method::Sobol, 4 * 4, 2, 5).unwrap();
        let n = d.base;
        let (a, b) = (&d.points[..n], &d.points[n..2 * n]);
        for i in 0..2 {
            for j in 0..n {
                let ab = &d.points[2 * n + i * n + j];
                for c in 0..2 {
                    assert_eq!(ab[c], if c == i { b[j][c] } else { a[j][c] });
                }
            }
        }
        assert_eq!(d, Design::new(Method::Sobol, 16, 2, 5).unwrap());
        assert_ne!(d, Design::new(Method::Sobol, 16, 2, 6).unwrap());
        let bad = d.analyse(&vec![f64::NAN; d.runs()]).unwrap();
        assert!(bad.is_err());
    }
}
