//! `cargo bench`: the same kernel timings as `dhd bench` (plain timing harness; the full criterion
//! study is issue 6).

fn main() {
    let peak = dhd::bench::gemm_peak(2000);
    let rows: Vec<_> = [10, 100, 500].iter().map(|&n| dhd::bench::measure(n)).collect();
    println!("{}", dhd::bench::table(&rows, peak));
}
