//! Neighbour search: a uniform cell grid and the Verlet lists built from it.
pub mod grid;
pub mod verlet;
