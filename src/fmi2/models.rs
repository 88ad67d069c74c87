//! The factory of the shipped models, built from the FMU's resources.

use super::resources::{ModelFactory, ResourceFiles};

/// The factory for the resources of an FMU.
pub fn factory(_files: &ResourceFiles) -> Result<Box<dyn ModelFactory>, String> {
    Err("the equivalent and lumped-mass models are not merged into this build yet".into())
}
