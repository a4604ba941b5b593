//! Mission design functions (MODEL.md §9): orbit after exit, corridor,
//! gamma targeting and fidelity comparison. Filled by the design issue.

pub mod compare;
pub mod kepler;
pub mod orbit;
