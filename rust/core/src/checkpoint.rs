//! Checkpoints: the whole state of a simulation (particles, bonds with their forces, contacts with
//! their shear history, walls, the pore fluid, the neighbour lists, records and time) in one
//! versioned binary file. Everything that decides the next step is saved, the Verlet and kernel
//! lists included, so a run continued from a checkpoint gives bit-identical results to the run
//! that was not interrupted. Only the thread pool is rebuilt (results do not depend on it).
//!
//! Layout: the magic bytes `SMSDEMCK`, the format version (u32), the payload's length (u64), the
//! payload (bincode of the simulation), and a 64-bit FNV-1a hash of the payload, all little-endian.
//! A truncated, corrupted or foreign file is refused with an error, never loaded as garbage.

use std::io::{Read, Write};

use crate::error::Error;
use crate::pool::thread_pool;
use crate::simulation::Simulation;

const MAGIC: &[u8; 8] = b"SMSDEMCK";
/// Bumped whenever the saved state changes shape; older files are refused with their version.
/// 2: the pore fluid keeps its number of diffusion sub-steps. 3: and its crack networks.
pub const VERSION: u32 = 3;

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

fn corrupt(message: impl Into<String>) -> Error {
    Error::invalid("checkpoint", message)
}

impl Simulation {
    /// Writes the whole state to `w`.
    pub fn save_checkpoint(&self, w: &mut impl Write) -> Result<(), Error> {
        let payload = bincode::serialize(self).map_err(|e| corrupt(format!("cannot encode the state: {e}")))?;
        let io = |e: std::io::Error| corrupt(format!("cannot write: {e}"));
        w.write_all(MAGIC).map_err(io)?;
        w.write_all(&VERSION.to_le_bytes()).map_err(io)?;
        w.write_all(&(payload.len() as u64).to_le_bytes()).map_err(io)?;
        w.write_all(&payload).map_err(io)?;
        w.write_all(&fnv1a(&payload).to_le_bytes()).map_err(io)?;
        w.flush().map_err(io)
    }

    /// Reads a state written by `save_checkpoint`.
    pub fn load_checkpoint(r: &mut impl Read) -> Result<Simulation, Error> {
        let mut bytes = Vec::new();
        r.read_to_end(&mut bytes).map_err(|e| corrupt(format!("cannot read: {e}")))?;
        if bytes.len() < 20 || &bytes[..8] != MAGIC {
            return Err(corrupt("not an smsdem checkpoint (no SMSDEMCK header)"));
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != VERSION {
            return Err(corrupt(format!("format version {version}; this smsdem reads version {VERSION}")));
        }
        let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes")) as usize;
        let body = &bytes[20..];
        if body.len() != len.saturating_add(8) {
            return Err(corrupt(format!("truncated or padded: {} payload bytes announced, {} present", len, body.len().saturating_sub(8))));
        }
        let (payload, hash) = body.split_at(len);
        if fnv1a(payload) != u64::from_le_bytes(hash.try_into().expect("8 bytes")) {
            return Err(corrupt("corrupted: the payload does not match its checksum"));
        }
        let mut sim: Simulation = bincode::deserialize(payload).map_err(|e| corrupt(format!("cannot decode the state: {e}")))?;
        sim.pool = thread_pool(sim.config.threads)?;
        Ok(sim)
    }
}
