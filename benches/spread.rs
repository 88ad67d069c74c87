//! Cost of one evaluation + advance of the spread's composed equivalent model
//! ([`mooring_fmu::identification::spread::composed`], the FMU's hot path in the spread's
//! equivalent mode) for spread8 and turret3, each identified once with a shortened
//! experiment (200 s window: the coefficients' values do not change the cost), driven along
//! the validation motion.
//!
//! `cargo bench -p mooring-bench --bench spread`
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use mooring_fmu::identification::memory::identify::MemoryOptions;
use mooring_fmu::identification::spread::identify::{LineSetup, DEFAULT_DRIFT, DEFAULT_PEAK};
use mooring_fmu::identification::spread::system::identify_spread;
use mooring_fmu::identification::spread::validate::validation_motion;
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::model::ForceModel;
use mooring_fmu::physics::statics::Loads;

fn step(c: &mut Criterion) {
    for name in ["spread8", "turret3"] {
        let cfg = SystemConfig::from_file(format!(
            "{}/../examples/{name}.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        let setup = LineSetup::new(DEFAULT_DRIFT, DEFAULT_PEAK, DEFAULT_PEAK, 200.0);
        let fit = identify_spread(&cfg, &setup, &MemoryOptions::default(), &|_, _| {}).unwrap();
        let mut model = fit.model();
        let motion = validation_motion();
        let samples: Vec<_> = (0..1000)
            .map(|k| motion.eval(100.0 + 0.05 * k as f64))
            .collect();
        model.initialize(&samples[0]).unwrap();
        let mut out = Loads {
            fx: 0.0,
            fy: 0.0,
            fz: 0.0,
            mz: 0.0,
            tensions: Vec::with_capacity(cfg.lines.len()),
        };
        let mut k = 0usize;
        c.bench_function(&format!("{name} equivalent loads + advance"), |b| {
            b.iter(|| {
                let m = &samples[k % samples.len()];
                k += 1;
                model.loads(black_box(m), &mut out).unwrap();
                model.advance(m, 0.05).unwrap();
                black_box(out.fx)
            })
        });
    }
}

criterion_group!(benches, step);
criterion_main!(benches);
