//! Cost of one evaluation of the identified model (the FMU's hot path), and of a whole
//! identification (lumped-mass run + fit) of the slack system, S10020.
//!
//! `cargo bench -p mooring-bench --bench identify`
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use mooring_fmu::identification::basis::odd_terms;
use mooring_fmu::identification::equivalent::EquivalentModel;
use mooring_fmu::identification::experiment::{identify_system, Setup, DEFAULT_OUTPUT_DT};
use mooring_fmu::identification::signal::{Multisine, Signal};
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::model::Surge;
use std::time::Duration;

fn evaluation(c: &mut Criterion) {
    for order in [3u8, 5] {
        let terms = odd_terms(order).unwrap();
        let coefficients: Vec<f64> = (0..terms.len()).map(|n| 1e4 / (1.0 + n as f64)).collect();
        let m = EquivalentModel::new(terms, coefficients).unwrap();
        let s = Surge {
            x: 12.5,
            v: -1.3,
            a: 0.7,
        };
        c.bench_function(&format!("evaluate order {order}"), |b| {
            b.iter(|| m.evaluate(black_box(s)))
        });
    }
}

fn end_to_end(c: &mut Criterion) {
    let cfg = SystemConfig::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/slack.json"
    ))
    .unwrap();
    let signal = Signal::identification(100.0, 20.0, Some(Multisine::with_peak(3.0)), 40.0);
    let setup = Setup::new(signal, DEFAULT_OUTPUT_DT, 800.0);
    let terms = odd_terms(3).unwrap();
    let mut g = c.benchmark_group("identify slack S10020 order 3");
    g.sample_size(10).measurement_time(Duration::from_secs(15));
    g.bench_function("simulate 840 s + fit", |b| {
        b.iter(|| identify_system(&cfg, &setup, &terms, None, &|_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, evaluation, end_to_end);
criterion_main!(benches);
