use super::*;
use nalgebra::Matrix3;

/// Blake's (1971) tensor for a wall at `z = 0`, times `8 pi mu`, image part only (the free Stokeslet
/// `S(x - y)` left out): velocity at `x` per unit force at `y`, written out independently of `translation`.
fn blake_image(x: &Vector3<f64>, y: &Vector3<f64>) -> Matrix3<f64> {
    let h = y.z;
    let rr = Vector3::new(x.x - y.x, x.y - y.y, x.z + h);
    let r = rr.norm();
    let stokeslet = |v: &Vector3<f64>| Matrix3::identity() / v.norm() + v * v.transpose() / v.norm().powi(3);
    let mut g = -stokeslet(&rr);
    let d = |i: usize, k: usize| if i == k { 1.0 } else { 0.0 };
    let p = [1.0, 1.0, -1.0];
    for i in 0..3 {
        for j in 0..3 {
            // d/dR_j of h R_i/R^3 - (delta_i3/R + R_i R_3/R^3)
            let dphi = h * (d(i, j) / r.powi(3) - 3.0 * rr[i] * rr[j] / r.powi(5)) + d(i, 2) * rr[j] / r.powi(3)
                - (d(i, j) * rr.z + rr[i] * d(j, 2)) / r.powi(3)
                + 3.0 * rr[i] * rr.z * rr[j] / r.powi(5);
            g[(i, j)] += 2.0 * h * p[j] * dphi;
        }
    }
    g
}

fn full_blake(x: &Vector3<f64>, y: &Vector3<f64>) -> Matrix3<f64> {
    let r = x - y;
    Matrix3::identity() / r.norm() + r * r.transpose() / r.norm().powi(3) + blake_image(x, y)
}

#[test]
fn blake_tensor_vanishes_on_the_wall() {
    let y = Vector3::new(0.3, -0.2, 1.7);
    for x in [Vector3::new(0.0, 0.0, 0.0), Vector3::new(2.0, -1.0, 0.0), Vector3::new(-0.4, 5.0, 0.0)] {
        let g = full_blake(&x, &y);
        assert!(g.abs().max() < 1e-14, "{g}");
    }
}

const H: f64 = 0.02;
/// Fifth-order central second derivative along `e` of `f` at `p`.
fn d2(f: &dyn Fn(&Vector3<f64>) -> Matrix3<f64>, p: &Vector3<f64>, e: &Vector3<f64>) -> Matrix3<f64> {
    let at = |s: f64| f(&(p + e * (s * H)));
    (-at(2.0) + at(1.0) * 16.0 - at(0.0) * 30.0 + at(-1.0) * 16.0 - at(-2.0)) / (12.0 * H * H)
}
fn d1(f: &dyn Fn(&Vector3<f64>) -> Matrix3<f64>, p: &Vector3<f64>, e: &Vector3<f64>) -> Matrix3<f64> {
    let at = |s: f64| f(&(p + e * (s * H)));
    (at(-2.0) - at(-1.0) * 8.0 + at(1.0) * 8.0 - at(2.0)) / (12.0 * H)
}
fn laplacian(f: &dyn Fn(&Vector3<f64>) -> Matrix3<f64>, p: &Vector3<f64>) -> Matrix3<f64> {
    [Vector3::x(), Vector3::y(), Vector3::z()].iter().map(|e| d2(f, p, e)).sum()
}
fn eps(i: usize, j: usize, k: usize) -> f64 {
    match (i, j, k) {
        (0, 1, 2) | (1, 2, 0) | (2, 0, 1) => 1.0,
        (0, 2, 1) | (2, 1, 0) | (1, 0, 2) => -1.0,
        _ => 0.0,
    }
}
/// `out_km = 1/2 eps_kpq d_p f_qm` (curl on the row index).
fn half_curl_rows(f: &dyn Fn(&Vector3<f64>) -> Matrix3<f64>, p: &Vector3<f64>) -> Matrix3<f64> {
    let es = [Vector3::x(), Vector3::y(), Vector3::z()];
    let d: Vec<Matrix3<f64>> = es.iter().map(|e| d1(f, p, e)).collect();
    Matrix3::from_fn(|k, m| {
        (0..3).flat_map(|pp| (0..3).map(move |q| (pp, q))).map(|(pp, q)| 0.5 * eps(k, pp, q) * d[pp][(q, m)]).sum()
    })
}

