fn main() {
    for ro in [2.0001f64, 2.01, 2.5, 4.0, 10.0] {
        let al = (0.5 * ro).acosh();
        let mut s = 0.0;
        for n in 1..100000 {
            let nf = n as f64; let k = 2.0*nf+1.0;
            let num = 4.0 * ((nf+0.5)*al).cosh().powi(2) + k*k*al.sinh().powi(2);
            let den = 2.0 * (k*al).sinh() - k * (2.0*al).sinh();
            if !(num/den).is_finite() { break; }
            let t = nf*(nf+1.0)/((2.0*nf-1.0)*(2.0*nf+3.0)) * (num/den - 1.0);
            s += t; if t.abs() < 1e-16*s.abs() && n > 10 { break; }
        }
        println!("{ro}: {}", 4.0/3.0*al.sinh()*s);
    }
}
