//! Files in and out: every input file is read through one capped reader ([`input`]), every
//! output file is written through one writer ([`output`]) that renames a temporary sibling
//! into place only where that is safe (a regular file, or nothing yet), writes straight into
//! character devices and FIFOs, follows symbolic links to their targets, checks every write,
//! flush and fsync, and cleans the temporary files that killed processes left behind.
//!
//! The library does no other file I/O, except the ensemble runner's partial file, checkpoint
//! and lock ([`crate::ensemble::runner`]), which use these two modules too.

pub mod input;
pub mod output;
pub(crate) mod toml_text;
