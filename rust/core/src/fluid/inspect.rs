//! What the fluid gives for inspection and output, beside the update: the Shepard interpolation
//! of a per-particle field, and every particle's local fields for given velocities.

use rayon::prelude::*;

use super::pressure::{local_fields, LocalFields, LANES};
use super::{distance, kernel, FluidState};

impl FluidState {
    /// Shepard interpolation (the paper's Eq. 10) of `values` (one per particle) at every particle:
    /// A_i = sum_j A_j V_j W_ij / sum_j V_j W_ij over the particle itself and its kernel neighbours,
    /// with the volumes as weights (the paper's masses, at one density). Exact for a constant.
    pub fn interpolate(&self, x: &[[f64; 2]], values: &[f64]) -> Vec<f64> {
        let h = self.fluid.smoothing_length;
        let w0 = kernel::wendland(0.0, h);
        (0..x.len())
            .into_par_iter()
            .map(|i| {
                let (mut sum, mut weight) = (values[i] * self.volume[i] * w0, self.volume[i] * w0);
                for j in self.pairs.of(i) {
                    let w = self.volume[j] * kernel::wendland(distance(x[i], x[j]), h);
                    sum += values[j] * w;
                    weight += w;
                }
                sum / weight
            })
            .collect()
    }

    /// The local fields of every particle for the given velocities (m/s): the operators the
    /// update uses, for inspection and tests.
    pub fn fields(&self, x: &[[f64; 2]], v: &[[f64; 2]]) -> Vec<LocalFields> {
        let sites = self.sites(x, |i| v[i]);
        let groups = (0..x.len().div_ceil(LANES)).into_par_iter();
        let mut all: Vec<_> =
            groups.flat_map_iter(|g| local_fields(g * LANES, &sites, &self.pairs, self.fluid.diffusion, |_, _, _| ())).collect();
        all.truncate(x.len());
        all
    }
}
