//! Bond laws between cemented bodies.
pub mod parallel;
