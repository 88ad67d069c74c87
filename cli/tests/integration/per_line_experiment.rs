//! `mooring identify --per-line` (a spread's line-by-line identification): the
//! experiment options it takes (`--drift-period` / `--drift-amplitude`, `--multisine-peak`,
//! `--ramp`, `--output-dt`) drive the identification and are recorded in the version-3 file;
//! the options it has no use for are refused with a message naming them, and no file is
//! written (they were silently ignored before).
use crate::common::{mooring, root};
use mooring_fmu::identification::spread::file::SpreadFile;
use mooring_fmu::identification::spread::identify::{LineSetup, LINE_WINDOW};
use std::ffi::OsString;
use std::path::Path;
use std::process::Output;

fn identify(extra: &[&str], out: &Path) -> Output {
    let mut args: Vec<OsString> = vec![
        "identify".into(),
        "--system".into(),
        root().join("examples/spread8.json").into(),
    ];
    args.extend(extra.iter().map(OsString::from));
    args.extend(["-o".into(), out.into()]);
    mooring(&args)
}

#[test]
fn the_experiment_options_drive_the_line_identification_and_are_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("spread8.json");
    let o = identify(
        &[
            "--drift-period",
            "130",
            "--drift-amplitude",
            "12",
            "--multisine-peak",
            "2.5",
            "--ramp",
            "30",
        ],
        &out,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let file = SpreadFile::from_file(&out).unwrap();
    let expected = LineSetup::new((130.0, 12.0), 2.5, 2.5, LINE_WINDOW).with_ramp(30.0);
    assert_eq!(file.setup, expected);
    assert_eq!(file.setup.fit_start, 30.0);
    assert_eq!(file.setup.fit_end, 30.0 + LINE_WINDOW);
    for s in [&file.setup.motion.x, &file.setup.motion.y] {
        assert_eq!(s.as_ref().unwrap().ramp, 30.0);
    }
    // The fairlead's in-line offset stays within the drift plus the multisine's peak (plus
    // the little the transverse motion adds), far inside the default experiment's 20 + 3 m.
    let range = &file.models[0].inline.identified_range;
    assert_eq!(range.variables[0], "x");
    let reach = range.minimum[0].abs().max(range.maximum[0].abs());
    assert!(
        reach > 12.0 && reach < 12.0 + 2.5 + 0.5,
        "in-line offset reach {reach} m"
    );
}

#[test]
fn options_the_line_identification_cannot_use_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never.json");
    let psd = dir.path().join("psd.csv");
    let record = dir.path().join("record.csv");
    let psd = psd.to_str().unwrap();
    let record = record.to_str().unwrap();
    for (args, named) in [
        (vec!["--tone", "10:1"], "--tone"),
        (vec!["--order", "5"], "--order"),
        (vec!["--record", "500"], "--record"),
        (vec!["--fit-start", "50"], "--fit-start"),
        (vec!["--no-multisine"], "--no-multisine"),
        (vec!["--multisine-rms", "1"], "--multisine-rms"),
        (vec!["--model", "polynomial"], "--model polynomial"),
        (vec!["--psd", psd], "--psd"),
        (vec!["--save-record", record], "--save-record"),
        (vec!["--drift-amplitude", "3"], "--drift-period"),
        (
            vec!["--drift-period=-5", "--drift-amplitude", "3"],
            "--drift-period",
        ),
        (vec!["--multisine-peak", "0"], "--multisine-peak"),
        (vec!["--output-dt", "0"], "--output-dt"),
    ] {
        let o = identify(&args, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} accepted");
        assert!(err.contains(named), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote a file");
    }
}
