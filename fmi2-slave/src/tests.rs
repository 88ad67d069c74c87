//! The slave through its C ABI, for a small test model: `export_fmi2!` expanded here is what
//! the compile-time signature checks (`__fmi2_abi_check!`) see.

use crate::ffi::*;
use crate::{Context, Instantiation, Model};
use serde::{Deserialize, Serialize};
use std::ptr::{null, null_mut};

/// `y = k x` with a memory `s` (the integral of `x`); Real `x` (vr 0, input), `y` (1, output),
/// `k` (2, fixed parameter). A `x` above 1e6 makes the step fail; `x = 13` panics in the step.
struct Lin {
    run: Run,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Run {
    x: f64,
    k: f64,
    s: f64,
}

const START: Run = Run {
    x: 0.0,
    k: 2.0,
    s: 0.0,
};

impl Model for Lin {
    type State = Run;
    fn instantiate(args: &Instantiation) -> Result<Self, String> {
        if args.resource_location != "file:///ok" {
            return Err(format!("no resources at {}", args.resource_location));
        }
        Ok(Lin { run: START })
    }
    fn fingerprint(&self) -> u64 {
        7
    }
    fn reset(&mut self) {
        self.run = START;
    }
    fn get_real(&mut self, _: &Context, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        for (vr, o) in vrs.iter().zip(out) {
            *o = match vr {
                0 => self.run.x,
                1 => self.run.k * self.run.x + self.run.s,
                2 => self.run.k,
                _ => return crate::unknown("Real", &[*vr]),
            };
        }
        Ok(())
    }
    fn set_real(&mut self, cx: &Context, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        for (vr, v) in vrs.iter().zip(values) {
            match vr {
                0 => self.run.x = *v,
                2 if cx.before_initialization_end() => self.run.k = *v,
                2 => return Err("k is fixed".into()),
                _ => return crate::unknown("Real", &[*vr]),
            }
        }
        Ok(())
    }
    /// `d y / d x = k`; the only unknown is `y` (vr 1), the only known `x` (vr 0). A seed of
    /// 7 gives a non-finite result (to test the slave's check).
    fn directional_derivative(
        &mut self,
        _: &Context,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<(), String> {
        if let Some(vr) = unknowns.iter().find(|vr| **vr != 1) {
            return Err(format!("value reference {vr} is not an output"));
        }
        if let Some(vr) = knowns.iter().find(|vr| **vr != 0) {
            return Err(format!("value reference {vr} is not an input"));
        }
        let dx: f64 = dv_known.iter().sum();
        for d in dv_unknown.iter_mut() {
            *d = if dx == 7.0 { f64::NAN } else { self.run.k * dx };
        }
        Ok(())
    }
    fn exit_initialization_mode(&mut self, _: &Context) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _: &Context, _t: f64, h: f64) -> Result<(), String> {
        if self.run.x == 13.0 {
            panic!("unlucky");
        }
        if self.run.x > 1e6 {
            return Err("blow-up".into());
        }
        self.run.s += self.run.x * h;
        Ok(())
    }
    fn save(&self) -> Run {
        self.run.clone()
    }
    fn restore(&mut self, _: &Context, state: &Run) -> Result<(), String> {
        self.run = state.clone();
        Ok(())
    }
}

crate::export_fmi2!(Lin);

const OK: fmi2Status = fmi2Status_fmi2OK;
const ERROR: fmi2Status = fmi2Status_fmi2Error;
const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    }
}

