//! The rows of `fmi_cycle` (`benches/common/rows.rs`), each run a fixed number of cycles after
//! a warm-up, timed, for a deterministic cost under an instruction counter:
//!
//! ```sh
//! cargo bench -p mooring-bench --bench fmi_cycle_count -- spread8_equivalent 20000
//! valgrind --tool=callgrind target/release/deps/fmi_cycle_count-HASH spread8_equivalent 2000
//! ```
//!
//! (arguments: a row label, or a substring of the labels, default all: `lumped_mass` is that
//! row alone, `lumped` both lumped-mass rows; the cycles, default 10000). With
//! two runs of different counts under callgrind, the difference of their instruction totals
//! over the difference of the counts is the cost of one cycle, set-up excluded.

#[path = "common/rows.rs"]
mod rows;

fn main() {
    // `cargo bench` passes `--bench`; the other arguments are ours.
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let filter = args.first().cloned().unwrap_or_default();
    let cycles: usize = match args.get(1).map(|s| s.parse()) {
        None => 10_000,
        Some(Ok(n)) => n,
        Some(Err(e)) => {
            eprintln!("the cycle count must be a whole number: {e}");
            std::process::exit(2)
        }
    };
    // A label given exactly is that row alone (`lumped_mass` is also part of
    // `spread8_lumped_mass`).
    let exact = rows::ROWS.iter().any(|r| r.3 == filter);
    for (var, default, kind, label, three_dof) in rows::ROWS {
        let chosen = if exact {
            label == filter
        } else {
            label.contains(filter.as_str())
        };
        if !chosen {
            continue;
        }
        let mut row = rows::Row::start(var, default, kind, three_dof);
        for _ in 0..cycles.min(100) {
            std::hint::black_box(row.cycle());
        }
        let t0 = std::time::Instant::now();
        for _ in 0..cycles {
            std::hint::black_box(row.cycle());
        }
        let per = t0.elapsed().as_secs_f64() / cycles.max(1) as f64;
        println!(
            "{label}: {cycles} cycles, {:.3} us per cycle (wall)",
            per * 1e6
        );
    }
}
