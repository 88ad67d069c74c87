//! FMU state snapshots (`fmi2GetFMUstate` / `fmi2SetFMUstate`) and their byte format
//! (`fmi2SerializeFMUstate` / `fmi2DeSerializeFMUstate`).
//!
//! Byte format, version 1, all numbers little-endian:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `MOORFMU\x01` |
//! | 2 | format version (1) |
//! | 8 | configuration fingerprint (system + coefficient file) |
//! | 1 | model kind (1 equivalent, 2 lumped_mass) |
//! | 1 | mode (see [`Mode::code`]) |
//! | 1 | flags: bit 0 use_acceleration_input, bit 1 stop time defined, bit 2 estimator has a sample, bit 3 model state present, bit 4 held fairlead present |
//! | 8 x 6 | time, start time, stop time, x, v, a |
//! | 8 x 2 | estimator sample (t, v) (zeros when absent) |
//! | 8 x 3 | held fairlead x, v, a at the end of the last step (zeros when absent) |
//! | 4 + 8 n | coefficients: count n, values |
//! | 4 + 8 m | model state: count m, values (count 0 when absent) |
//! | 8 | FNV-1a checksum of everything before it |
//!
//! Reading checks every count against the bytes that remain before allocating, checks the
//! checksum, refuses trailing bytes, another fingerprint, an unknown kind or mode, and
//! non-finite numbers.

use super::resources::{fnv1a, FNV_OFFSET};
use super::variables::ModelKind;
use crate::fmu::estimator::AccelerationEstimator;
use crate::model::Surge;

/// Magic bytes that start a serialized state.
pub const MAGIC: [u8; 8] = *b"MOORFMU\x01";
/// Current format version.
pub const FORMAT_VERSION: u16 = 1;

/// The FMI state-machine state of an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl Mode {
    /// The byte stored in a serialized state.
    pub fn code(self) -> u8 {
        match self {
            Mode::Instantiated => 0,
            Mode::InitializationMode => 1,
            Mode::StepComplete => 2,
            Mode::StepFailed => 3,
            Mode::Terminated => 4,
            Mode::Error => 5,
            Mode::Fatal => 6,
        }
    }

    /// The mode of a stored byte (`Fatal` is never stored: such an instance cannot be saved).
    pub fn from_code(c: u8) -> Option<Mode> {
        Some(match c {
            0 => Mode::Instantiated,
            1 => Mode::InitializationMode,
            2 => Mode::StepComplete,
            3 => Mode::StepFailed,
            4 => Mode::Terminated,
            5 => Mode::Error,
            _ => return None,
        })
    }

    /// The name the FMI 2.0 standard uses for this state.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "instantiated",
            Mode::InitializationMode => "initializationMode",
            Mode::StepComplete => "stepComplete",
            Mode::StepFailed => "stepFailed",
            Mode::Terminated => "terminated",
            Mode::Error => "error",
            Mode::Fatal => "fatal",
        }
    }
}

/// Everything that determines an instance's future behaviour.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub fingerprint: u64,
    pub kind: ModelKind,
    pub mode: Mode,
    pub use_acceleration_input: bool,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// Inputs `x`, `v`, `a`.
    pub inputs: [f64; 3],
    pub estimator: AccelerationEstimator,
    pub coefficients: Vec<f64>,
    /// `ForceModel::save_state` of the model, `None` before a model exists (before
    /// `fmi2ExitInitializationMode`).
    pub model_state: Option<Vec<f64>>,
    /// The fairlead at the end of the last step while no input has been set since.
    pub held: Option<Surge>,
}

/// Largest accepted count of numbers in one vector of a serialized state (2^24 = 128 MiB).
pub const MAX_VALUES: usize = 1 << 24;

