//! Wall-clock and CPU time of the full `mooring report` (the paper's whole test matrix: 14
//! lumped-mass simulations, 54 fits, the figures and the documents), on all cores (rayon).
//!
//! `cargo bench -p mooring-bench --bench report` runs it `REPORT_BENCH_RUNS` times (default 3) into
//! `target/bench-report/` and prints each run and the fastest; `-- --quick` times the
//! `--quick` settings instead. A bench binary rather than criterion: one run takes seconds.
use mooring_cli::report::{self, NoProgress, Settings};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    // `cargo test -p mooring-bench --benches` passes `--test`: one quick run only, to check the bench works.
    let test_mode = args.iter().any(|a| a == "--test");
    let quick = test_mode || args.iter().any(|a| a == "--quick");
    let runs: usize = if test_mode {
        1
    } else {
        std::env::var("REPORT_BENCH_RUNS")
            .ok()
            .and_then(|s| s.parse().ok())
            .filter(|&n| n > 0)
            .unwrap_or(3)
    };
    let settings = if quick {
        Settings::quick()
    } else {
        Settings::full()
    };
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/bench-report");
    let threads = rayon::current_num_threads();
    let label = if quick { "quick" } else { "full" };
    let mut best = f64::INFINITY;
    for run in 1..=runs {
        let cpu0 = mooring_fmu::cputime::process();
        let t0 = Instant::now();
        let rep = report::generate(&settings, &out, &NoProgress).expect("the report runs");
        let wall = t0.elapsed().as_secs_f64();
        let cpu = cpu0.and_then(|c0| mooring_fmu::cputime::process().map(|c1| c1 - c0));
        best = best.min(wall);
        println!(
            "report ({label}) run {run}/{runs}: {} cases, {} lumped-mass simulations, \
             wall {wall:.2} s, CPU {} on {threads} threads",
            rep.cases.len(),
            rep.simulations,
            cpu.map_or("n/a".to_string(), |c| format!("{c:.2} s")),
        );
    }
    println!("report ({label}): fastest wall time of {runs}: {best:.2} s");
}
