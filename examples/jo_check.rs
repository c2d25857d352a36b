use dhd::hydro::twobody::functions::singular;
use dhd::hydro::twobody::Scalars;
use nalgebra::Vector3;
fn main() {
    for lam in [0.1f64, 0.5, 1.0, 2.0, 5.0] {
        let mk = |l: f64| { let g = singular(l); Scalars { xa11: 0.0, xa12: 0.0, ya11: g[2][1], ya12: g[3][1], yb11: g[4][1], yb12: g[5][1], xc11: 0.0, xc12: 0.0, yc11: g[8][1], yc12: g[9][1] } };
        let m = dhd::hydro::lubrication::assemble(1.0, lam, &Vector3::new(-(1.0+lam)*1.5, 0.0, 0.0), &mk(lam), &mk(1.0/lam), 1.0);
        let ev = m.symmetric_eigenvalues();
        let mut v: Vec<f64> = ev.iter().cloned().collect(); v.sort_by(|a,b| a.partial_cmp(b).unwrap());
        println!("lambda {lam}: {:?}", &v[..4]);
    }
}
