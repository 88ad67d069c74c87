//! FMU states (`fmi2GetFMUstate` / `fmi2SetFMUstate`) and their byte format
//! (`fmi2SerializeFMUstate` / `fmi2DeSerializeFMUstate`).
//!
//! Byte format, version 2, numbers little-endian:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `FMI2STAT` |
//! | 2 | format version (2) |
//! | 8 | the model's fingerprint ([`crate::Model::fingerprint`]) |
//! | 4 | body length `n` |
//! | n | body: postcard 1.x encoding of (mode, [`Experiment`], the model's [`crate::Model::State`]) |
//! | 8 | FNV-1a checksum of everything before it |
//!
//! Reading checks the magic, the checksum, the version and the fingerprint, the body length
//! against the bytes given (and [`MAX_BODY_BYTES`]), refuses trailing bytes, a malformed
//! body (postcard reads a length before a sequence and refuses one longer than the bytes
//! left), the `fatal` state, and non-finite numbers anywhere in the body.

use crate::finite::all_finite;
use crate::instance::Experiment;
use crate::transitions::Mode;
use serde::de::DeserializeOwned;
use serde::Serialize;

/// Magic bytes that start a serialized state.
pub const MAGIC: [u8; 8] = *b"FMI2STAT";
/// Current format version.
pub const FORMAT_VERSION: u16 = 2;
/// Largest accepted body (1 GiB).
pub const MAX_BODY_BYTES: usize = 1 << 30;
const HEADER: usize = 8 + 2 + 8 + 4;

/// 64-bit FNV-1a hash of `data`, continuing from `state`.
pub fn fnv1a(mut state: u64, data: &[u8]) -> u64 {
    for &b in data {
        state ^= u64::from(b);
        state = state.wrapping_mul(0x0000_0100_0000_01b3);
    }
    state
}

/// The FNV-1a 64-bit offset basis.
pub const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// Everything that determines an instance's future behaviour.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot<S> {
    /// The model's fingerprint when the state was taken.
    pub fingerprint: u64,
    pub mode: Mode,
    pub experiment: Experiment,
    /// The model's run state.
    pub model: S,
}

