//! Contact laws between touching bodies.
pub mod linear;
