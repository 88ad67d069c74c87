//! Cost of one host cycle through the C ABI (`benches/common/rows.rs`): `fmi2SetReal` (x, v, a)
//! + `fmi2DoStep` (h = 0.1 s) + `fmi2GetReal` (Fx), in each mode, and in the equivalent mode of
//!   the memory-model FMU, row `memory` (a version-2 coefficient file). Rows
//!   `spread8_equivalent` and `spread8_lumped_mass`: Spread8.fmu in three degrees of
//!   freedom, the cycle `fmi2SetReal` (the nine motion inputs) + `fmi2DoStep` + `fmi2GetReal`
//!   (Fx, Fy, Mz).
//!
//! ```sh
//! make bench   # cargo bench -p mooring-bench --bench fmi_cycle
//! ```
//!
//! `fmi_cycle_count` runs the same rows a fixed number of cycles (for instruction counts).

#[path = "common/rows.rs"]
mod rows;

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    for (var, default, kind, label, three_dof) in rows::ROWS {
        let mut row = rows::Row::start(var, default, kind, three_dof);
        c.bench_function(&format!("fmi_cycle/{label}"), |b| {
            b.iter(|| black_box(row.cycle()))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
