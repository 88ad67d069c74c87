//! Two FMUs of this project in one process, loaded through the `fmi` crate: Mooring.fmu and
//! Vessel.fmu (examples/vessel), both on the generic slave `fmi2-slave` with different models.
//! Every FMU-state function of each, given a state the other made, returns `fmi2Error` with a
//! logged reason and leaves the host's pointer as it was; its own states still work.

use crate::common::{self, host_log::callbacks, host_log::Log};
use fmi::fmi2::binding::{self, Fmi2Binding};
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use std::ffi::CString;
use std::ptr::null_mut;

const OK: u32 = binding::fmi2Status_fmi2OK;
const ERROR: u32 = binding::fmi2Status_fmi2Error;

/// An FMU's library and one instance of it, initialised and stepped once.
struct Loaded {
    lib: Fmi2Binding,
    c: binding::fmi2Component,
    log: Box<Log>,
    _import: Fmi2Import,
}

impl Loaded {
    fn new(path: &std::path::Path, name: &str) -> Loaded {
        let import = fmi::import::from_path::<Fmi2Import>(path).expect("the FMU imports");
        let md = import.model_description();
        let ident = &md
            .co_simulation
            .as_ref()
            .expect("co-simulation")
            .model_identifier;
        let lib = import.binding(ident).expect("the library loads");
        let log = Box::<Log>::default();
        let cb = callbacks(&log);
        let (n, g, uri) = (
            CString::new(name).unwrap(),
            CString::new(md.guid.as_str()).unwrap(),
            CString::new(import.canonical_resource_path_string()).unwrap(),
        );
        // SAFETY: valid strings and callbacks (the callback struct has the layout of the
        // binding's: both are the FMI 2.0 header's); the instance is freed in Drop.
        let c = unsafe {
            lib.fmi2Instantiate(
                n.as_ptr(),
                binding::fmi2Type_fmi2CoSimulation,
                g.as_ptr(),
                uri.as_ptr(),
                &cb as *const _ as *const binding::fmi2CallbackFunctions,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "{name} instantiates: {:?}", log.all());
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(lib.fmi2EnterInitializationMode(c), OK);
            assert_eq!(lib.fmi2ExitInitializationMode(c), OK);
            assert_eq!(lib.fmi2DoStep(c, 0.0, 0.1, 1), OK, "{:?}", log.all());
        }
        Loaded {
            lib,
            c,
            log,
            _import: import,
        }
    }

    /// A state of this instance.
    fn state(&self) -> binding::fmi2FMUstate {
        let mut s: binding::fmi2FMUstate = null_mut();
        // SAFETY: a live instance; `s` is the host's variable.
        assert_eq!(unsafe { self.lib.fmi2GetFMUstate(self.c, &mut s) }, OK);
        s
    }

    /// Back to stepComplete after a refusal moved the instance to `error`.
    fn recover(&self, from: binding::fmi2FMUstate) {
        // SAFETY: a live instance and a live state of it.
        assert_eq!(unsafe { self.lib.fmi2SetFMUstate(self.c, from) }, OK);
    }

    /// Each state function with `foreign`: an error with a logged reason, the pointer kept.
    fn refuses(&self, foreign: binding::fmi2FMUstate, own: binding::fmi2FMUstate) {
        let (lib, c) = (&self.lib, self.c);
        let mut size = 0usize;
        let mut buf = [0 as binding::fmi2Byte; 256];
        let mut slot = foreign;
        let (size_p, buf_p, slot_p) = (
            &mut size as *mut usize,
            buf.as_mut_ptr(),
            &mut slot as *mut _,
        );
        // SAFETY: a live instance and the host's own variables; `foreign` is what is tested
        // (the FMU must refuse it without reading it).
        let calls: [(&str, &dyn Fn() -> u32); 5] = [
            ("fmi2SetFMUstate", &|| unsafe {
                lib.fmi2SetFMUstate(c, foreign)
            }),
            ("fmi2SerializedFMUstateSize", &|| unsafe {
                lib.fmi2SerializedFMUstateSize(c, foreign, size_p as *mut _)
            }),
            ("fmi2SerializeFMUstate", &|| unsafe {
                lib.fmi2SerializeFMUstate(c, foreign, buf_p, 256)
            }),
            ("fmi2GetFMUstate", &|| unsafe {
                lib.fmi2GetFMUstate(c, slot_p)
            }),
            ("fmi2FreeFMUstate", &|| unsafe {
                lib.fmi2FreeFMUstate(c, slot_p)
            }),
        ];
        for (name, call) in calls {
            let n = self.log.len();
            assert_eq!(call(), ERROR, "{name} with another FMU's state");
            let why = self.log.errors_since(n);
            assert!(
                why.iter()
                    .any(|m| m.contains(name) && m.contains("not a live state")),
                "{name}: logged {why:?}"
            );
            // SAFETY: the host's variable, written by no one else now.
            assert_eq!(
                unsafe { *slot_p },
                foreign,
                "{name}: the host's pointer is left as it was"
            );
            self.recover(own);
        }
    }
}

impl Drop for Loaded {
    fn drop(&mut self) {
        // SAFETY: the live instance, freed once.
        unsafe { self.lib.fmi2FreeInstance(self.c) };
    }
}

#[test]
fn each_fmu_refuses_the_other_fmus_states() {
    let mooring = Loaded::new(common::Fmu::Mooring.path(), "mooring");
    let vessel = Loaded::new(common::vessel_fmu(), "vessel");
    let (m, v) = (mooring.state(), vessel.state());
    mooring.refuses(v, m);
    vessel.refuses(m, v);
    // Each still takes its own state, and frees it.
    for (fmu, mut s) in [(&mooring, m), (&vessel, v)] {
        // SAFETY: live instances and their own live states.
        unsafe {
            assert_eq!(fmu.lib.fmi2SetFMUstate(fmu.c, s), OK);
            assert_eq!(fmu.lib.fmi2FreeFMUstate(fmu.c, &mut s), OK);
        }
        assert!(s.is_null());
    }
}