/// A started instance (in stepComplete).
unsafe fn started() -> fmi2Component {
    let cb = callbacks();
    // SAFETY: valid strings and callbacks.
    unsafe {
        let c = fmi2Instantiate(
            c"i".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            c"{g}".as_ptr(),
            c"file:///ok".as_ptr(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        c
    }
}

#[test]
fn null_component_is_an_error_not_a_crash() {
    // SAFETY: null pointers are what is tested; the functions must refuse them.
    unsafe {
        assert_eq!(fmi2DoStep(null_mut(), 0.0, 0.1, 1), ERROR);
        assert_eq!(fmi2GetReal(null_mut(), null(), 1, null_mut()), ERROR);
        assert_eq!(fmi2Reset(null_mut()), ERROR);
        assert_eq!(fmi2SetFMUstate(null_mut(), null_mut()), ERROR);
        assert_eq!(fmi2CancelStep(null_mut()), ERROR);
        fmi2FreeInstance(null_mut());
    }
}

#[test]
fn instantiate_refuses_bad_arguments() {
    let (name, guid, ok, bad) = (c"i", c"{x}", c"file:///ok", c"file:///nonexistent");
    let cb = callbacks();
    let co = fmi2Type_fmi2CoSimulation;
    // SAFETY: valid or null pointers, as each case states.
    unsafe {
        let i = |n, t, g, l, f| fmi2Instantiate(n, t, g, l, f, 0, 0);
        assert!(i(name.as_ptr(), co, guid.as_ptr(), ok.as_ptr(), null()).is_null());
        assert!(i(null(), co, guid.as_ptr(), ok.as_ptr(), &cb).is_null());
        assert!(i(c"".as_ptr(), co, guid.as_ptr(), ok.as_ptr(), &cb).is_null());
        assert!(i(name.as_ptr(), co, null(), ok.as_ptr(), &cb).is_null());
        assert!(i(name.as_ptr(), co, guid.as_ptr(), null(), &cb).is_null());
        assert!(i(name.as_ptr(), co, guid.as_ptr(), bad.as_ptr(), &cb).is_null());
        let me = fmi2Type_fmi2ModelExchange;
        assert!(i(name.as_ptr(), me, guid.as_ptr(), ok.as_ptr(), &cb).is_null());
        let c = i(name.as_ptr(), co, guid.as_ptr(), ok.as_ptr(), &cb);
        assert!(!c.is_null());
        fmi2FreeInstance(c);
    }
}

#[test]
fn calls_through_the_abi() {
    // SAFETY: a live instance, freed at the end; all arrays have the stated lengths.
    unsafe {
        let inst = started();
        let vr = [0u32];
        assert_eq!(
            fmi2SetReal(inst, vr.as_ptr(), 1, null()),
            ERROR,
            "null values"
        );
        assert_eq!(fmi2Reset(inst), OK);
        assert_eq!(fmi2EnterInitializationMode(inst), OK);
        assert_eq!(fmi2ExitInitializationMode(inst), OK);
        assert_eq!(fmi2SetReal(inst, vr.as_ptr(), 1, &3.0), OK);
        assert_eq!(
            fmi2SetReal(inst, &2, 1, &5.0),
            ERROR,
            "k is fixed after init"
        );
        assert_eq!(fmi2Reset(inst), OK);
        assert_eq!(fmi2EnterInitializationMode(inst), OK);
        assert_eq!(fmi2ExitInitializationMode(inst), OK);
        assert_eq!(fmi2SetReal(inst, vr.as_ptr(), 1, &3.0), OK);
        // a state round trip through bytes
        let mut st: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(inst, &mut st), OK);
        let mut size = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(inst, st, &mut size), OK);
        let mut buf = vec![0 as fmi2Byte; size];
        assert_eq!(fmi2SerializeFMUstate(inst, st, buf.as_mut_ptr(), size), OK);
        assert_eq!(fmi2DoStep(inst, 0.0, 0.5, 1), OK);
        assert_eq!(
            fmi2SerializeFMUstate(inst, st, buf.as_mut_ptr(), size - 1),
            ERROR,
            "a wrong size is refused"
        );
        assert_eq!(fmi2Reset(inst), OK);
        let mut st2: fmi2FMUstate = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(inst, buf.as_ptr(), size, &mut st2),
            OK
        );
        assert_eq!(fmi2SetFMUstate(inst, st2), OK);
        let mut y = 0.0;
        assert_eq!(fmi2GetReal(inst, &1, 1, &mut y), OK);
        assert_eq!(y, 6.0, "restored x = 3, s = 0");
        assert_eq!(fmi2DoStep(inst, 0.0, 0.1, 1), OK);
        let mut t = 0.0;
        let lst = fmi2StatusKind_fmi2LastSuccessfulTime;
        assert_eq!(fmi2GetRealStatus(inst, lst, &mut t), OK);
        assert!((t - 0.1).abs() < 1e-15);
        let cat = [c"logNothing".as_ptr()];
        assert_eq!(
            fmi2SetDebugLogging(inst, 1, 1, cat.as_ptr()),
            fmi2Status_fmi2Warning,
            "unknown categories: a warning"
        );
        assert_eq!(fmi2FreeFMUstate(inst, &mut st), OK);
        assert!(st.is_null());
        assert_eq!(fmi2FreeFMUstate(inst, &mut st2), OK);
        fmi2FreeInstance(inst);
    }
}

