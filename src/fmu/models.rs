//! The factory of the shipped models, built from the FMU's resources: the equivalent model
//! from `coefficients.json` and the lumped-mass model from `system.json`.

use super::resources::{fingerprint, ModelFactory, ResourceFiles};
use super::variables::ModelKind;
use crate::identification::basis::Term;
use crate::identification::coefficients::CoefficientFile;
use crate::identification::equivalent::EquivalentModel;
use crate::io::config::SystemConfig;
use crate::model::ForceModel;
use crate::physics::lumped::LumpedMass;

/// The models of one FMU.
pub struct MooringFactory {
    system: SystemConfig,
    terms: Vec<Term>,
    names: Vec<String>,
    starts: Vec<f64>,
    fingerprint: u64,
    /// A lumped-mass model at rest, built once per instance on first use (its construction
    /// solves the static equilibrium; later builds clone it).
    lumped: std::sync::OnceLock<Result<LumpedMass, String>>,
}

impl MooringFactory {
    /// Parse and cross-check the two resource files.
    pub fn from_json(system_json: &[u8], coefficients_json: &[u8]) -> Result<Self, String> {
        let system_text = std::str::from_utf8(system_json)
            .map_err(|e| format!("resources/system.json is not UTF-8: {e}"))?;
        let coeff_text = std::str::from_utf8(coefficients_json)
            .map_err(|e| format!("resources/coefficients.json is not UTF-8: {e}"))?;
        let system = SystemConfig::from_json_str(
            system_text,
            Some(std::path::Path::new("resources/system.json")),
        )
        .map_err(|e| e.to_string())?;
        let coeffs = CoefficientFile::from_json_str(
            coeff_text,
            Some(std::path::Path::new("resources/coefficients.json")),
        )
        .map_err(|e| e.to_string())?;
        // A file fitted to a record of unknown origin carries no system; one that does must
        // describe the packaged system.
        if let Some(identified) = coeffs.system.as_ref().filter(|s| **s != system) {
            return Err(format!(
                "resources/coefficients.json was identified for the system `{}`, which differs \
                 from resources/system.json (`{}`)",
                identified.name, system.name
            ));
        }
        Ok(MooringFactory {
            system,
            terms: coeffs.terms.clone(),
            names: coeffs.names.clone(),
            starts: coeffs.coefficients.clone(),
            fingerprint: fingerprint(system_json, coefficients_json),
            lumped: std::sync::OnceLock::new(),
        })
    }
}

impl ModelFactory for MooringFactory {
    fn coefficient_names(&self) -> &[String] {
        &self.names
    }

    fn coefficient_starts(&self) -> &[f64] {
        &self.starts
    }

    fn fingerprint(&self) -> u64 {
        self.fingerprint
    }

    fn build(&self, kind: ModelKind, coefficients: &[f64]) -> Result<Box<dyn ForceModel>, String> {
        match kind {
            ModelKind::Equivalent => {
                let m = EquivalentModel::new(self.terms.clone(), coefficients.to_vec())
                    .map_err(|e| e.to_string())?;
                Ok(Box::new(m))
            }
            ModelKind::LumpedMass => {
                let proto = self
                    .lumped
                    .get_or_init(|| LumpedMass::new(&self.system).map_err(|e| e.to_string()));
                match proto {
                    Ok(m) => Ok(Box::new(m.clone())),
                    Err(e) => Err(e.clone()),
                }
            }
        }
    }
}

/// The factory for the resources of an FMU.
pub fn factory(files: &ResourceFiles) -> Result<Box<dyn ModelFactory>, String> {
    Ok(Box::new(MooringFactory::from_json(
        &files.system,
        &files.coefficients,
    )?))
}