/// The closed forms are Blake's tensor with the Faxen operators of both spheres and its curls, for unequal
/// radii; the finite differences (fourth order, step 0.02) agree to about 1e-7 of the terms.
#[test]
fn closed_forms_are_blakes_tensor_with_faxen_operators() {
    let cases = [
        (1.0, 0.4, Vector3::new(0.3, -0.2, 1.6), Vector3::new(-0.5, 0.9, 2.3)),
        (0.5, 1.3, Vector3::new(1.0, 0.4, 1.4), Vector3::new(-1.1, -0.7, 2.0)),
        (0.8, 0.8, Vector3::new(0.0, 0.0, 1.2), Vector3::new(0.6, 0.1, 1.1)),
    ];
    for (a, b, x, y) in cases {
        let g = |x: &Vector3<f64>, y: &Vector3<f64>| blake_image(x, y);
        let lap_y = |x: &Vector3<f64>, y: &Vector3<f64>| laplacian(&|yy| g(x, yy), y);
        let faxen_y = |x: &Vector3<f64>, y: &Vector3<f64>| g(x, y) + lap_y(x, y) * (b * b / 6.0);
        let faxen_x = |x: &Vector3<f64>, y: &Vector3<f64>| g(x, y) + laplacian(&|xx| g(xx, y), x) * (a * a / 6.0);
        let tt = faxen_y(&x, &y) + laplacian(&|xx| faxen_y(xx, &y), &x) * (a * a / 6.0);
        let rt = half_curl_rows(&|xx| faxen_y(xx, &y), &x);
        // translation at x per torque at y: 1/2 eps_mrs d_yr (faxen_x)_ks, i.e. the curl on the column index
        let tr = half_curl_rows(&|yy| faxen_x(&x, yy).transpose(), &y).transpose();
        let rr = half_curl_rows(&|yy| half_curl_rows(&|xx| g(xx, yy), &x).transpose(), &y).transpose();
        let scale = |m: &Matrix3<f64>| m.abs().max();
        for (name, fd, closed) in [
            ("tt", tt, translation(a, b, &x, &y)),
            ("rt", rt, rotation_from_force(b, &x, &y)),
            ("tr", tr, rotation_from_force(a, &y, &x).transpose()),
            ("rr", rr, rotation_from_torque(&x, &y)),
        ] {
            let err = scale(&(fd - closed)) / scale(&closed);
            assert!(err < 2e-6, "{name} (a {a}, b {b}): relative error {err:e}\nfd {fd}\nclosed {closed}");
        }
    }
}

/// The self mobility near a wall (Swan & Brady 2007): parallel `1 - 9/16 x + 1/8 x^3 - 1/16 x^5`, normal
/// `1 - 9/8 x + 1/2 x^3 - 1/8 x^5` (of `1/(6 pi mu a)`), rotation `1 - 5/16 x^3` and `1 - 1/8 x^3` (of
/// `1/(8 pi mu a^3)`), coupling `(3/32) x^4 / (6 pi mu a^2)`, `x = a/h`.
#[test]
fn self_mobility_series() {
    let (a, mu) = (0.7, 0.9);
    for h in [0.7, 1.0, 2.5, 9.0] {
        let x = a / h;
        let p = Vector3::new(0.2, -0.3, h);
        let b = image_blocks(a, a, &p, &p, mu);
        let t = 1.0 / (6.0 * PI * mu * a);
        let r = 1.0 / (8.0 * PI * mu * a.powi(3));
        let close =
            |got: f64, want: f64| assert!((got - want).abs() < 1e-13 * want.abs().max(t), "{got} vs {want} at h {h}");
        close(t + b.tt[(0, 0)], t * (1.0 - 9.0 / 16.0 * x + x.powi(3) / 8.0 - x.powi(5) / 16.0));
        close(t + b.tt[(1, 1)], t * (1.0 - 9.0 / 16.0 * x + x.powi(3) / 8.0 - x.powi(5) / 16.0));
        close(t + b.tt[(2, 2)], t * (1.0 - 9.0 / 8.0 * x + x.powi(3) / 2.0 - x.powi(5) / 8.0));
        close(r + b.rr[(0, 0)], r * (1.0 - 5.0 / 16.0 * x.powi(3)));
        close(r + b.rr[(2, 2)], r * (1.0 - x.powi(3) / 8.0));
        // a force along +x turns the sphere about +y, as rolling would
        let c = 3.0 / 32.0 * x.powi(4) / (6.0 * PI * mu * a * a);
        assert!((b.rt[(1, 0)] - c).abs() < 1e-13 * c && (b.rt[(0, 1)] + c).abs() < 1e-13 * c, "{}", b.rt);
        assert!((b.tr - b.rt.transpose()).abs().max() < 1e-13 * c);
    }
}

fn assembled(walls: &[Plane], x: &[Vector3<f64>], a: &[f64], mu: f64) -> faer::Mat<f64> {
    let n = x.len();
    let mut m = faer::Mat::zeros(6 * n, 6 * n);
    RpyWalls::new(walls).assemble_lower(m.as_mut(), x, a, mu);
    for i in 0..6 * n {
        for j in i + 1..6 * n {
            m[(i, j)] = m[(j, i)];
        }
    }
    m
}

fn min_eigenvalue(m: &faer::Mat<f64>) -> f64 {
    let e = m.self_adjoint_eigenvalues(faer::Side::Lower).expect("eigenvalues");
    e.iter().cloned().fold(f64::INFINITY, f64::min)
}