#[test]
fn wrong_states_unknown_references_and_panics() {
    // SAFETY: live instances, freed at the end.
    unsafe {
        let inst = started();
        assert_eq!(fmi2EnterInitializationMode(inst), ERROR, "twice");
        assert_eq!(fmi2Reset(inst), OK);
        let mut y = 0.0;
        assert_eq!(
            fmi2GetReal(inst, &1, 1, &mut y),
            ERROR,
            "no get in instantiated"
        );
        assert_eq!(fmi2Reset(inst), OK);
        assert_eq!(
            fmi2GetReal(inst, &77, 1, &mut y),
            ERROR,
            "unknown, and wrong state"
        );
        fmi2FreeInstance(inst);
        let inst = started();
        assert_eq!(fmi2GetReal(inst, &77, 1, &mut y), ERROR, "unknown vr");
        let mut status = 0;
        assert_eq!(
            fmi2GetStatus(inst, fmi2StatusKind_fmi2DoStepStatus, &mut status),
            ERROR,
            "not in error"
        );
        fmi2FreeInstance(inst);
        let inst = started();
        assert_eq!(fmi2CancelStep(inst), ERROR, "allowed in no state");
        fmi2FreeInstance(inst);
        let inst = started();
        assert_eq!(fmi2DoStep(inst, 0.0, f64::NAN, 1), ERROR);
        fmi2FreeInstance(inst);
        let inst = started();
        assert_eq!(fmi2DoStep(inst, 1.0, 0.1, 1), ERROR, "wrong time");
        fmi2FreeInstance(inst);
        let inst = started();
        assert_eq!(fmi2SetReal(inst, &0, 1, &13.0), OK);
        assert_eq!(fmi2DoStep(inst, 0.0, 0.1, 1), FATAL, "a panic");
        assert_eq!(fmi2Reset(inst), FATAL, "fatal is final");
        let mut st: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(inst, &mut st), FATAL);
        assert_eq!(fmi2FreeFMUstate(inst, &mut st), OK, "allowed in any state");
        fmi2FreeInstance(inst);
    }
}

/// A model without directional derivatives (the trait's default).
struct Plain;

impl Model for Plain {
    type State = ();
    fn instantiate(_: &Instantiation) -> Result<Self, String> {
        Ok(Plain)
    }
    fn fingerprint(&self) -> u64 {
        1
    }
    fn reset(&mut self) {}
    fn exit_initialization_mode(&mut self, _: &Context) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _: &Context, _: f64, _: f64) -> Result<(), String> {
        Ok(())
    }
    fn save(&self) {}
    fn restore(&mut self, _: &Context, _: &()) -> Result<(), String> {
        Ok(())
    }
}

#[test]
fn directional_derivative_through_the_abi() {
    // SAFETY: live instances, freed at the end; all arrays have the stated lengths (except
    // the null pointers under test).
    unsafe {
        let inst = started();
        let (u, k) = ([1u32], [0u32]);
        let mut du = [0.0];
        let dd = |c, u: &[u32], k: &[u32], dk: &[f64], du: &mut [f64]| {
            fmi2GetDirectionalDerivative(
                c,
                u.as_ptr(),
                u.len(),
                k.as_ptr(),
                k.len(),
                dk.as_ptr(),
                du.as_mut_ptr(),
            )
        };
        assert_eq!(dd(inst, &u, &k, &[0.5], &mut du), OK);
        assert_eq!(du, [1.0], "k dx = 2 * 0.5");
        // several unknowns and knowns, and none
        let mut du2 = [0.0, 0.0];
        assert_eq!(dd(inst, &[1, 1], &[0, 0], &[1.0, 2.0], &mut du2), OK);
        assert_eq!(du2, [6.0, 6.0]);
        assert_eq!(dd(inst, &[], &[], &[], &mut []), OK);
        for (ptrs, what) in [
            ((null(), k.as_ptr(), [1.0].as_ptr()), "null vUnknown_ref"),
            ((u.as_ptr(), null(), [1.0].as_ptr()), "null vKnown_ref"),
            ((u.as_ptr(), k.as_ptr(), null()), "null dvKnown"),
        ] {
            let inst = started();
            let s =
                fmi2GetDirectionalDerivative(inst, ptrs.0, 1, ptrs.1, 1, ptrs.2, du.as_mut_ptr());
            assert_eq!(s, ERROR, "{what}");
            fmi2FreeInstance(inst);
        }
        let s = fmi2GetDirectionalDerivative(
            inst,
            u.as_ptr(),
            1,
            k.as_ptr(),
            1,
            [1.0].as_ptr(),
            null_mut(),
        );
        assert_eq!(s, ERROR, "null dvUnknown");
        fmi2FreeInstance(inst);
        for (u, k, dk, what) in [
            ([0u32], [0u32], 1.0, "an input as unknown"),
            ([1], [1], 1.0, "an output as known"),
            ([1], [0], f64::NAN, "a non-finite seed"),
            ([1], [0], 7.0, "a non-finite result"),
        ] {
            let inst = started();
            assert_eq!(dd(inst, &u, &k, &[dk], &mut du), ERROR, "{what}");
            assert_eq!(
                fmi2DoStep(inst, 0.0, 0.1, 1),
                ERROR,
                "{what}: the instance is in error"
            );
            fmi2FreeInstance(inst);
        }
        // wrong state: instantiated (before initialization mode)
        let inst = started();
        assert_eq!(fmi2Reset(inst), OK);
        assert_eq!(dd(inst, &u, &k, &[1.0], &mut du), ERROR, "instantiated");
        fmi2FreeInstance(inst);
    }
}

