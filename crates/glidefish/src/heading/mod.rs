//! Chapter 7: heading control of the gliding robotic fish with the tail fin (issue 12, in
//! progress). So far: the relative degree of the yaw output (§7.2).

pub mod regime;
pub mod relative_degree;
