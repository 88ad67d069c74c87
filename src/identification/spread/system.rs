//! A whole spread's identification: its distinct lines ([`super::lines`]), each identified
//! ([`super::identify`]), and the composed model ([`super::composed`]) of the result.

use crate::identification::memory::identify::MemoryOptions;
use crate::identification::spread::composed::SpreadEquivalent;
use crate::identification::spread::identify::{identify_line, LineFit, LineSetup};
use crate::identification::spread::lines::DistinctLines;
use crate::identification::IdentifyError;
use crate::io::config::SystemConfig;
use rayon::prelude::*;

/// An identified spread.
#[derive(Clone, Debug)]
pub struct SpreadFit {
    /// The system.
    pub system: SystemConfig,
    /// Its lines grouped into models.
    pub lines: DistinctLines,
    /// The fit of each distinct line, in the order of [`DistinctLines::models`].
    pub fits: Vec<LineFit>,
    /// The experiment every line was identified with.
    pub setup: LineSetup,
}

impl SpreadFit {
    /// A spread fit from the fits of its distinct lines (one per model, in order).
    pub fn new(
        system: SystemConfig,
        setup: LineSetup,
        fits: Vec<LineFit>,
    ) -> Result<SpreadFit, IdentifyError> {
        let lines = DistinctLines::of(&system);
        if fits.len() != lines.models.len() {
            return Err(IdentifyError(format!(
                "{} line fits for {} distinct lines",
                fits.len(),
                lines.models.len()
            )));
        }
        Ok(SpreadFit {
            system,
            lines,
            fits,
            setup,
        })
    }

    /// The composed model.
    pub fn model(&self) -> SpreadEquivalent {
        SpreadEquivalent::new(
            self.fits.iter().map(|f| f.model.clone()).collect(),
            &self.lines.lines,
            self.system.reference_point(),
        )
        .expect("the lines of a fit name its models")
    }
}

/// Identify every distinct line of `system` ([`identify_line`]), in parallel (rayon; each
/// line's result does not depend on the others or on the order), and assemble the spread's
/// fit: what `mooring identify --per-line` and `fmu-build` run. `progress(line, fraction)`
/// follows each line's simulation up to 0.9 and is called with 1.0 once its fit is done.
pub fn identify_spread(
    system: &SystemConfig,
    setup: &LineSetup,
    options: &MemoryOptions,
    progress: &(dyn Fn(usize, f64) + Sync),
) -> Result<SpreadFit, IdentifyError> {
    let lines = DistinctLines::of(system);
    let fits = lines
        .models
        .par_iter()
        .enumerate()
        .map(|(k, class)| {
            let fit = identify_line(class, setup, options, &|f| progress(k, 0.9 * f));
            progress(k, 1.0);
            fit
        })
        .collect::<Result<Vec<_>, _>>()?;
    SpreadFit::new(system.clone(), setup.clone(), fits)
}
