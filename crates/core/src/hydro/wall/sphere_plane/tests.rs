use super::*;

/// Brenner's (1961) Table 1: the normal drag factor at `alpha = 0.5 .. 3` (five digits).
#[test]
fn normal_translation_matches_brenners_table() {
    for (alpha, want) in [(0.5, 9.2518), (1.0, 3.0361), (1.5, 1.8375), (2.0, 1.4129), (2.5, 1.2220), (3.0, 1.1252)] {
        let got = normal_translation(alpha);
        assert!((got - want).abs() < 6e-5 * want, "alpha {alpha}: {got} vs {want}");
    }
}

/// Far from the wall the exact scalars are the inverse of the reflection series (Faxen; Happel & Brenner):
/// parallel mobility `1 - 9/16 x + 1/8 x^3 - 45/256 x^4 - 1/16 x^5 + O(x^6)`, normal
/// `1 - 9/8 x + 1/2 x^3 + O(x^4)`, rotation `1 - 5/16 x^3 + O(x^6)` and `1 - 1/8 x^3 + O(x^6)`, coupling
/// `yb = -x^4/8 (1 + O(x))`, `x = a / h`; tolerances are the next order with coefficient 1.
#[test]
fn far_field_is_the_reflection_series() {
    for h in [5.0, 10.0, 20.0] {
        let x: f64 = 1.0 / h;
        let s = exact(h - 1.0);
        let check = |name: &str, got: f64, mobility: f64, tol: f64| {
            assert!((got * mobility - 1.0).abs() < tol, "{name} at h = {h} a: {got} vs {}", 1.0 / mobility);
        };
        check(
            "ya",
            s.ya,
            1.0 - 9.0 / 16.0 * x + x.powi(3) / 8.0 - 45.0 / 256.0 * x.powi(4) - x.powi(5) / 16.0,
            x.powi(6),
        );
        check("xa", s.xa, 1.0 - 9.0 / 8.0 * x + x.powi(3) / 2.0, x.powi(4));
        check("yc", s.yc, 1.0 - 5.0 / 16.0 * x.powi(3), x.powi(6));
        check("xc", s.xc, 1.0 - x.powi(3) / 8.0, x.powi(6));
        let lead = -x.powi(4) / 8.0;
        assert!((s.yb / lead - 1.0).abs() < x, "yb at h = {h} a: {} vs {lead}", s.yb);
    }
}

/// Near contact the scalars take the lubrication forms: `xa = 1/xi - ln(xi)/5 + c` (Cox & Brenner 1967,
/// `c = 0.9713`), `xc -> zeta(3)` (Jeffery's series at contact), and `ya = -(8/15) ln xi + c_t`,
/// `-yb = -(2/15) ln xi - c_b`, `yc = -(2/5) ln xi + c_r` (O'Neill & Stewartson 1967; Goldman, Cox & Brenner
/// 1967a). The constants of the exact solution are 0.9543, 0.2573 and 0.3709, not GCB's 0.9588, 0.2526 and
/// 0.3817 (docs/physics.md §10.2); the tolerance is the next order, `xi ln(1/xi)`.
#[test]
fn lubrication_limits() {
    let zeta3 = 1.202_056_903_159_594;
    for xi in [1e-4, 1e-5] {
        let s = exact(xi);
        let l = xi.ln();
        let tol = 2.0 * xi * l.abs();
        for (name, got, want) in [
            ("xa", s.xa - 1.0 / xi + l / 5.0, 0.9713),
            ("xc", s.xc, zeta3),
            ("ya", s.ya + 8.0 / 15.0 * l, 0.9543),
            ("yb", s.yb - 2.0 / 15.0 * l, 0.2573),
            ("yc", s.yc + 0.4 * l, 0.3709),
        ] {
            assert!((got - want).abs() < tol + 1e-4, "{name} at xi {xi:e}: {got} vs {want}");
        }
    }
}

/// The coupling from the translation problem's torque equals the one from the rotation problem's force
/// (the reciprocal theorem), for gaps from 1e-5 to 10 radii.
#[test]
fn coupling_is_reciprocal() {
    for xi in [1e-5, 1e-3, 0.05, 0.7, 3.0, 10.0] {
        let alpha = (1.0f64 + xi).acosh();
        let (t, r) = (parallel_translation(alpha), parallel_rotation(alpha));
        assert!((t.torque - r.force).abs() < 1e-11 * t.torque.abs() + 1e-14, "xi {xi}: {} vs {}", t.torque, r.force);
    }
}

/// The tabulated scalars agree with the direct solution to 1e-9 of the values, the small coupling to 1e-9 of
/// the O(1) self scalars (the normal scalar below `xi = 1e-5` to 2e-8: its remainder is held there, and the
/// direct sum loses digits to `1/xi`).
#[test]
fn table_matches_direct_solution() {
    let t = super::super::table::table();
    for k in 0..120 {
        let xi = (1e-6f64.ln() + 2e7f64.ln() * (k as f64 + 0.37) / 120.0).exp();
        let (a, b) = (t.at(xi).to_array(), exact(xi).to_array());
        for f in 0..5 {
            let bound = if f == 0 && xi < 1e-5 { 2e-8 } else { 1e-9 };
            let e = (a[f] - b[f]).abs() / if f == 2 { 1.0 } else { b[f].abs() };
            assert!(e < bound, "scalar {f} at xi {xi:e}: {} vs {}", a[f], b[f]);
        }
    }
}
