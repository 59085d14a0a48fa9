//! Numbers as text for people: reports, labels and tables share one rule for significant digits.

/// `v` with `n` significant digits, without trailing zeros after the point; exponent form outside
/// [1e-3, 1e6).
pub fn sig(v: f64, n: usize) -> String {
    if !v.is_finite() {
        return if v.is_nan() { "NaN".into() } else if v > 0.0 { "∞".into() } else { "−∞".into() };
    }
    if v == 0.0 {
        return "0".into();
    }
    let n = n.max(1);
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        let s = format!("{:.*e}", n - 1, v);
        // 1.230e-9 → 1.23e-9
        if let Some((m, e)) = s.split_once('e') {
            let m = if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.') } else { m };
            return format!("{m}e{e}").replace('-', "−");
        }
        return s;
    }
    let decimals = n as i32 - 1 - a.log10().floor() as i32;
    let s = if decimals >= 0 {
        format!("{v:.*}", decimals as usize)
    } else {
        let p = 10f64.powi(-decimals);
        format!("{:.0}", (v / p).round() * p)
    };
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    s.replace('-', "−")
}

/// A signed value with `n` significant digits and an explicit sign ("+0.12", "−3.4").
pub fn signed(v: f64, n: usize) -> String {
    if v > 0.0 {
        format!("+{}", sig(v, n))
    } else {
        sig(v, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(sig(54_550.0, 3), "54600");
        assert_eq!(sig(1.23456, 3), "1.23");
        assert_eq!(sig(0.0012345, 2), "0.0012");
        assert_eq!(sig(4.42e-9, 3), "4.42e−9");
        assert_eq!(sig(-0.5, 2), "−0.5");
        assert_eq!(signed(0.25, 2), "+0.25");
        assert_eq!(sig(2.0, 3), "2");
    }
}
