//! The validation cases of `dhd validate`, at the reduced (seeded) sample sizes of `--quick`.
//! Each check's tolerance is stated in the report: round-off for exact results, a multiple of the
//! standard error (with the number of samples) for stochastic ones.

use dhd::validation::{markdown, run_cases, Effort};

fn case(name: &str) {
    let reports = run_cases(&[name.to_string()], Effort::Quick, None, false).expect("known case");
    let table = markdown(&reports);
    assert!(reports.iter().all(|r| r.passed()), "validation case {name} failed:\n{table}");
}

#[test]
fn stokes_drag() {
    case("stokes_drag");
}

#[test]
fn rpy_pair() {
    case("rpy_pair");
}

#[test]
fn rpy_positive_definite() {
    case("rpy_positive_definite");
}

#[test]
fn stokes_einstein() {
    case("stokes_einstein");
}

#[test]
fn ou_process() {
    case("ou_process");
}

#[test]
fn coupled_diffusion() {
    case("coupled_diffusion");
}

#[test]
fn two_spheres() {
    case("two_spheres");
}

#[test]
fn batchelor_mobility() {
    case("batchelor_mobility");
}

#[test]
fn three_spheres() {
    case("three_spheres");
}

#[test]
fn clusters() {
    case("clusters");
}

#[test]
fn shear_pair() {
    case("shear_pair");
}

#[test]
fn einstein() {
    case("einstein");
}

#[test]
fn brownian_stress() {
    case("brownian_stress");
}

#[test]
fn fractal() {
    case("fractal");
}

#[test]
fn contact() {
    case("contact");
}

#[test]
fn schemes() {
    case("schemes");
}

#[test]
fn deterministic_limit() {
    case("deterministic_limit");
}

#[test]
fn pair_equilibrium() {
    case("pair_equilibrium");
}

#[test]
fn rigid_bodies() {
    case("rigid_bodies");
}

#[test]
fn distance_joints() {
    case("distance_joints");
}

#[test]
fn collector_flow() {
    case("collector_flow");
}

#[test]
fn sphere_wall() {
    case("sphere_wall");
}

#[test]
fn wall_approach() {
    case("wall_approach");
}

#[test]
fn wall_diffusion() {
    case("wall_diffusion");
}

#[test]
fn sedimentation_equilibrium() {
    case("sedimentation_equilibrium");
}

#[test]
fn collision_efficiency() {
    case("collision_efficiency");
}

#[test]
fn filtration_limits() {
    case("filtration_limits");
}
