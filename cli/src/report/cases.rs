//! The study of docs/method.md as data: the three systems, the nine identification runs (Table 2),
//! the validation signals (Tables 4, 6, 8) and the cross-case predictions.
//!
//! Lengths in m, periods in s.

use mooring_fmu::identification::signal::{Component, Multisine, Signal};
use mooring_fmu::io::config::{ConfigError, SystemConfig};

/// One of the three example mooring systems (docs/method.md's Table 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum System {
    /// Slack, HD = 1080 m.
    Slack,
    /// Moderately slack, HD = 1110 m.
    Moderate,
    /// Taut, HD = 1140 m.
    Taut,
}

impl System {
    /// All three, in the paper's order.
    pub const ALL: [System; 3] = [System::Slack, System::Moderate, System::Taut];

    /// The example's name (`examples/<name>.json`).
    pub fn name(self) -> &'static str {
        match self {
            System::Slack => "slack",
            System::Moderate => "moderate",
            System::Taut => "taut",
        }
    }

    /// Prefix of the case codes: `S`, `MS`, `T`.
    pub fn prefix(self) -> &'static str {
        match self {
            System::Slack => "S",
            System::Moderate => "MS",
            System::Taut => "T",
        }
    }

    /// The configuration shipped in `examples/` (compiled in, so the report runs anywhere).
    pub fn config(self) -> Result<SystemConfig, ConfigError> {
        let text = match self {
            System::Slack => include_str!("../../../examples/slack.json"),
            System::Moderate => include_str!("../../../examples/moderate.json"),
            System::Taut => include_str!("../../../examples/taut.json"),
        };
        SystemConfig::from_json_str(text, None)
    }
}

/// A fairlead motion of the study: sinusoids (period [s], amplitude [m]) plus, optionally,
/// the default identification multisine.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// `(period [s], amplitude [m])` of each sinusoid.
    pub tones: Vec<(f64, f64)>,
    /// Whether the Schroeder multisine (peak [`Settings::multisine_peak`]) is added.
    ///
    /// [`Settings::multisine_peak`]: super::Settings::multisine_peak
    pub multisine: bool,
}

impl Excitation {
    /// Slow drift `(period, amplitude)` plus the multisine: an identification signal.
    pub fn drift_multisine(period: f64, amplitude: f64) -> Excitation {
        Excitation {
            tones: vec![(period, amplitude)],
            multisine: true,
        }
    }

    /// Pure sinusoids.
    pub fn tones(tones: &[(f64, f64)]) -> Excitation {
        Excitation {
            tones: tones.to_vec(),
            multisine: false,
        }
    }

    /// The signal: the tones (sine phase 0) plus the multisine of peak `peak` [m], ramped in
    /// over `ramp` [s].
    pub fn signal(&self, ramp: f64, peak: f64) -> Signal {
        let mut components: Vec<Component> = self
            .tones
            .iter()
            .map(|&(period, amplitude)| Component::Sine {
                period,
                amplitude,
                phase: 0.0,
            })
            .collect();
        if self.multisine {
            components.push(Component::Multisine(Multisine::with_peak(peak)));
        }
        Signal { components, ramp }
    }

    /// Length of the analysed record after the ramp [s]: `multisine_record` with the
    /// multisine (one period of it in the full report); otherwise the smallest whole number
    /// of periods of the longest tone that is at least `sine_record`, so that the periodogram
    /// sees whole periods.
    pub fn record_length(&self, multisine_record: f64, sine_record: f64) -> f64 {
        if self.multisine {
            return multisine_record;
        }
        let longest = self.tones.iter().map(|t| t.0).fold(0.0, f64::max);
        if longest <= 0.0 {
            return sine_record;
        }
        (sine_record / longest - 1e-9).ceil().max(1.0) * longest
    }

    /// Short text, e.g. `100 s / 20 m + 10 s / 2 m` or `100 s / 20 m + multisine`.
    pub fn describe(&self) -> String {
        let mut parts: Vec<String> = self
            .tones
            .iter()
            .map(|(p, a)| format!("{p} s / {a} m"))
            .collect();
        if self.multisine {
            parts.push("multisine".into());
        }
        parts.join(" + ")
    }

    /// The kind of signal, for tables: `sinusoid`, `two-tone`, `drift + multisine`.
    pub fn kind(&self) -> &'static str {
        match (self.multisine, self.tones.len()) {
            (true, _) => "drift + multisine",
            (false, 1) => "sinusoid",
            (false, _) => "two-tone",
        }
    }
}

/// An identification run of the test matrix (docs/method.md's Table 2).
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Code, e.g. `S10020`, `MS10040`, `T20040`.
    pub code: String,
    /// The system.
    pub system: System,
    /// Slow-drift period [s].
    pub drift_period: f64,
    /// Slow-drift amplitude [m].
    pub drift_amplitude: f64,
}

impl Case {
    /// The identification excitation: slow drift plus multisine.
    pub fn excitation(&self) -> Excitation {
        Excitation::drift_multisine(self.drift_period, self.drift_amplitude)
    }

