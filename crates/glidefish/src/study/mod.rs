//! Studies: the computations behind `glidefish reproduce`, as typed results that any front
//! end can render. [`table_5_2`] sets the dissertation's steady spirals (Table 5.2, from
//! [`crate::reference`]) beside the spirals the library computes.

pub mod table_5_2;
