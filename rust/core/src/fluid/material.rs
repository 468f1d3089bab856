//! The pore fluid's properties and the solver's settings, as the user gives them, and their checks.

use super::boundary::BoundaryRule;
use super::pressure::Diffusion;
use crate::error::Error;
use crate::validate;

/// The pore fluid and its solver settings (the user's `PoreFluid`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PoreFluid {
    /// Biot modulus M, Pa.
    pub biot_modulus: f64,
    /// Permeability k, m^2.
    pub permeability: f64,
    /// Dynamic viscosity mu, Pa s.
    pub viscosity: f64,
    /// Biot coefficient alpha_B, dimensionless.
    pub biot_coefficient: f64,
    /// Smoothing length h, m (kernel support 2h).
    pub smoothing_length: f64,
    /// Clamp pressures at `CAVITATION_PRESSURE`.
    pub cavitation: bool,
    pub boundary: BoundaryRule,
    pub diffusion: Diffusion,
    /// DEM steps per fluid update (1 = every step).
    pub interval: u64,
    /// Free-surface particles feel the pressure gradient too (the default, see `boundary`);
    /// false is the paper's rule, which gives them no coupling force.
    pub boundary_force: bool,
    /// Cracks that reach the free surface fill with the water outside: their grains are held at
    /// the ambient pressure (`cracks`). False (and in files written before it) is the free-surface
    /// rule alone, which sees almost no crack.
    #[serde(default)]
    pub crack_drainage: bool,
}

impl PoreFluid {
    /// Pressure diffusivity D = M k / mu, m^2/s.
    pub fn diffusivity(&self) -> f64 {
        self.biot_modulus * self.permeability / self.viscosity
    }

    pub fn check(&self) -> Result<(), Error> {
        validate::positive("fluid.biot_modulus", "Pa", self.biot_modulus)?;
        validate::non_negative("fluid.permeability", "m^2", self.permeability)?;
        validate::positive("fluid.viscosity", "Pa s", self.viscosity)?;
        validate::non_negative("fluid.biot_coefficient", "-", self.biot_coefficient)?;
        validate::positive("fluid.smoothing_length", "m", self.smoothing_length)?;
        match self.boundary {
            BoundaryRule::Divergence { threshold } => validate::positive("fluid.boundary", "threshold", threshold)?,
            BoundaryRule::NeighbourCount { fraction } => validate::positive("fluid.boundary", "fraction", fraction)?,
        }
        if self.interval == 0 {
            return Err(Error::invalid("fluid.interval", "must be at least 1 step"));
        }
        Ok(())
    }
}