    /// The offset range of the case [m]: drift amplitude plus the multisine peak `peak`.
    pub fn offset_range(&self, peak: f64) -> f64 {
        self.drift_amplitude + peak
    }
}

/// The nine identification runs, in the order S10020, S10040, S20040, MS..., T....
pub fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for system in System::ALL {
        for (period, amplitude) in [(100.0, 20.0), (100.0, 40.0), (200.0, 40.0)] {
            out.push(Case {
                code: format!(
                    "{}{}{:02}",
                    system.prefix(),
                    period as u32,
                    amplitude as u32
                ),
                system,
                drift_period: period,
                drift_amplitude: amplitude,
            });
        }
    }
    out
}

/// What a prediction is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PredictionKind {
    /// A validation signal of the paper's Tables 4, 6, 8.
    Validation,
    /// The identification signal of another case (same system).
    CrossCase,
}

impl PredictionKind {
    /// `validation` or `cross-case`.
    pub fn key(self) -> &'static str {
        match self {
            PredictionKind::Validation => "validation",
            PredictionKind::CrossCase => "cross-case",
        }
    }
}

/// A prediction: the models identified on `case` predict the response to `excitation`.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// Code of the case whose models predict.
    pub case: String,
    /// Key of the signal within the case, e.g. `signal1` or `S20040` (cross-case).
    pub key: String,
    /// Label for tables, e.g. `Signal 1` or `S20040 signal`.
    pub label: String,
    /// Validation or cross-case.
    pub kind: PredictionKind,
    /// The imposed motion.
    pub excitation: Excitation,
}

/// Every validation signal and cross-case prediction of docs/method.md, in its order.
pub fn predictions() -> Vec<Prediction> {
    let v = |case: &str, n: u32, ex: Excitation| Prediction {
        case: case.into(),
        key: format!("signal{n}"),
        label: format!("Signal {n}"),
        kind: PredictionKind::Validation,
        excitation: ex,
    };
    let cross = |case: &str, target: &str, period: f64, amplitude: f64| Prediction {
        case: case.into(),
        key: target.into(),
        label: format!("{target} signal"),
        kind: PredictionKind::CrossCase,
        excitation: Excitation::drift_multisine(period, amplitude),
    };
    let sine = |p: f64, a: f64| Excitation::tones(&[(p, a)]);
    let two_tone = || Excitation::tones(&[(100.0, 20.0), (10.0, 2.0)]);
    let mut out = Vec::new();
    for case in ["S10020", "S10040"] {
        out.push(v(case, 1, sine(100.0, 15.0)));
        out.push(v(case, 2, sine(90.0, 20.0)));
        out.push(v(case, 3, sine(130.0, 30.0)));
    }
    out.insert(3, v("S10020", 4, two_tone()));
    out.push(v("S10040", 5, Excitation::drift_multisine(100.0, 20.0)));
    out.push(v("MS10020", 4, two_tone()));
    out.push(v("MS10040", 1, two_tone()));
    out.push(v("MS10040", 2, Excitation::drift_multisine(100.0, 20.0)));
    out.push(v("MS10040", 3, Excitation::drift_multisine(200.0, 40.0)));
    out.push(cross("S10040", "S20040", 200.0, 40.0));
    out.push(cross("MS10040", "MS20040", 200.0, 40.0));
    out.push(cross("T10020", "T20040", 200.0, 40.0));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_matrix_codes() {
        let codes: Vec<String> = cases().into_iter().map(|c| c.code).collect();
        assert_eq!(
            codes,
            [
                "S10020", "S10040", "S20040", "MS10020", "MS10040", "MS20040", "T10020", "T10040",
                "T20040"
            ]
        );
    }

    #[test]
    fn predictions_refer_to_cases_and_are_unique() {
        let codes: Vec<String> = cases().into_iter().map(|c| c.code).collect();
        let p = predictions();
        assert_eq!(p.len(), 15);
        for q in &p {
            assert!(codes.contains(&q.case), "{}", q.case);
            let same = p
                .iter()
                .filter(|r| r.case == q.case && r.key == q.key)
                .count();
            assert_eq!(same, 1, "{} {}", q.case, q.key);
        }
        assert_eq!(p.iter().filter(|q| q.case == "S10020").count(), 4);
    }

    #[test]
    fn sine_records_are_whole_periods() {
        assert_eq!(
            Excitation::tones(&[(130.0, 30.0)]).record_length(800.0, 600.0),
            650.0
        );
        assert_eq!(
            Excitation::tones(&[(90.0, 20.0)]).record_length(800.0, 600.0),
            630.0
        );
        assert_eq!(
            Excitation::tones(&[(100.0, 20.0)]).record_length(800.0, 600.0),
            600.0
        );
        assert_eq!(
            Excitation::drift_multisine(100.0, 20.0).record_length(800.0, 600.0),
            800.0
        );
    }
}