/// The lower triangle assembled column by column is the transpose of the blocks taken the other way round
/// (the matrix is symmetric), and a tilted wall gives the rotated matrix.
#[test]
fn symmetric_and_frame_independent() {
    let (mu, a) = (1e-3, [1.0, 0.5, 1.4]);
    let x = [Vector3::new(0.0, 0.0, 1.3), Vector3::new(1.2, 0.4, 0.9), Vector3::new(-0.8, 2.1, 2.0)];
    let floor = Plane { point: Vector3::zeros(), normal: Vector3::z() };
    let m = assembled(std::slice::from_ref(&floor), &x, &a, mu);
    for i in 0..3 {
        for j in 0..3 {
            let b = image_blocks(a[i], a[j], &x[i], &x[j], mu);
            let bt = image_blocks(a[j], a[i], &x[j], &x[i], mu);
            let s = b.tt.abs().max();
            assert!((b.tt - bt.tt.transpose()).abs().max() < 1e-14 * s);
            assert!((b.rr - bt.rr.transpose()).abs().max() < 1e-14 * s);
            assert!((b.rt - bt.tr.transpose()).abs().max() < 1e-14 * s);
        }
    }
    // the same configuration about a tilted wall through a shifted point
    let q = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(Vector3::new(1.0, 2.0, -0.5)), 0.8);
    let shift = Vector3::new(3.0, -1.0, 2.0);
    let tilted = Plane { point: shift, normal: q * Vector3::z() };
    let xt: Vec<Vector3<f64>> = x.iter().map(|p| q * p + shift).collect();
    let mt = assembled(&[tilted], &xt, &a, mu);
    let big = nalgebra::DMatrix::from_fn(18, 18, |i, j| if i / 3 == j / 3 { q.matrix()[(i % 3, j % 3)] } else { 0.0 });
    let m0 = nalgebra::DMatrix::from_fn(18, 18, |i, j| m[(i, j)]);
    let want = &big * m0 * big.transpose();
    let err = (0..18)
        .flat_map(|i| (0..18).map(move |j| (i, j)))
        .map(|(i, j)| (mt[(i, j)] - want[(i, j)]).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-12 * m[(0, 0)], "{err:e}");
}

/// Positive definite for random packings of unequal spheres near a wall (overlapping each other and the wall,
/// heights from 0.9 a), and in a channel 4 largest radii wide (spheres apart or in slight contact: the
/// superposition of two walls is not positive definite for every overlapping heap).
#[test]
fn positive_definite_near_walls() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let floor = Plane { point: Vector3::zeros(), normal: Vector3::z() };
    let roof = Plane { point: Vector3::new(0.0, 0.0, 4.0), normal: -Vector3::z() };
    for trial in 0..40 {
        let channel = trial % 2 == 1;
        let (mut a, mut x) = (Vec::new(), Vec::<Vector3<f64>>::new());
        while a.len() < 12 {
            let ai = rng.random_range(0.3..1.0);
            let z =
                if channel { rng.random_range(0.99 * ai..4.0 - 0.99 * ai) } else { ai * rng.random_range(0.9..2.5) };
            let p = Vector3::new(rng.random_range(-2.5..2.5), rng.random_range(-2.5..2.5), z);
            if !channel || x.iter().zip(&a).all(|(q, aj)| (p - q).norm() > 0.99 * (ai + aj)) {
                a.push(ai);
                x.push(p);
            }
        }
        let walls = if channel { vec![floor.clone(), roof.clone()] } else { vec![floor.clone()] };
        let m = assembled(&walls, &x, &a, 1.0);
        let lo = min_eigenvalue(&m);
        assert!(lo > 0.0, "trial {trial} ({} walls): smallest eigenvalue {lo:e}", walls.len());
    }
}

/// At the centre of a channel 4 radii wide the superposed resistances give a parallel self mobility of
/// 0.578 of the bulk value; Faxen's series for a sphere midway between two walls,
/// `1 - 1.004 x + 0.418 x^3 + 0.21 x^4 - 0.169 x^5` (`x = a / half-width = 1/2`), gives 0.558: the
/// approximation's error there is 3.5 % (docs/physics.md §10.1).
#[test]
fn channel_centre_against_faxen() {
    let (a, mu) = (1.0, 1.0);
    let floor = Plane { point: Vector3::zeros(), normal: Vector3::z() };
    let roof = Plane { point: Vector3::new(0.0, 0.0, 4.0), normal: -Vector3::z() };
    let m = assembled(&[floor, roof], &[Vector3::new(0.0, 0.0, 2.0)], &[a], mu);
    let got = m[(0, 0)] * 6.0 * PI * mu * a;
    let x: f64 = 0.5;
    let faxen = 1.0 - 1.004 * x + 0.418 * x.powi(3) + 0.21 * x.powi(4) - 0.169 * x.powi(5);
    assert!((got - 0.5778).abs() < 5e-4, "{got}");
    assert!((got / faxen - 1.0 - 0.035).abs() < 0.005, "{got} vs {faxen}");
}
