//! The FMI-cycle rows shared by the criterion bench (`fmi_cycle`) and the fixed-count runner
//! (`fmi_cycle_count`): each row an FMU and a `model`, one cycle `fmi2SetReal` (the motion
//! inputs) + `fmi2DoStep` (h = 0.1 s) + `fmi2GetReal` (the loads).
//!
//! The exported `extern "C"` functions are called directly from this crate's rlib (the same
//! code as in `Mooring.so`), with the resources of the packaged FMUs (`MOORING_FMU`, default
//! `target/fmu/Mooring.fmu`, `MOORING_MEMORY_FMU`, default `target/fmu/MooringMemory.fmu`,
//! and `MOORING_SPREAD8_FMU`, default `target/fmu/spread8/Spread8.fmu`; `make fmu-package`
//! builds them).

use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use mooring_fmu::fmu::ffi::{
    fmi2CallbackFunctions, fmi2Component, fmi2Status_fmi2OK, fmi2Type_fmi2CoSimulation,
};
use mooring_fmu::fmu::variables::{
    VR_A, VR_AY, VR_FX, VR_FY, VR_MODEL, VR_MZ, VR_PSI, VR_R, VR_R_DOT, VR_V, VR_VY, VR_X, VR_Y,
};
use mooring_fmu_binary::*;
use std::ffi::CString;

/// Communication step [s].
pub const H: f64 = 0.1;

/// The rows: `(FMU variable, default path under target/fmu, model, label, three DOF)`.
pub const ROWS: [(&str, &str, i32, &str, bool); 6] = [
    ("MOORING_FMU", "Mooring.fmu", 1, "equivalent", false),
    (
        "MOORING_MEMORY_FMU",
        "MooringMemory.fmu",
        1,
        "memory",
        false,
    ),
    ("MOORING_FMU", "Mooring.fmu", 3, "quasi_static", false),
    ("MOORING_FMU", "Mooring.fmu", 2, "lumped_mass", false),
    (
        "MOORING_SPREAD8_FMU",
        "spread8/Spread8.fmu",
        1,
        "spread8_equivalent",
        true,
    ),
    (
        "MOORING_SPREAD8_FMU",
        "spread8/Spread8.fmu",
        2,
        "spread8_lumped_mass",
        true,
    ),
];

/// An initialized instance of one row, freed on drop.
pub struct Row {
    inst: fmi2Component,
    three_dof: bool,
    /// Time of the next step [s].
    t: f64,
    // Kept alive as long as the instance (its resources and the strings it was given).
    _import: Fmi2Import,
    _strings: [CString; 3],
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Row {
    /// Instantiate and initialize row `(var, default, kind, _, three_dof)` of [`ROWS`].
    pub fn start(var: &str, default: &str, kind: i32, three_dof: bool) -> Row {
        let path = std::env::var(var)
            .unwrap_or_else(|_| format!("{}/../target/fmu/{default}", env!("CARGO_MANIFEST_DIR")));
        let import = fmi::import::from_path::<Fmi2Import>(&path).unwrap_or_else(|e| {
            panic!("cannot import {path} ({e}); build it with `make fmu-package`")
        });
        let name = CString::new("bench").unwrap();
        let guid = CString::new(import.model_description().guid.as_str()).unwrap();
        let location = CString::new(import.canonical_resource_path_string()).unwrap();
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        });
        // SAFETY: valid C strings and callback struct, owned by the returned Row, which
        // frees the instance (on drop) before them; one thread uses the instance.
        let inst = unsafe {
            let inst = fmi2Instantiate(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                location.as_ptr(),
                &*callbacks,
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
            inst
        };
        Row {
            inst,
            three_dof,
            t: 0.0,
            _import: import,
            _strings: [name, guid, location],
            _callbacks: callbacks,
        }
    }

    /// One cycle; returns the loads read (`Fx`, and `Fy`, `Mz` in three DOF).
    pub fn cycle(&mut self) -> [f64; 3] {
        let t = self.t;
        // A slow 2 m surge so the lumped model stays in a realistic regime.
        let w = 2.0 * std::f64::consts::PI / 20.0;
        let (s, c) = (w * t).sin_cos();
        let u = [2.0 * s, 2.0 * w * c, -2.0 * w * w * s];
        let mut f = [0.0; 3];
        // SAFETY: the instance is live (freed only on drop) and the arrays have the lengths
        // passed.
        let status = unsafe {
            if self.three_dof {
                // The same surge, a 1 m sway and a 0.01 rad yaw, 90 degrees out of phase.
                let vrs = [VR_X, VR_V, VR_A, VR_Y, VR_PSI, VR_VY, VR_R, VR_AY, VR_R_DOT];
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
                let outs = [VR_FX, VR_FY, VR_MZ];
                fmi2SetReal(self.inst, vrs.as_ptr(), 9, q.as_ptr())
                    | fmi2DoStep(self.inst, t, H, 1)
                    | fmi2GetReal(self.inst, outs.as_ptr(), 3, f.as_mut_ptr())
            } else {
                let vrs = [VR_X, VR_V, VR_A];
                fmi2SetReal(self.inst, vrs.as_ptr(), 3, u.as_ptr())
                    | fmi2DoStep(self.inst, t, H, 1)
                    | fmi2GetReal(self.inst, &VR_FX, 1, &mut f[0])
            }
        };
        assert!(status == fmi2Status_fmi2OK, "the cycle at t = {t} s failed");
        self.t += H;
        f
    }
}

impl Drop for Row {
    fn drop(&mut self) {
        // SAFETY: the instance was returned by fmi2Instantiate and is freed once.
        unsafe { fmi2FreeInstance(self.inst) }
    }
}
