//! Studies: the computations behind `glidefish reproduce`, as typed results that any front
//! end can render. [`table_4_1`] and [`table_5_2`] set the dissertation's steady glides and
//! spirals (Tables 4.1 and 5.2, from [`crate::reference`]) beside the ones the library
//! computes; [`table_4_2`] does so for the scaling study of §4.3 (Table 4.2, and the curve of
//! Figs 4.1–4.2).

pub mod table_4_1;
pub mod table_4_2;
pub mod table_5_2;
