fn main() {
    let t = std::time::Instant::now();
    let _ = dhd::hydro::twobody::functions::tables();
    println!("tables {:?}", t.elapsed());
    let t = std::time::Instant::now();
    let a = dhd::hydro::twobody::AtRatio::new(1.0);
    println!("per ratio {:?}", t.elapsed());
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    for i in 0..1000 { acc += a.at(2.0 + 1e-3 * i as f64).xa11; }
    println!("per eval {:?} {acc}", t.elapsed() / 1000);
}
