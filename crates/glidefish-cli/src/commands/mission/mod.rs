//! `glidefish mission ...`: missions (issue 14).

pub mod plan;