#[test]
fn directional_derivative_refused_by_default() {
    use crate::instance::Instance;
    use crate::{Logger, Mode, Status};
    let mut i = Instance::new(Plain, Logger::silent());
    let mut du = [0.0];
    let mut dd = |i: &mut Instance<Plain>| i.directional_derivative(&[1], &[0], &[1.0], &mut du);
    assert_eq!(dd(&mut i), Status::Error, "not allowed in instantiated");
    assert_eq!(i.mode(), Mode::Error);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(dd(&mut i), Status::Error, "the default refuses");
    assert_eq!(i.mode(), Mode::Error);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(dd(&mut i), Status::Error, "refused in stepComplete too");
}

/// A started instance of [`Plain`] through the generic ABI (the exported functions are
/// [`Lin`]'s).
unsafe fn started_plain() -> fmi2Component {
    use crate::abi;
    let cb = callbacks();
    // SAFETY: valid strings and callbacks.
    unsafe {
        let c = abi::instantiate::<Plain>(
            c"p".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            c"{g}".as_ptr(),
            c"file:///ok".as_ptr(),
            &cb,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(abi::enter_initialization_mode::<Plain>(c), OK);
        assert_eq!(abi::exit_initialization_mode::<Plain>(c), OK);
        c
    }
}

#[test]
fn states_this_model_did_not_make_are_refused_unread() {
    use crate::abi;
    // SAFETY: live instances and states, freed at the end; the foreign pointers are what is
    // tested: the functions must refuse them without reading them.
    unsafe {
        let inst = started();
        let plain = started_plain();
        // A state of another model type of this library.
        let mut other: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<Plain>(plain, &mut other), OK);
        // A look-alike: the magic a tag check would accept, then garbage.
        let mut fake = [0x464d_4932_5354_4154_u64, u64::MAX, u64::MAX, u64::MAX];
        let fake = fake.as_mut_ptr() as fmi2FMUstate;
        // A state of this model, freed.
        let mut freed: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(inst, &mut freed), OK);
        let stale = freed;
        assert_eq!(fmi2FreeFMUstate(inst, &mut freed), OK);
        for (what, p) in [
            ("another model's", other),
            ("a fake", fake),
            ("a freed", stale),
        ] {
            assert_eq!(fmi2Reset(inst), OK);
            assert_eq!(fmi2SetFMUstate(inst, p), ERROR, "{what} state set");
            assert_eq!(fmi2Reset(inst), OK);
            let mut size = 0usize;
            assert_eq!(
                fmi2SerializedFMUstateSize(inst, p, &mut size),
                ERROR,
                "{what}: size"
            );
            assert_eq!(fmi2Reset(inst), OK);
            let mut buf = [0 as fmi2Byte; 64];
            assert_eq!(
                fmi2SerializeFMUstate(inst, p, buf.as_mut_ptr(), buf.len()),
                ERROR,
                "{what}: serialize"
            );
            assert_eq!(fmi2Reset(inst), OK);
            assert_eq!(fmi2EnterInitializationMode(inst), OK);
            assert_eq!(fmi2ExitInitializationMode(inst), OK);
            let mut slot = p;
            assert_eq!(fmi2GetFMUstate(inst, &mut slot), ERROR, "{what}: overwrite");
            assert_eq!(slot, p, "{what}: the host's pointer is left as it was");
            assert_eq!(fmi2Reset(inst), OK);
            assert_eq!(fmi2FreeFMUstate(inst, &mut slot), ERROR, "{what}: free");
            assert_eq!(slot, p);
            assert_eq!(fmi2Reset(inst), OK);
            assert_eq!(fmi2EnterInitializationMode(inst), OK);
            assert_eq!(fmi2ExitInitializationMode(inst), OK);
        }
        // The other model's own functions still take its state, and this model's are unharmed.
        assert_eq!(abi::set_fmu_state::<Plain>(plain, other), OK);
        assert_eq!(abi::free_fmu_state::<Plain>(plain, &mut other), OK);
        let mut mine: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(inst, &mut mine), OK);
        assert_eq!(fmi2SetFMUstate(inst, mine), OK);
        assert_eq!(fmi2FreeFMUstate(inst, &mut mine), OK);
        abi::free_instance::<Plain>(plain);
        fmi2FreeInstance(inst);
    }
}
