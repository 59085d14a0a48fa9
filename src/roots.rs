//! The one root finder per method (issue 26), neutral like [`crate::interp`]: every stage may use
//! it. [`bisect`] for a bracketed root of a function that is cheap and may be rough (Hertz's
//! eccentricity, the Rayleigh speed); [`newton`] where the derivative comes with the value
//! (Legendre polynomials' nodes, closed-form energy balances).

/// The point in [lo, hi] where `below` turns from true (left of the root) to false, by bisection:
/// the bracket is halved until it is at most `x_tol` wide or has no representable midpoint
/// (`x_tol = 0`: to the last bit), and its midpoint returned. `below(lo)` is taken as true and
/// `below(hi)` as false, unchecked; without a root inside, the result is the end whose side
/// every midpoint fell on. NaN-tolerant: a NaN evaluation should answer false (right of the root).
/// At most 2100 halvings (any two finite f64 bounds are adjacent after fewer).
pub fn bisect(mut lo: f64, mut hi: f64, x_tol: f64, mut below: impl FnMut(f64) -> bool) -> f64 {
    for _ in 0..2100 {
        if !(hi - lo > x_tol) {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if below(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The outcome of [`newton`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newton {
    /// The last iterate.
    pub x: f64,
    /// f′ at the iterate before `x` (the one of the last step; quadrature weights use it).
    pub derivative: f64,
    /// Steps taken.
    pub steps: usize,
    /// The last step was at most `x_tol` (false: the step limit was reached or f′ vanished, or a
    /// value was not finite).
    pub converged: bool,
}

/// A root of f by Newton's method from `x0`: `f_df(x)` gives (f(x), f′(x)); steps x ← x − f/f′
/// until a step is at most `x_tol` in size, at most `max_steps` of them.
pub fn newton(x0: f64, x_tol: f64, max_steps: usize, mut f_df: impl FnMut(f64) -> (f64, f64)) -> Newton {
    let mut out = Newton { x: x0, derivative: f64::NAN, steps: 0, converged: false };
    while out.steps < max_steps {
        let (f, df) = f_df(out.x);
        out.derivative = df;
        let step = f / df;
        if !step.is_finite() {
            break;
        }
        out.x -= step;
        out.steps += 1;
        if step.abs() <= x_tol {
            out.converged = true;
            break;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Newton's own cubic x³ − 2x − 5 = 0 (Wallis): the real root is
    /// ∛((5 + √(643/27))/2) + ∛((5 − √(643/27))/2) (Cardano).
    fn cubic_root() -> f64 {
        let s = (643.0f64 / 27.0).sqrt();
        ((5.0 + s) / 2.0).cbrt() + ((5.0 - s) / 2.0).cbrt()
    }

    /// The Dottie number, cos x = x: 0.739085133215160641655312087673873404013411758900757464965680635773…
    /// (OEIS A003957).
    const DOTTIE: f64 = 0.739_085_133_215_160_6;

    #[test]
    fn bisection_finds_closed_form_roots_to_the_last_bits() {
        let root = cubic_root();
        assert!((root - 2.094_551_481_542_326_6).abs() < 1e-15, "Cardano {root}");
        let x = bisect(2.0, 3.0, 0.0, |x| x * x * x - 2.0 * x - 5.0 < 0.0);
        assert!((x - root).abs() <= 2.0 * f64::EPSILON * root, "{x} vs {root}");
        let x = bisect(0.0, 1.0, 0.0, |x| x.cos() > x);
        assert!((x - DOTTIE).abs() <= 2.0 * f64::EPSILON, "{x}");
        // A tolerance stops it that far from the root; √2 from x² < 2.
        let x = bisect(1.0, 2.0, 1e-6, |x| x * x < 2.0);
        assert!((x - 2f64.sqrt()).abs() <= 0.5e-6 && (x - 2f64.sqrt()).abs() > 1e-12, "{x}");
        // A root at an end, a degenerate bracket and NaN answers end without hanging.
        assert_eq!(bisect(1.0, 1.0, 0.0, |_| true), 1.0);
        assert!((bisect(0.0, 1.0, 0.0, |_| true) - 1.0).abs() <= f64::EPSILON);
        assert!((bisect(0.0, 1.0, 0.0, |x| (x - 0.25).sqrt().is_nan()) - 0.25).abs() < 1e-15);
        assert!(bisect(f64::NAN, 1.0, 0.0, |_| true).is_nan());
        let wide = bisect(-f64::MAX, f64::MAX, 0.0, |x| x < 3.0);
        assert!((wide - 3.0).abs() < 1e-14, "{wide}");
    }

    #[test]
    fn newton_converges_quadratically_to_closed_form_roots() {
        let root = cubic_root();
        let n = newton(2.0, 1e-15, 50, |x| (x * x * x - 2.0 * x - 5.0, 3.0 * x * x - 2.0));
        assert!(n.converged && (n.x - root).abs() <= 2.0 * f64::EPSILON * root, "{n:?}");
        // From 2, quadratic convergence: errors 5e-3, 2e-5, 2e-10, 0 after four steps, and the fifth
        // step (8e-17) ends it.
        assert_eq!(n.steps, 5, "{n:?}");
        assert!((n.derivative - (3.0 * root * root - 2.0)).abs() < 1e-9);
        let n = newton(1.0, 1e-15, 50, |x| (x.cos() - x, -x.sin() - 1.0));
        assert!(n.converged && (n.x - DOTTIE).abs() <= 2.0 * f64::EPSILON, "{n:?}");
        // A vanishing derivative or a step limit stops it unconverged.
        let flat = newton(0.0, 1e-15, 50, |x| (x * x + 1.0, 2.0 * x));
        assert!(!flat.converged && flat.steps == 0 && flat.x == 0.0);
        let slow = newton(10.0, 0.0, 3, |x| (x * x - 2.0, 2.0 * x));
        assert!(!slow.converged && slow.steps == 3 && slow.x > 2f64.sqrt());
    }
}
