//! smsdem core: a 2D bonded-particle discrete element engine.
//!
//! It reproduces PFC's "linearpbond" model (Potyondy & Cundall 2004): disks of unit thickness joined
//! by a linear frictional contact and, while intact, a parallel bond, integrated with PFC's centred
//! difference scheme and local damping. The cutting study it serves is Dai, Li & Li (2022),
//! J. Mar. Sci. Eng. 10(9) 1306; every equation and decision is in `docs/physics.md` of the team's
//! shared documents, section 1.
//!
//! Layout: laws are pure functions of one pair (`contact::linear`, `bond::parallel`); the loops over
//! pairs are in `forces`; one time step is `step::Simulation::step`. No Python anywhere.

pub mod bond;
pub mod checkpoint;
pub mod contact;
pub mod csr;
pub mod error;
pub mod fluid;
pub mod forces;
pub mod fragments;
pub mod gather;
pub mod gpu;
pub mod integrate;
pub mod kinematics;
pub mod neighbor;
pub mod pool;
pub mod record;
pub mod simulation;
pub mod state;
pub mod step;
pub mod timestep;
pub mod validate;
pub mod wall;

pub use bond::parallel::{BondStrength, ParallelBond};
pub use contact::linear::LinearContact;
pub use error::Error;
pub use record::{Crack, CrackMode, Energy};
pub use simulation::{BondInput, Config, ParticleInput, Simulation};
pub use wall::Wall;
