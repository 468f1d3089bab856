//! Wendland C2 kernel in 2D with support 2h (physics.md section 2, "Kernel"; the paper's Sec. 3.2).

use std::f64::consts::PI;

use super::lanes::Real;

/// W(r) = 7/(4 pi h^2) (1 - q/2)^4 (2 q + 1) for q = r/h <= 2, else 0; 1/m^2.
#[inline]
pub fn wendland(r: f64, h: f64) -> f64 {
    let q = r / h;
    if q >= 2.0 {
        return 0.0;
    }
    let a = 1.0 - 0.5 * q;
    7.0 / (4.0 * PI * h * h) * a * a * a * a * (2.0 * q + 1.0)
}

/// The kernel of one smoothing length with its constants worked out once, for the hot loops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wendland {
    /// 1/h, 1/m.
    pub inv_h: f64,
    /// 35/(4 pi h^4), 1/m^4.
    pub gradient_scale: f64,
}

impl Wendland {
    pub fn new(h: f64) -> Self {
        Wendland { inv_h: 1.0 / h, gradient_scale: 35.0 / (4.0 * PI * h * h * h * h) }
    }

    /// -(dW/dr)/r = 35/(4 pi h^4) (1 - q/2)^3, 1/m^4, for r < 2h (the caller keeps to the support):
    /// the gradient of W(x_i - x_j) with respect to x_i is this factor times (x_j - x_i). Finite at
    /// r = 0, so no division by the distance is needed; of one distance or of lanes of them.
    #[inline(always)]
    pub fn gradient_factor<T: Real>(&self, r: T) -> T {
        let a = T::splat(1.0) - T::splat(0.5) * r * T::splat(self.inv_h);
        T::splat(self.gradient_scale) * a * a * a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernel_integrates_to_one() {
        let h = 1.4e-3;
        let n = 20_000;
        let dr = 2.0 * h / n as f64;
        let integral: f64 = (0..n).map(|k| (k as f64 + 0.5) * dr).map(|r| wendland(r, h) * 2.0 * PI * r * dr).sum();
        assert!((integral - 1.0).abs() < 1e-8, "{integral}");
    }

    #[test]
    fn gradient_factor_is_minus_the_derivative_over_r() {
        let h = 1.4e-3;
        for q in [0.1, 0.5, 1.0, 1.5, 1.9] {
            let r = q * h;
            let e = 1e-9;
            let dw_dr = (wendland(r + e, h) - wendland(r - e, h)) / (2.0 * e);
            assert!((-Wendland::new(h).gradient_factor(r) * r / dw_dr - 1.0).abs() < 1e-5);
        }
        assert_eq!(wendland(2.0 * h, h), 0.0);
        assert_eq!(Wendland::new(h).gradient_factor(2.0 * h), 0.0);
    }
}
