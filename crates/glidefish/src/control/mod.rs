//! Controllers, observers and filters as plain state machines (no simulator access), so that they can later run on the robot.
pub mod filters;
pub mod glide;
pub mod observer;
pub mod passivity;
pub mod pid;
