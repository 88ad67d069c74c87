//! Cost of one host cycle through the C ABI: `fmi2SetReal` (x, v, a) + `fmi2DoStep` (h = 0.1 s)
//! + `fmi2GetReal` (Fx), in each mode, and in the equivalent mode of the memory-model FMU,
//!   row `memory` (a version-2 coefficient file, issue 12). Rows `spread8_equivalent` and
//!   `spread8_lumped_mass` (issue 14): Spread8.fmu in three degrees of freedom, the cycle
//!   `fmi2SetReal` (the nine motion inputs) + `fmi2DoStep` + `fmi2GetReal` (Fx, Fy, Mz).
//!
//! The exported `extern "C"` functions are called directly from this crate's rlib (the same
//! code as in `Mooring.so`), with the resources of the packaged FMUs (`MOORING_FMU`, default
//! `target/fmu/Mooring.fmu`, `MOORING_MEMORY_FMU`, default `target/fmu/MooringMemory.fmu`,
//! and `MOORING_SPREAD8_FMU`, default `target/fmu/spread8/Spread8.fmu`; `make fmu-package`
//! builds them).
//!
//! ```sh
//! make bench   # cargo bench -p mooring-fmu-binary --bench fmi_cycle
//! ```

use criterion::{criterion_group, criterion_main, Criterion};
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use mooring_fmu::fmu::ffi::{fmi2CallbackFunctions, fmi2Status_fmi2OK, fmi2Type_fmi2CoSimulation};
use mooring_fmu::fmu::variables::{
    VR_A, VR_AY, VR_FX, VR_FY, VR_MODEL, VR_MZ, VR_PSI, VR_R, VR_R_DOT, VR_V, VR_VY, VR_X, VR_Y,
};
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
    let spread8 = import("MOORING_SPREAD8_FMU", "spread8/Spread8.fmu");
    let name = CString::new("bench").unwrap();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let h = 0.1;
    for (imp, kind, label, three_dof) in [
        (&default, 1, "equivalent", false),
        (&memory, 1, "memory", false),
        (&default, 3, "quasi_static", false),
        (&default, 2, "lumped_mass", false),
        (&spread8, 1, "spread8_equivalent", true),
        (&spread8, 2, "spread8_lumped_mass", true),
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
            let vrs9 = [VR_X, VR_V, VR_A, VR_Y, VR_PSI, VR_VY, VR_R, VR_AY, VR_R_DOT];
            let outs = [VR_FX, VR_FY, VR_MZ];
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
                    let mut f = [0.0; 3];
                    let status = if three_dof {
                        // The same surge, a 1 m sway and a 0.01 rad yaw, 90 degrees out of
                        // phase.
                        let (s, c) = (w * t).sin_cos();
                        let q = [
                            u[0],
                            u[1],
                            u[2],
                            c,
                            0.01 * c,
                            -w * s,
                            -0.01 * w * s,
                            -w * w * c,
                            -0.01 * w * w * c,
                        ];
                        let s1 = fmi2SetReal(inst, vrs9.as_ptr(), 9, q.as_ptr());
                        let s2 = fmi2DoStep(inst, t, h, 1);
                        let s3 = fmi2GetReal(inst, outs.as_ptr(), 3, f.as_mut_ptr());
                        s1 | s2 | s3
                    } else {
                        let s1 = fmi2SetReal(inst, vrs.as_ptr(), 3, u.as_ptr());
                        let s2 = fmi2DoStep(inst, t, h, 1);
                        let s3 = fmi2GetReal(inst, &VR_FX, 1, &mut f[0]);
                        s1 | s2 | s3
                    };
                    assert!(status == fmi2Status_fmi2OK);
                    t += h;
                    black_box(f)
                })
            });
            fmi2FreeInstance(inst);
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
