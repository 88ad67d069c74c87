//! The equivalent model of a spread (issue 14).

use mooring_fmu::identification::memory::identify::MemoryOptions;
use mooring_fmu::identification::spread::identify::LineSetup;
use mooring_fmu::identification::spread::system::identify_spread;
use mooring_fmu::identification::spread::validate::{validate, validation_motion};
use mooring_fmu::io::config::SystemConfig;
use std::time::Instant;

fn system(name: &str) -> SystemConfig {
    SystemConfig::from_file(format!(
        "{}/examples/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
#[ignore]
fn explore() {
    for name in ["spread8", "turret3"] {
        let cfg = system(name);
        let t0 = Instant::now();
        let fit = identify_spread(&cfg, &LineSetup::default(), &MemoryOptions::default(), &|_, _| {}).unwrap();
        println!("{name}: identified {} models in {:.2} s", fit.fits.len(), t0.elapsed().as_secs_f64());
        for f in &fit.fits {
            println!("  inline nrmse {:.4} taus {:?}, transverse nrmse {:.4} taus {:?} vertical nrmse {:.4}",
                f.inline.report.metrics.nrmse, f.inline.model.filters().taus(),
                f.transverse.report.metrics.nrmse, f.transverse.model.filters().taus(), f.vertical.nrmse);
        }
        let t0 = Instant::now();
        let v = validate(&cfg, &fit.model(), &validation_motion(), 840.0, 0.05, 40.0, &|_| {}).unwrap();
        println!("  validation {:.2} s", t0.elapsed().as_secs_f64());
        for (label, m) in [("eq", &v.equivalent_metrics), ("qs", &v.quasi_static_metrics)] {
            println!("  {label}: Fx nrmse {:.4} std {:+.4} | Fy {:.4} {:+.4} | Mz {:.4} {:+.4} | T {:.4} {:+.4}",
                m.fx.nrmse, m.fx.relative_std_error, m.fy.nrmse, m.fy.relative_std_error,
                m.mz.nrmse, m.mz.relative_std_error, m.tension.nrmse, m.tension.relative_std_error);
        }
    }
}
