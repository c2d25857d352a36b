//! The examples run as tests, so the code the crate docs show is code that works.

#[path = "../../examples/first_steps.rs"]
mod first_steps;

#[test]
fn first_steps_settles_at_stokes_velocity() {
    first_steps::main();
}
