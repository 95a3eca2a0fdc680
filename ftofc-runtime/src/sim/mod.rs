//! Simulation (placeholder, owned by the simulation work).
