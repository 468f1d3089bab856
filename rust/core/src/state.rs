//! Particle arrays, struct of arrays: 2D disks of unit thickness (physics.md, conventions).
//!
//! Index `k` of every array is particle `k`. Velocities live at half steps (PFC's centred
//! difference): between steps they are v(n - 1/2) for the coming step n.

/// Out-of-plane thickness of every disk and wall, m. Forces are N per metre of thickness.
pub const THICKNESS: f64 = 1.0;

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Particles {
    /// Centre positions, m.
    pub position: Vec<[f64; 2]>,
    /// Translational velocities at the last half step, m/s (prescribed for fixed particles).
    pub velocity: Vec<[f64; 2]>,
    /// Rotation angles, rad (counter-clockwise positive).
    pub rotation: Vec<f64>,
    /// Angular velocities at the last half step, rad/s.
    pub angular_velocity: Vec<f64>,
    /// Radii, m.
    pub radius: Vec<f64>,
    /// Masses, kg (per metre of thickness).
    pub mass: Vec<f64>,
    /// Moments of inertia about the centre, kg m^2 (per metre of thickness).
    pub inertia: Vec<f64>,
    /// Fixed particles move with their prescribed velocity and ignore forces.
    pub fixed: Vec<bool>,
    /// Resultant force of the last step (bonds, contacts, walls and the pore pressure), before
    /// damping, N/m.
    pub force: Vec<[f64; 2]>,
    /// Resultant moment of the last step, before damping, N m/m.
    pub torque: Vec<f64>,
}

/// Mass of a disk of radius `r` (m) and density `density` (kg/m^3): rho pi r^2 t, kg.
pub fn disk_mass(density: f64, r: f64) -> f64 {
    density * std::f64::consts::PI * r * r * THICKNESS
}

/// Moment of inertia of a solid disk about its centre: m r^2 / 2, kg m^2.
pub fn disk_inertia(mass: f64, r: f64) -> f64 {
    0.5 * mass * r * r
}

impl Particles {
    /// Disks at rest (unless `velocity` is given) with masses from one density, kg/m^3.
    pub fn new(
        position: Vec<[f64; 2]>,
        radius: Vec<f64>,
        density: f64,
        velocity: Vec<[f64; 2]>,
        angular_velocity: Vec<f64>,
        fixed: Vec<bool>,
    ) -> Self {
        let n = position.len();
        let mass: Vec<f64> = radius.iter().map(|&r| disk_mass(density, r)).collect();
        let inertia = mass.iter().zip(&radius).map(|(&m, &r)| disk_inertia(m, r)).collect();
        Particles {
            position,
            velocity,
            rotation: vec![0.0; n],
            angular_velocity,
            radius,
            mass,
            inertia,
            fixed,
            force: vec![[0.0; 2]; n],
            torque: vec![0.0; n],
        }
    }

    pub fn len(&self) -> usize {
        self.position.len()
    }

    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}

/// One parallel bond: the pair it joins, its fixed geometry and strengths, and what it carries.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Bond {
    pub i: u32,
    pub j: u32,
    pub geometry: crate::bond::parallel::BondGeometry,
    pub strength: crate::bond::parallel::BondStrength,
    /// Forces now; for a broken bond, those at failure until the crack is recorded, then zero.
    pub load: crate::bond::parallel::BondLoad,
    pub intact: bool,
}

/// One entry of the Verlet pair list (i < j): a linear contact while the disks overlap, and the
/// index of the pair's bond (`forces::NO_BOND` for none).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Contact {
    pub i: u32,
    pub j: u32,
    pub bond: u32,
    /// Normal force, N/m, compression positive.
    pub normal: f64,
    /// Shear force on j along s, N/m (the history carried from step to step).
    pub shear: f64,
}