impl Snapshot {
    /// The serialized bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let n = self.coefficients.len();
        let m = self.model_state.as_ref().map_or(0, Vec::len);
        let mut b = Vec::with_capacity(8 + 2 + 8 + 3 + 88 + 8 + 8 * (n + m) + 8);
        b.extend_from_slice(&MAGIC);
        b.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        b.extend_from_slice(&self.fingerprint.to_le_bytes());
        b.push(self.kind.to_int() as u8);
        b.push(self.mode.code());
        let est = self.estimator.last();
        let flags = u8::from(self.use_acceleration_input)
            | (u8::from(self.stop_time.is_some()) << 1)
            | (u8::from(est.is_some()) << 2)
            | (u8::from(self.model_state.is_some()) << 3)
            | (u8::from(self.held.is_some()) << 4);
        b.push(flags);
        let (et, ev) = est.unwrap_or((0.0, 0.0));
        let held = self.held.unwrap_or_default();
        for v in [
            self.time,
            self.start_time,
            self.stop_time.unwrap_or(0.0),
            self.inputs[0],
            self.inputs[1],
            self.inputs[2],
            et,
            ev,
            held.x,
            held.v,
            held.a,
        ] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        let vector = |b: &mut Vec<u8>, v: &[f64]| {
            b.extend_from_slice(&(v.len() as u32).to_le_bytes());
            for x in v {
                b.extend_from_slice(&x.to_le_bytes());
            }
        };
        vector(&mut b, &self.coefficients);
        vector(&mut b, self.model_state.as_deref().unwrap_or(&[]));
        let sum = fnv1a(FNV_OFFSET, &b);
        b.extend_from_slice(&sum.to_le_bytes());
        b
    }

    /// Read serialized bytes, for a configuration with `fingerprint` and `n_coefficients`.
    pub fn from_bytes(
        bytes: &[u8],
        fingerprint: u64,
        n_coefficients: usize,
    ) -> Result<Snapshot, String> {
        if bytes.len() < 8 + 2 + 8 + 8 {
            return Err(format!(
                "a serialized state of {} bytes is too short",
                bytes.len()
            ));
        }
        if bytes[..8] != MAGIC {
            return Err("these bytes are not a serialized state of the Mooring FMU".into());
        }
        let (body, sum) = bytes.split_at(bytes.len() - 8);
        let sum = u64::from_le_bytes(sum.try_into().expect("8 bytes"));
        if fnv1a(FNV_OFFSET, body) != sum {
            return Err("the serialized state is corrupt (checksum mismatch)".into());
        }
        let mut r = Reader { b: body, at: 8 };
        let version = u16::from_le_bytes(r.take::<2>()?);
        if version != FORMAT_VERSION {
            return Err(format!(
                "serialized state format version {version}, this FMU reads version {FORMAT_VERSION}"
            ));
        }
        let fp = u64::from_le_bytes(r.take::<8>()?);
        if fp != fingerprint {
            return Err(format!(
                "the serialized state belongs to another configuration (fingerprint {fp:016x}, \
                 this FMU's is {fingerprint:016x})"
            ));
        }
        let [kind] = r.take::<1>()?;
        let kind = ModelKind::from_int(i32::from(kind))
            .ok_or_else(|| format!("unknown model kind {kind} in the serialized state"))?;
        let [mode] = r.take::<1>()?;
        let mode =
            Mode::from_code(mode).ok_or_else(|| format!("unknown mode {mode} in the state"))?;
        let [flags] = r.take::<1>()?;
        if flags & !0x1f != 0 {
            return Err(format!(
                "unknown flags {flags:#04x} in the serialized state"
            ));
        }
        let mut f = [0.0; 11];
        for v in &mut f {
            *v = r.f64()?;
        }
        let coefficients = r.vector()?;
        if coefficients.len() != n_coefficients {
            return Err(format!(
                "the serialized state has {} coefficients, this FMU has {n_coefficients}",
                coefficients.len()
            ));
        }
        let model_state = r.vector()?;
        if r.at != body.len() {
            return Err(format!(
                "{} unexpected bytes after the serialized state",
                body.len() - r.at
            ));
        }
        let has_model = flags & 8 != 0;
        if !has_model && !model_state.is_empty() {
            return Err("the serialized state has model values but no model flag".into());
        }
        let snap = Snapshot {
            fingerprint: fp,
            kind,
            mode,
            use_acceleration_input: flags & 1 != 0,
            time: f[0],
            start_time: f[1],
            stop_time: (flags & 2 != 0).then_some(f[2]),
            inputs: [f[3], f[4], f[5]],
            estimator: AccelerationEstimator::with_last((flags & 4 != 0).then_some((f[6], f[7]))),
            coefficients,
            model_state: has_model.then_some(model_state),
            held: (flags & 16 != 0).then_some(Surge {
                x: f[8],
                v: f[9],
                a: f[10],
            }),
        };
        if f.iter().any(|v| !v.is_finite())
            || snap.coefficients.iter().any(|v| !v.is_finite())
            || snap
                .model_state
                .as_ref()
                .is_some_and(|s| s.iter().any(|v| !v.is_finite()))
        {
            return Err("the serialized state holds non-finite numbers".into());
        }
        Ok(snap)
    }
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let end = self.at.checked_add(N).filter(|&e| e <= self.b.len());
        let Some(end) = end else {
            return Err("the serialized state is truncated".into());
        };
        let out: [u8; N] = self.b[self.at..end].try_into().expect("N bytes");
        self.at = end;
        Ok(out)
    }

    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take::<8>()?))
    }

    fn vector(&mut self) -> Result<Vec<f64>, String> {
        let n = u32::from_le_bytes(self.take::<4>()?) as usize;
        let remaining = (self.b.len() - self.at) / 8;
        if n > remaining || n > MAX_VALUES {
            return Err(format!(
                "the serialized state announces {n} values but holds at most {remaining}"
            ));
        }
        (0..n).map(|_| self.f64()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Snapshot {
        let mut est = AccelerationEstimator::new();
        est.record(1.5, -0.25);
        Snapshot {
            fingerprint: 0xdead_beef,
            kind: ModelKind::LumpedMass,
            mode: Mode::StepComplete,
            use_acceleration_input: false,
            time: 2.0,
            start_time: 0.0,
            stop_time: Some(10.0),
            inputs: [1.0, -2.0, 3.0],
            estimator: est,
            coefficients: vec![1.0, 2.0, 3.0],
            model_state: Some(vec![0.5; 7]),
            held: Some(Surge {
                x: 1.5,
                v: -2.0,
                a: 3.0,
            }),
        }
    }

    #[test]
    fn round_trip() {
        let s = sample();
        let b = s.to_bytes();
        assert_eq!(Snapshot::from_bytes(&b, 0xdead_beef, 3).unwrap(), s);
        let mut s2 = s.clone();
        s2.model_state = None;
        s2.stop_time = None;
        s2.estimator = AccelerationEstimator::new();
        s2.held = None;
        assert_eq!(
            Snapshot::from_bytes(&s2.to_bytes(), 0xdead_beef, 3).unwrap(),
            s2
        );
    }

    #[test]
    fn refuses_foreign_truncated_and_tampered_bytes() {
        let b = sample().to_bytes();
        assert!(Snapshot::from_bytes(&b, 1, 3)
            .unwrap_err()
            .contains("another configuration"));
        assert!(Snapshot::from_bytes(&b, 0xdead_beef, 4).is_err());
        for n in 0..b.len() {
            assert!(
                Snapshot::from_bytes(&b[..n], 0xdead_beef, 3).is_err(),
                "prefix {n}"
            );
        }
        let mut t = b.clone();
        t[40] ^= 1;
        assert!(Snapshot::from_bytes(&t, 0xdead_beef, 3)
            .unwrap_err()
            .contains("checksum"));
        let mut t = b.clone();
        t[0] = b'X';
        assert!(Snapshot::from_bytes(&t, 0xdead_beef, 3).is_err());
    }

    #[test]
    fn huge_count_is_refused_before_allocating() {
        // A state whose model-state count claims 2^32-1 values, with a valid checksum.
        let mut s = sample();
        s.model_state = Some(vec![]);
        let mut b = s.to_bytes();
        b.truncate(b.len() - 8);
        let at = b.len() - 4;
        b[at..].copy_from_slice(&u32::MAX.to_le_bytes());
        let sum = fnv1a(FNV_OFFSET, &b);
        b.extend_from_slice(&sum.to_le_bytes());
        let e = Snapshot::from_bytes(&b, 0xdead_beef, 3).unwrap_err();
        assert!(e.contains("announces"), "{e}");
    }
}
