//! The commands of the `dhd` binary, one file per family; `main.rs` parses the command line and calls them.

pub mod bench;
pub mod report;
pub mod scene;
pub mod study;
