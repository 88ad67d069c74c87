//! Smoke test of `mooring report --quick`: the structure of results.json, the figures (valid
//! PNGs), and the documents' references to them.

use serde_json::Value;
use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

const CASES: [&str; 9] = [
    "S10020", "S10040", "S20040", "MS10020", "MS10040", "MS20040", "T10020", "T10040", "T20040",
];
const MODELS: [&str; 6] = ["order3", "order5", "pruned", "static", "linear", "memory"];
const METRICS: [&str; 6] = [
    "std_reference",
    "std_model",
    "relative_std_error",
    "relative_peak_error",
    "nrmse",
    "rms_error",
];

/// CRC-32 (ISO-HDLC, as in PNG) of `data`.
fn crc32(data: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for &b in data {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// Checks the PNG signature, a well-formed IHDR chunk (length, CRC, non-zero size, 8-bit
/// RGB or RGBA) and the IEND trailer; returns (width, height).
fn check_png(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    let name = path.display();
    assert!(b.len() > 45, "{name}: too short");
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{name}: not a PNG");
    assert_eq!(&b[8..12], &13u32.to_be_bytes(), "{name}: IHDR length");
    assert_eq!(&b[12..16], b"IHDR", "{name}: first chunk is not IHDR");
    let crc = u32::from_be_bytes(b[29..33].try_into().unwrap());
    assert_eq!(crc, crc32(&b[12..29]), "{name}: IHDR CRC");
    let w = u32::from_be_bytes(b[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(b[20..24].try_into().unwrap());
    assert!(w >= 400 && h >= 300, "{name}: {w} x {h}");
    assert_eq!(b[24], 8, "{name}: bit depth");
    assert!(b[25] == 2 || b[25] == 6, "{name}: colour type {}", b[25]);
    assert_eq!(&b[b.len() - 8..b.len() - 4], b"IEND", "{name}: no IEND");
    (w, h)
}

fn finite(v: &Value, what: &str) -> f64 {
    let x = v
        .as_f64()
        .unwrap_or_else(|| panic!("{what}: not a number: {v}"));
    assert!(x.is_finite(), "{what}: {x}");
    x
}

#[test]
fn quick_report_is_complete() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rep");
    let run = Command::new(env!("CARGO_BIN_EXE_mooring"))
        .args(["report", "--quick", "--jobs", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "mooring report failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );

    // results.json: every case x signal x model x metric, finite.
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(json["format"], "mooring-fmu/report");
    assert_eq!(json["settings"]["quick"], true);
    let cases = json["cases"].as_object().unwrap();
    assert_eq!(
        cases.keys().cloned().collect::<BTreeSet<_>>(),
        CASES.iter().map(|s| s.to_string()).collect()
    );
    let tol = finite(&json["settings"]["prune_tolerance"], "prune_tolerance");
    let mut signals_total = 0;
    let mut cross = Vec::new();
    for code in CASES {
        let case = &cases[code];
        let coefs = &case["coefficients"];
        for (model, n) in [("order3", 13), ("order5", 34), ("linear", 3), ("static", 2)] {
            let values = coefs[model]["values"].as_array().unwrap();
            assert_eq!(values.len(), n, "{code} {model}");
            assert_eq!(coefs[model]["names"].as_array().unwrap().len(), n);
            for v in values {
                finite(v, &format!("{code} {model} coefficient"));
            }
        }
        let pruned = coefs["pruned"]["values"].as_array().unwrap().len();
        assert!((1..=13).contains(&pruned), "{code}: {pruned} pruned terms");
        // The static stiffness a1 of a catenary system is positive.
        assert!(finite(&coefs["static"]["values"][0], "a1") > 0.0, "{code}");

        let signals = case["signals"].as_object().unwrap();
        assert!(signals.contains_key("identification"), "{code}");
        signals_total += signals.len();
        for (key, s) in signals {
            let models = s["models"].as_object().unwrap();
            assert_eq!(models.len(), MODELS.len(), "{code} {key}");
            for model in MODELS {
                for metric in METRICS {
                    finite(
                        &models[model][metric],
                        &format!("{code} {key} {model} {metric}"),
                    );
                }
                assert!(finite(&models[model]["std_reference"], "std") > 0.0);
                // The residual's mean and bands add up (Parseval) to its NRMSE.
                let b = &s["residual_bands"][model];
                let part = |k: &str| finite(&b[k], &format!("{code} {key} {model} {k}"));
                let total = ["mean", "low", "wave", "high"]
                    .iter()
                    .map(|k| part(k).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let nrmse = finite(&models[model]["nrmse"], "nrmse");
                assert!(
                    (total - nrmse).abs() <= 1e-9 * nrmse.max(1e-12),
                    "{code} {key} {model}: bands give {total}, NRMSE {nrmse}"
                );
            }
        }
        // Least squares on nested term sets over the same record: more terms never fit worse.
        let id = &signals["identification"]["models"];
        let nrmse = |m: &str| finite(&id[m]["nrmse"], m);
        assert!(nrmse("order3") <= nrmse("linear") + 1e-9, "{code}");
        assert!(nrmse("order5") <= nrmse("order3") + 1e-9, "{code}");
        assert!(
            nrmse("pruned") <= (1.0 + tol) * nrmse("order3") + 1e-9,
            "{code}"
        );
        assert!(
            nrmse("order3") < 0.5,
            "{code}: order-3 NRMSE {}",
            nrmse("order3")
        );
        // The memory model (reduced: the quick report's 200 s records and 10-segment lines): the
        // memory model identifies every case better than order 3, with its time constants
        // and identified range recorded.
        println!(
            "{code}: identification NRMSE order 3 {:.2} %, memory {:.2} %, taus {}",
            100.0 * nrmse("order3"),
            100.0 * nrmse("memory"),
            coefs["memory"]["time_constants"]
        );
        assert!(nrmse("memory") < nrmse("order3"), "{code}");
        assert_eq!(
            coefs["memory"]["identified_range"]["minimum"]
                .as_array()
                .unwrap()
                .len(),
            3 + coefs["memory"]["time_constants"].as_array().unwrap().len()
        );
        for (key, s) in signals {
            if s["kind"] == "cross-case" {
                let e = finite(&s["models"]["memory"]["relative_std_error"], "std error");
                println!("{code} -> {key}: memory std error {:+.2} %", 100.0 * e);
                cross.push((format!("{code} -> {key}"), e));
            }
        }
    }
    assert_eq!(cross.len(), 3);
    for (what, e) in &cross {
        assert!(e.abs() <= 0.10, "{what}: memory std error {e}");
    }
    // 9 identifications + 15 validation and cross-case predictions.
    assert_eq!(signals_total, 24);

    // Figures: all valid PNGs, all referenced by both documents, and nothing referenced
    // that does not exist.
    let md = std::fs::read_to_string(out.join("index.md")).unwrap();
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>") && html.trim_end().ends_with("</html>"));
    let mut figures = BTreeSet::new();
    for e in std::fs::read_dir(out.join("figures")).unwrap() {
        let p = e.unwrap().path();
        assert_eq!(p.extension().unwrap(), "png", "{}", p.display());
        check_png(&p);
        let rel = format!("figures/{}", p.file_name().unwrap().to_string_lossy());
        assert!(md.contains(&format!("]({rel})")), "index.md lacks {rel}");
        assert!(
            html.contains(&format!("src=\"{rel}\"")),
            "index.html lacks {rel}"
        );
        figures.insert(rel);
    }
    assert_eq!(figures.len(), 2 * 24 + 2);
    for part in md.split("](figures/").skip(1) {
        let rel = format!("figures/{}", &part[..part.find(')').unwrap()]);
        assert!(figures.contains(&rel), "index.md refers to missing {rel}");
    }
    assert!(md.contains("| a13 | x v a |"), "coefficient table");
}

#[test]
fn bad_jobs_are_refused() {
    let run = Command::new(env!("CARGO_BIN_EXE_mooring"))
        .args(["report", "--quick", "--jobs", "0", "--out"])
        .arg(std::env::temp_dir().join("mooring-report-never"))
        .output()
        .unwrap();
    assert!(!run.status.success());
    assert!(String::from_utf8_lossy(&run.stderr).contains("--jobs"));
}
