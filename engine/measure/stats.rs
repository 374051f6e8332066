//! Small statistics for timings and errors: the one median every report and benchmark uses.

/// The median of `values` (NaN for none): the middle value, or the mean of the two middle
/// values for an even count. Timings use the median, not the mean, because a shared machine
/// adds rare long outliers (another process, a page fault) that would drag a mean.
pub fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// The `p`-quantile of `values` (0 ≤ p ≤ 1), nearest rank, NaN for none.
pub fn quantile(values: &[f64], p: f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    let rank = (p.clamp(0.0, 1.0) * (v.len() - 1) as f64).round() as usize;
    v[rank]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_even_and_empty() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(&[]).is_nan());
        assert_eq!(quantile(&[5.0, 1.0, 3.0], 1.0), 5.0);
        assert_eq!(quantile(&[5.0, 1.0, 3.0], 0.0), 1.0);
    }
}
