//! The integration tests, one program: each module is the tests of one part (its own doc says which).
//! One binary rather than one per file because every test binary is linked against the whole library with
//! thin LTO, which was most of `.ci/run`'s time from a fresh clone. `tests/alloc.rs` (a global allocator),
//! `tests/h5md.rs` and `tests/mpi.rs` (optional features, `cargo test --features F --test F`) stay apart.
//! One module's tests: `cargo test --release --test suite walls::`.

mod common;

mod blocks;
mod cli;
mod collector;
mod drift;
mod examples;
mod faults;
mod fixed;
mod flows;
mod fuzz;
mod iterative;
mod iterative_lubrication;
mod lamb;
mod lubrication;
mod plan;
mod planner;
mod restart;
mod shards;
mod solve_paths;
mod sticky;
mod study_collision;
mod study_filtration;
mod sweep;
mod validation;
mod van_der_waals;
mod walls;
