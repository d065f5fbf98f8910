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

/// The change of a run's block means across its averaging window: the mean of the first
/// half of the blocks, of the second half, and the error of their difference from the
/// scatter within each half, `sqrt(var₁/n₁ + var₂/n₂)`. A difference beyond twice the error
/// says the window is not stationary (the quantity still grows or falls). Absent with fewer
/// than four blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drift {
    pub first_half: f64,
    pub second_half: f64,
    pub error: f64,
}

impl Drift {
    pub fn of_blocks(blocks: &[f64]) -> Option<Drift> {
        if blocks.len() < 4 {
            return None;
        }
        let (a, b) = blocks.split_at(blocks.len() / 2);
        let error =
            (sample_variance(a)? / a.len() as f64 + sample_variance(b)? / b.len() as f64).sqrt();
        Some(Drift {
            first_half: mean(a),
            second_half: mean(b),
            error,
        })
    }

    /// The difference exceeds twice its error.
    pub fn is_resolved(&self) -> bool {
        (self.second_half - self.first_half).abs() > 2.0 * self.error
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drift_of_a_rising_and_of_a_flat_series() {
        let rising = [0.1, 0.12, 0.14, 0.16, 0.18, 0.2];
        let d = Drift::of_blocks(&rising).unwrap();
        assert!((d.first_half - 0.12).abs() < 1e-12 && (d.second_half - 0.18).abs() < 1e-12);
        // Each half has sd 0.02: error sqrt(2 · 0.02² / 3) = 0.0163, difference 0.06.
        assert!((d.error - (2.0 * 0.0004f64 / 3.0).sqrt()).abs() < 1e-12);
        assert!(d.is_resolved());
        let flat = [0.2, 0.22, 0.18, 0.21, 0.19, 0.2];
        assert!(!Drift::of_blocks(&flat).unwrap().is_resolved());
        assert!(Drift::of_blocks(&[0.1, 0.2, 0.3]).is_none());
    }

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
