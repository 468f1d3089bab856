//! What a run records as it goes (physics.md section 5): one event per broken bond, the force
//! history of each wall, and the path-dependent terms of the energy ledger.

use crate::wall::Wall;

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum CrackMode {
    Tensile,
    Shear,
}

impl CrackMode {
    pub fn name(self) -> &'static str {
        match self {
            CrackMode::Tensile => "tensile",
            CrackMode::Shear => "shear",
        }
    }
}

/// One broken bond.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Crack {
    /// Time of the step in which the bond broke, s.
    pub time: f64,
    /// That step's number (0 is the first step).
    pub step: u64,
    /// The bond's contact point, m.
    pub position: [f64; 2],
    /// The bond's unit normal, from i to j.
    pub normal: [f64; 2],
    pub mode: CrackMode,
    pub i: u32,
    pub j: u32,
}

/// The energy ledger, J/m. With no energy lost anywhere, `balance` stays at its initial value.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Energy {
    /// Kinetic energy of translation and rotation.
    pub kinetic: f64,
    /// Elastic energy in linear contacts (particle-particle and particle-wall).
    pub strain_contact: f64,
    /// Elastic energy in intact parallel bonds.
    pub strain_bond: f64,
    /// Dissipated by local damping since the start.
    pub damping: f64,
    /// Dissipated by frictional slip (and shear released by opening contacts) since the start.
    pub friction: f64,
    /// Elastic energy released by bonds at failure since the start.
    pub bond_break: f64,
    /// Work done on the assembly by walls (their motion, and placing one onto particles), by fixed
    /// particles with prescribed velocity, and by velocities set between steps.
    pub boundary_work: f64,
    /// Work done on the particles by the pore-pressure coupling force.
    pub fluid_work: f64,
}

impl Energy {
    /// Stored + dissipated - supplied: constant in time when the ledger is complete.
    pub fn balance(&self) -> f64 {
        self.kinetic + self.strain_contact + self.strain_bond + self.damping + self.friction + self.bond_break
            - self.boundary_work
            - self.fluid_work
    }
}

/// Force history of one wall: means over each recording interval.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WallHistory {
    /// Time at the end of each interval, s.
    pub time: Vec<f64>,
    /// Wall displacement since creation at the end of each interval, m.
    pub displacement: Vec<[f64; 2]>,
    /// Mean force of the particles on the wall over the interval, N/m.
    pub force: Vec<[f64; 2]>,
    sum: [f64; 2],
    count: u64,
}

impl WallHistory {
    /// Adds this step's wall force; every `interval` steps closes a record at time `time` (s).
    pub fn accumulate(&mut self, wall: &Wall, time: f64, interval: u64) {
        self.sum[0] += wall.force[0];
        self.sum[1] += wall.force[1];
        self.count += 1;
        // `>=`: an interval shortened between records closes the current one at once.
        if self.count >= interval {
            let n = self.count as f64;
            self.time.push(time);
            self.displacement.push(wall.displacement);
            self.force.push([self.sum[0] / n, self.sum[1] / n]);
            (self.sum, self.count) = ([0.0; 2], 0);
        }
    }
}
