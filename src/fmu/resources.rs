//! The FMU's resources (`resources/system.json`, `resources/coefficients.json`), the GUID
//! derived from them, and the factory that builds the models an instance runs.

use super::range;
use super::validity::Validity;
use super::variables::ModelKind;
use crate::io::textfile::read_bytes;
use crate::model::jacobian::Linearized;
use crate::physics::kinematics::VesselMotion;
use std::path::{Path, PathBuf};

pub use fmi2_slave::resources::resource_dir;
use fmi2_slave::{fnv1a, FNV_OFFSET};

/// Builds the models of one FMU. An instance holds one factory (shared by nothing else), and
/// drives the models it builds only through [`Linearized`] (a `ForceModel` with its
/// Jacobian).
pub trait ModelFactory: Send {
    /// Names of the equivalent model's coefficients (`a1`, ...), in file order.
    fn coefficient_names(&self) -> &[String];
    /// The coefficients' values in the coefficient file (the parameters' start values).
    fn coefficient_starts(&self) -> &[f64];
    /// `max(|min|, |max|)` of `x`, `v`, `a` over the equivalent model's identified range,
    /// when known (the denominators of the `range_ratio` output); `None`: unknown.
    fn identified_bounds(&self) -> Option<[f64; 3]> {
        None
    }
    /// The lines' names, in configuration order (the `T_<name>` outputs; none by default).
    fn line_names(&self) -> &[String] {
        &[]
    }
    /// A fingerprint of the configuration (system and coefficient file): FMU states carry it
    /// and a state with another fingerprint is refused.
    fn fingerprint(&self) -> u64;
    /// The `model` parameter's start value.
    fn default_kind(&self) -> ModelKind {
        ModelKind::Equivalent
    }
    /// True when the equivalent model is surge-only (coefficient files version 1 and 2: a
    /// sway or yaw input is refused in that mode, `Fz` and `T_<line>` are the quasi-static
    /// values); false for a spread's composed model (version 3), which gives every load in
    /// three degrees of freedom.
    fn equivalent_surge_only(&self) -> bool {
        true
    }
    /// The `range_ratio` output at the motion `now` ([`super::range`]).
    fn range_ratio(&self, now: &VesselMotion) -> Result<f64, String> {
        Ok(range::surge_ratio(self.identified_bounds(), now))
    }
    /// The gradient of [`ModelFactory::range_ratio`] with respect to the nine motion columns.
    fn range_gradient(&self, now: &VesselMotion) -> Result<[f64; 9], String> {
        Ok(range::surge_gradient(self.identified_bounds(), now))
    }
    /// The range warning's description of the excursion at `now`.
    fn range_excursion(&self, now: &VesselMotion) -> String {
        range::surge_excursion(self.identified_bounds(), now)
    }
    /// The validity domain of the system's loads ([`super::validity`]); `None`: unchecked.
    fn validity(&self) -> Option<&Validity> {
        None
    }
    /// A new model of `kind`; `coefficients` (one per name) are used by the equivalent model.
    fn build(&self, kind: ModelKind, coefficients: &[f64]) -> Result<Box<dyn Linearized>, String>;
}

/// Fingerprint of the resource files' bytes (what [`ModelFactory::fingerprint`] returns for
/// the FMU's own factory, and the source of its GUID).
pub fn fingerprint(system_json: &[u8], coefficients_json: &[u8]) -> u64 {
    let mut h = fnv1a(FNV_OFFSET, b"mooring-fmu fmi2 resources\0");
    h = fnv1a(h, &(system_json.len() as u64).to_le_bytes());
    h = fnv1a(h, system_json);
    h = fnv1a(h, &(coefficients_json.len() as u64).to_le_bytes());
    fnv1a(h, coefficients_json)
}

/// The FMU's GUID, a name-based UUID (RFC 9562 version 8 layout) from the resource files'
/// bytes and this library's version. `fmu-build` writes it into `modelDescription.xml`;
/// `fmi2Instantiate` recomputes it from the resources it reads and refuses a host GUID that
/// differs (another FMU's description, or resources changed after packaging).
pub fn guid(system_json: &[u8], coefficients_json: &[u8]) -> String {
    let base = fingerprint(system_json, coefficients_json);
    let version = concat!("mooring_fmu ", env!("CARGO_PKG_VERSION"));
    let hi = fnv1a(fnv1a(base, version.as_bytes()), b"hi");
    let lo = fnv1a(
        fnv1a(base ^ 0x9e37_79b9_7f4a_7c15, version.as_bytes()),
        b"lo",
    );
    let mut b = [0u8; 16];
    b[..8].copy_from_slice(&hi.to_be_bytes());
    b[8..].copy_from_slice(&lo.to_be_bytes());
    b[6] = (b[6] & 0x0f) | 0x80; // version 8 (custom)
    b[8] = (b[8] & 0x3f) | 0x80; // RFC variant
    let h: String = b.iter().map(|x| format!("{x:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// The two resource files' bytes. `coefficients` is empty when the FMU has no
/// `coefficients.json` (packaged without an equivalent model, e.g. for a system that is not
/// surge-only: its `model = equivalent` is refused).
pub struct ResourceFiles {
    pub system: Vec<u8>,
    pub coefficients: Vec<u8>,
    pub dir: PathBuf,
}

/// Largest accepted resource file (a hostile or broken FMU cannot make us read gigabytes).
pub const MAX_RESOURCE_BYTES: u64 = 16 << 20;

/// Read `system.json` and `coefficients.json` (optional: empty when absent) from the resource
/// directory.
pub fn read_resources(dir: &Path) -> Result<ResourceFiles, String> {
    // Only a regular file, bounded: a device (/dev/zero), FIFO or /proc file reports length 0
    // and would be read without end (or block) in the host's process.
    let read = |name: &str| -> Result<Vec<u8>, String> {
        let p = dir.join(name);
        read_bytes(&p, MAX_RESOURCE_BYTES)
            .map_err(|e| format!("cannot read resource {}: {e}", p.display()))
    };
    Ok(ResourceFiles {
        system: read("system.json")?,
        coefficients: if dir.join("coefficients.json").exists() {
            // Present but empty is a broken file, not an FMU without an equivalent model.
            let b = read("coefficients.json")?;
            if b.is_empty() {
                return Err(format!(
                    "resource {} is empty (an FMU without an equivalent model has no \
                     coefficients.json)",
                    dir.join("coefficients.json").display()
                ));
            }
            b
        } else {
            Vec::new()
        },
        dir: dir.to_path_buf(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guid_depends_on_content_and_is_uuid_shaped() {
        let g = guid(b"{}", b"{\"a\":1}");
        assert_eq!(g, guid(b"{}", b"{\"a\":1}"));
        assert_ne!(g, guid(b"{}", b"{\"a\":2}"));
        assert_ne!(g, guid(b"{\"a\":1}", b"{}"), "the file boundary matters");
        assert_eq!(g.len(), 38);
        assert_eq!(&g[15..16], "8");
    }
}
