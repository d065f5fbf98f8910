//! Mean, standard deviation and standard error of repeated measurements (block means of a
//! run, seeds of a state point): the one place they are computed.

/// `Σ x / n` (0 for no values).
pub fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / (values.len().max(1)) as f64
}

/// Sample variance `Σ (x − mean)² / (n − 1)`, absent with fewer than two values.
pub fn sample_variance(values: &[f64]) -> Option<f64> {
    let n = values.len();
    (n >= 2).then(|| {
        let m = mean(values);
        values.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1) as f64
    })
}

/// Sample standard deviation, absent with fewer than two values.
pub fn sample_sd(values: &[f64]) -> Option<f64> {
    sample_variance(values).map(f64::sqrt)
}

/// Standard error of the mean of independent values, `sd / sqrt(n)`, absent with fewer
/// than two values.
pub fn standard_error(values: &[f64]) -> Option<f64> {
    sample_variance(values).map(|var| (var / values.len() as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn textbook_values() {
        let x = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        assert_eq!(mean(&x), 5.0);
        // Σ (x − 5)² = 32, over n − 1 = 7.
        assert_eq!(sample_variance(&x), Some(32.0 / 7.0));
        assert_eq!(standard_error(&x), Some((32.0f64 / 7.0 / 8.0).sqrt()));
        assert_eq!(sample_sd(&[1.0]), None);
        assert_eq!(mean(&[]), 0.0);
    }
}
