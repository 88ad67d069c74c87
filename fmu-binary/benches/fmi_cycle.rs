//! Cost of one host cycle through the C ABI: `fmi2SetReal` (x, v, a) + `fmi2DoStep` (h = 0.1 s)
//! + `fmi2GetReal` (Fx), in each mode, and in the equivalent mode of the memory-model FMU,
//!   row `memory` (a version-2 coefficient file, issue 12).
//!
//! The exported `extern "C"` functions are called directly from this crate's rlib (the same
//! code as in `Mooring.so`), with the resources of the packaged FMUs (`MOORING_FMU`, default
//! `target/fmu/Mooring.fmu`, and `MOORING_MEMORY_FMU`, default `target/fmu/MooringMemory.fmu`;
//! `make fmu-package` builds both).
//!
//! ```sh
//! make bench   # cargo bench -p mooring-fmu-binary --bench fmi_cycle
//! ```

use criterion::{criterion_group, criterion_main, Criterion};
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use mooring_fmu::fmu::ffi::{fmi2CallbackFunctions, fmi2Status_fmi2OK, fmi2Type_fmi2CoSimulation};
use mooring_fmu::fmu::variables::{VR_A, VR_FX, VR_MODEL, VR_V, VR_X};
use mooring_fmu_binary::*;
use std::ffi::CString;
use std::hint::black_box;

fn import(var: &str, default: &str) -> Fmi2Import {
    let path = std::env::var(var)
        .unwrap_or_else(|_| format!("{}/../target/fmu/{default}", env!("CARGO_MANIFEST_DIR")));
    fmi::import::from_path(&path)
        .unwrap_or_else(|e| panic!("cannot import {path} ({e}); build it with `make fmu-package`"))
}

fn bench(c: &mut Criterion) {
    let default = import("MOORING_FMU", "Mooring.fmu");
    let memory = import("MOORING_MEMORY_FMU", "MooringMemory.fmu");
    let name = CString::new("bench").unwrap();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let h = 0.1;
    for (imp, kind, label) in [
        (&default, 1, "equivalent"),
        (&memory, 1, "memory"),
        (&default, 3, "quasi_static"),
        (&default, 2, "lumped_mass"),
    ] {
        let guid = CString::new(imp.model_description().guid.as_str()).unwrap();
        let location = CString::new(imp.canonical_resource_path_string()).unwrap();
        // SAFETY: valid C strings and callback struct that outlive the instance; the
        // instance is used from this thread only and freed at the end.
        unsafe {
            let inst = fmi2Instantiate(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                location.as_ptr(),
                &callbacks,
                0,
                0,
            );
            assert!(!inst.is_null(), "instantiation failed");
            assert_eq!(fmi2SetInteger(inst, &VR_MODEL, 1, &kind), fmi2Status_fmi2OK);
            assert_eq!(
                fmi2SetupExperiment(inst, 0, 0.0, 0.0, 0, 0.0),
                fmi2Status_fmi2OK
            );
            assert_eq!(fmi2EnterInitializationMode(inst), fmi2Status_fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(inst), fmi2Status_fmi2OK);
            let vrs = [VR_X, VR_V, VR_A];
            let mut t = 0.0;
            c.bench_function(&format!("fmi_cycle/{label}"), |b| {
                b.iter(|| {
                    // A slow 2 m sway so the lumped model stays in a realistic regime.
                    let w = 2.0 * std::f64::consts::PI / 20.0;
                    let u = [
                        2.0 * (w * t).sin(),
                        2.0 * w * (w * t).cos(),
                        -2.0 * w * w * (w * t).sin(),
                    ];
                    let s1 = fmi2SetReal(inst, vrs.as_ptr(), 3, u.as_ptr());
                    let s2 = fmi2DoStep(inst, t, h, 1);
                    let mut fx = 0.0;
                    let s3 = fmi2GetReal(inst, &VR_FX, 1, &mut fx);
                    assert!(s1 | s2 | s3 == fmi2Status_fmi2OK);
                    t += h;
                    black_box(fx)
                })
            });
            fmi2FreeInstance(inst);
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