impl<S: Serialize + DeserializeOwned> Snapshot<S> {
    /// The serialized bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let body = postcard::to_stdvec(&(self.mode, self.experiment, &self.model))
            .expect("postcard encodes every serde value into a Vec");
        let mut b = Vec::with_capacity(HEADER + body.len() + 8);
        b.extend_from_slice(&MAGIC);
        b.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        b.extend_from_slice(&self.fingerprint.to_le_bytes());
        b.extend_from_slice(&(body.len() as u32).to_le_bytes());
        b.extend_from_slice(&body);
        let sum = fnv1a(FNV_OFFSET, &b);
        b.extend_from_slice(&sum.to_le_bytes());
        b
    }

    /// Read serialized bytes for a model whose fingerprint is `fingerprint`.
    pub fn from_bytes(bytes: &[u8], fingerprint: u64) -> Result<Snapshot<S>, String> {
        if bytes.len() < HEADER + 8 {
            return Err(format!(
                "a serialized state of {} bytes is too short",
                bytes.len()
            ));
        }
        if bytes[..8] != MAGIC {
            return Err("these bytes are not a serialized state of this FMU".into());
        }
        let (front, sum) = bytes.split_at(bytes.len() - 8);
        let sum = u64::from_le_bytes(sum.try_into().expect("8 bytes"));
        if fnv1a(FNV_OFFSET, front) != sum {
            return Err("the serialized state is corrupt (checksum mismatch)".into());
        }
        let version = u16::from_le_bytes(front[8..10].try_into().expect("2 bytes"));
        if version != FORMAT_VERSION {
            return Err(format!(
                "serialized state format version {version}, this FMU reads version {FORMAT_VERSION}"
            ));
        }
        let fp = u64::from_le_bytes(front[10..18].try_into().expect("8 bytes"));
        if fp != fingerprint {
            return Err(format!(
                "the serialized state belongs to another configuration (fingerprint {fp:016x}, \
                 this FMU's is {fingerprint:016x})"
            ));
        }
        let n = u32::from_le_bytes(front[18..22].try_into().expect("4 bytes")) as usize;
        let body = &front[HEADER..];
        if n != body.len() || n > MAX_BODY_BYTES {
            return Err(format!(
                "the serialized state announces a body of {n} bytes but holds {}",
                body.len()
            ));
        }
        let ((mode, experiment, model), rest) =
            postcard::take_from_bytes::<(Mode, Experiment, S)>(body)
                .map_err(|e| format!("the serialized state is malformed ({e})"))?;
        if !rest.is_empty() {
            return Err(format!(
                "{} unexpected bytes after the serialized state",
                rest.len()
            ));
        }
        if mode == Mode::Fatal {
            return Err("the serialized state is of an instance in the fatal state".into());
        }
        let snap = Snapshot {
            fingerprint: fp,
            mode,
            experiment,
            model,
        };
        if !all_finite(&(snap.experiment, &snap.model)) {
            return Err("the serialized state holds non-finite numbers".into());
        }
        Ok(snap)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    struct Run {
        k: u8,
        on: bool,
        x: [f64; 3],
        c: Vec<f64>,
        held: Option<(f64, f64)>,
    }

    fn sample() -> Snapshot<Run> {
        Snapshot {
            fingerprint: 0xdead_beef,
            mode: Mode::StepComplete,
            experiment: Experiment {
                time: 2.0,
                start_time: 0.0,
                stop_time: Some(10.0),
            },
            model: Run {
                k: 2,
                on: false,
                x: [1.0, -2.0, 3.0],
                c: vec![0.5; 7],
                held: Some((1.5, -0.25)),
            },
        }
    }

    fn read(b: &[u8]) -> Result<Snapshot<Run>, String> {
        Snapshot::from_bytes(b, 0xdead_beef)
    }

    /// `b` with its checksum recomputed (a tampering that the checksum cannot see).
    fn resum(mut b: Vec<u8>) -> Vec<u8> {
        b.truncate(b.len() - 8);
        let sum = fnv1a(FNV_OFFSET, &b);
        b.extend_from_slice(&sum.to_le_bytes());
        b
    }

    #[test]
    fn round_trip() {
        let s = sample();
        assert_eq!(read(&s.to_bytes()).unwrap(), s);
        let mut s2 = s.clone();
        s2.experiment.stop_time = None;
        s2.model.held = None;
        s2.model.c.clear();
        assert_eq!(read(&s2.to_bytes()).unwrap(), s2);
    }

    #[test]
    fn refuses_foreign_truncated_and_tampered_bytes() {
        let b = sample().to_bytes();
        let e = Snapshot::<Run>::from_bytes(&b, 1).unwrap_err();
        assert!(e.contains("another configuration"), "{e}");
        for n in 0..b.len() {
            assert!(read(&b[..n]).is_err(), "prefix {n}");
        }
        for k in 0..b.len() {
            let mut t = b.clone();
            t[k] ^= 0x10;
            assert!(read(&t).is_err(), "byte {k}");
        }
        let mut t = b.clone();
        t[HEADER + 3] ^= 1;
        assert!(read(&t).unwrap_err().contains("checksum"));
        let mut t = b.clone();
        t[0] = b'X';
        assert!(read(&t).unwrap_err().contains("not a serialized state"));
        let mut t = b.clone();
        t[8] = 1;
        assert!(read(&resum(t)).unwrap_err().contains("version 1"));
        let mut t = b.clone();
        t.insert(t.len() - 8, 0);
        t[18] += 1;
        assert!(read(&resum(t)).unwrap_err().contains("unexpected bytes"));
    }

    #[test]
    fn refuses_non_finite_numbers_and_the_fatal_state() {
        for bad in [f64::NAN, f64::INFINITY] {
            let mut s = sample();
            s.model.c[3] = bad;
            assert!(read(&s.to_bytes()).unwrap_err().contains("non-finite"));
            let mut s = sample();
            s.experiment.time = bad;
            assert!(read(&s.to_bytes()).unwrap_err().contains("non-finite"));
        }
        let mut s = sample();
        s.mode = Mode::Fatal;
        assert!(read(&s.to_bytes()).unwrap_err().contains("fatal"));
    }

    #[test]
    fn huge_count_is_refused_before_allocating() {
        // The vector's length prefix (a varint after k, on and x) claims 2^32-1 values.
        let mut s = sample();
        s.model.c.clear();
        s.model.held = None;
        let b = s.to_bytes();
        let body_start = HEADER;
        let n = u32::from_le_bytes(b[18..22].try_into().unwrap()) as usize;
        let mut body = b[body_start..body_start + n].to_vec();
        // The last two bytes of the body: c's length (0) and held's tag (0).
        let at = body.len() - 2;
        body.splice(at..at + 1, [0xff, 0xff, 0xff, 0xff, 0x0f]);
        let mut t = b[..18].to_vec();
        t.extend_from_slice(&(body.len() as u32).to_le_bytes());
        t.extend_from_slice(&body);
        t.extend_from_slice(&[0; 8]);
        let e = read(&resum(t)).unwrap_err();
        assert!(e.contains("malformed"), "{e}");
    }
}
