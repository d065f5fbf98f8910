//! Least-squares fits of the validation suite (convergence orders, power laws), solved with
//! faer's QR decomposition rather than hand-rolled normal equations.

use faer::linalg::solvers::SolveLstsq;
use faer::Mat;

/// `y = intercept + slope · x`, fitted by least squares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineFit {
    pub slope: f64,
    pub intercept: f64,
    /// Root mean square of the residuals `y − fit(x)`.
    pub rms_residual: f64,
}

/// The least-squares line through `(x, y)`; `None` for fewer than two points, unequal
/// lengths or a degenerate `x` (all equal).
pub fn line(xs: &[f64], ys: &[f64]) -> Option<LineFit> {
    let n = xs.len();
    if n < 2 || ys.len() != n || xs.iter().all(|&x| x == xs[0]) {
        return None;
    }
    let design = Mat::from_fn(n, 2, |i, j| if j == 0 { 1.0 } else { xs[i] });
    let rhs = Mat::from_fn(n, 1, |i, _| ys[i]);
    let solution = design.qr().solve_lstsq(&rhs);
    let (intercept, slope) = (solution[(0, 0)], solution[(1, 0)]);
    let squares: f64 = xs
        .iter()
        .zip(ys)
        .map(|(x, y)| (y - intercept - slope * x).powi(2))
        .sum();
    Some(LineFit {
        slope,
        intercept,
        rms_residual: (squares / n as f64).sqrt(),
    })
}

/// `y = prefactor · x^exponent`, fitted as a line in `(ln x, ln y)`; every value must be
/// positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerLaw {
    pub exponent: f64,
    pub prefactor: f64,
    /// Root mean square of the residuals of `ln y`, i.e. roughly the relative scatter.
    pub rms_log_residual: f64,
}

/// The least-squares power law through `(x, y)`; `None` where [`line`] would be, or where a
/// value is not positive.
pub fn power_law(xs: &[f64], ys: &[f64]) -> Option<PowerLaw> {
    if xs.iter().chain(ys).any(|&v| v.is_nan() || v <= 0.0) {
        return None;
    }
    let lx: Vec<f64> = xs.iter().map(|x| x.ln()).collect();
    let ly: Vec<f64> = ys.iter().map(|y| y.ln()).collect();
    line(&lx, &ly).map(|f| PowerLaw {
        exponent: f.slope,
        prefactor: f.intercept.exp(),
        rms_log_residual: f.rms_residual,
    })
}

/// The largest change of a least-squares slope when every `y` moves by at most `epsilon`:
/// `epsilon · Σ|x − x̄| / Σ(x − x̄)²` (the slope is `Σ(x − x̄) y / Σ(x − x̄)²`). It turns a
/// per-point tolerance into the tolerance of a fitted exponent or order.
pub fn slope_bound(xs: &[f64], epsilon: f64) -> f64 {
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    let spread: f64 = xs.iter().map(|x| (x - mean).abs()).sum();
    let squares: f64 = xs.iter().map(|x| (x - mean).powi(2)).sum();
    epsilon * spread / squares
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn an_exact_line_is_recovered() {
        let xs = [0.0, 1.0, 2.0, 5.0];
        let ys: Vec<f64> = xs.iter().map(|x| 3.0 - 0.5 * x).collect();
        let f = line(&xs, &ys).unwrap();
        assert_relative_eq!(f.slope, -0.5, epsilon = 1e-14);
        assert_relative_eq!(f.intercept, 3.0, epsilon = 1e-14);
        assert!(f.rms_residual < 1e-14);
    }

    #[test]
    fn the_fit_matches_the_closed_form_least_squares_line() {
        // Noisy points: slope Σ(x−x̄)(y−ȳ)/Σ(x−x̄)², intercept ȳ − slope x̄.
        let xs = [1.0, 2.0, 3.0, 4.0, 6.0];
        let ys = [2.1, 3.9, 6.2, 7.8, 12.3];
        let (mx, my) = (3.2, 6.46);
        let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
        let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
        let f = line(&xs, &ys).unwrap();
        assert_relative_eq!(f.slope, sxy / sxx, epsilon = 1e-12);
        assert_relative_eq!(f.intercept, my - sxy / sxx * mx, epsilon = 1e-12);
    }

    #[test]
    fn a_power_law_is_recovered() {
        let xs = [1e-3, 1e-2, 1e-1, 1.0, 10.0];
        let ys: Vec<f64> = xs.iter().map(|x: &f64| 2.9 * x.powf(-0.2)).collect();
        let p = power_law(&xs, &ys).unwrap();
        assert_relative_eq!(p.exponent, -0.2, epsilon = 1e-12);
        assert_relative_eq!(p.prefactor, 2.9, epsilon = 1e-11);
    }

    #[test]
    fn degenerate_input_is_refused() {
        assert!(line(&[1.0], &[1.0]).is_none());
        assert!(line(&[1.0, 1.0], &[1.0, 2.0]).is_none());
        assert!(line(&[1.0, 2.0], &[1.0]).is_none());
        assert!(power_law(&[1.0, 2.0], &[1.0, 0.0]).is_none());
    }

    #[test]
    fn the_slope_bound_is_reached_by_the_worst_perturbation() {
        // y moved by +ε where x > x̄ and −ε where x < x̄ changes the slope by exactly the bound.
        let xs = [0.0, 1.0, 2.0, 3.0, 4.0];
        let eps = 1e-3;
        let ys: Vec<f64> = xs.iter().map(|&x: &f64| (x - 2.0).signum() * eps).collect();
        let f = line(&xs, &ys).unwrap();
        assert_relative_eq!(f.slope, slope_bound(&xs, eps), epsilon = 1e-15);
    }
}
