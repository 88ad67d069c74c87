//! `examples/moordyn/*.dat` (MoorDyn v2 input files of the paper's three systems and of
//! spread8) converted by `mooring_fmu::io::moordyn`: the fields that map one to one are exact,
//! the rescaled ones (MoorDyn has one diameter) within 1e-12, and the converted system's static
//! fairlead forces (our catenary) equal those of the original system within 0.5% at offsets
//! -10, 0 and 10 m. The CLI `mooring import-moordyn` writes the same system.
use mooring_fmu::io::config::{Line, SystemConfig};
use mooring_fmu::io::moordyn::import_file;
use mooring_fmu::physics::statics::StaticSystem;
use std::path::PathBuf;

use crate::common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn converted(name: &str) -> SystemConfig {
    let im = import_file(root().join(format!("examples/moordyn/{name}.dat")))
        .unwrap_or_else(|e| panic!("{e}"));
    im.system
}

/// spread8 of docs/method.md ("Test system spread8") as a system file: eight of the slack
/// system's lines, two from each hull corner at the given azimuths, anchors 1080 m out.
fn spread8() -> SystemConfig {
    let mut c = SystemConfig::from_file(root().join("examples/slack.json")).unwrap();
    let corners = [
        ("bow_port", [100.0, 25.0], [40.0, 50.0]),
        ("stern_port", [-100.0, 25.0], [130.0, 140.0]),
        ("stern_stbd", [-100.0, -25.0], [220.0, 230.0]),
        ("bow_stbd", [100.0, -25.0], [310.0, 320.0]),
    ];
    let template = c.lines[0].clone();
    c.lines = corners
        .iter()
        .flat_map(|(name, f, az)| {
            let template = template.clone();
            az.iter().map(move |deg: &f64| {
                let th = deg.to_radians();
                Line {
                    name: format!("{name}_{deg}"),
                    anchor: [f[0] + 1080.0 * th.cos(), f[1] + 1080.0 * th.sin(), -400.0],
                    fairlead: [f[0], f[1], 0.0],
                    ..template.clone()
                }
            })
        })
        .collect();
    c.name = "spread8".into();
    c.validate().unwrap();
    c
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn same_static_forces(original: &SystemConfig, conv: &SystemConfig) {
    let (so, sc) = (StaticSystem::new(original), StaticSystem::new(conv));
    assert_eq!(so.line_count(), sc.line_count());
    let mut worst = 0.0f64;
    for x in [-10.0, 0.0, 10.0] {
        for i in 0..so.line_count() {
            let fo = so.line_state(i, x).unwrap().force;
            let fc = sc.line_state(i, x).unwrap().force;
            let norm = fo.iter().map(|f| f * f).sum::<f64>().sqrt();
            for k in 0..3 {
                let d = (fo[k] - fc[k]).abs() / norm;
                worst = worst.max(d);
                assert!(
                    d < 0.005,
                    "{} line {i} x = {x}: force {fo:?} vs converted {fc:?}",
                    original.name
                );
            }
        }
    }
    eprintln!(
        "{}: largest static fairlead-force difference {worst:.3e} of |F|",
        original.name
    );
}

fn one_to_one(original: &SystemConfig, conv: &SystemConfig) {
    let (eo, ec) = (&original.environment, &conv.environment);
    assert_eq!(
        (eo.water_depth, eo.water_density, eo.gravity),
        (ec.water_depth, ec.water_density, ec.gravity)
    );
    assert_eq!(conv.lines.len(), original.lines.len());
    for (lo, lc) in original.lines.iter().zip(&conv.lines) {
        assert_eq!(lo.name, lc.name);
        assert_eq!(lo.anchor, lc.anchor, "{}", lo.name);
        assert_eq!(lo.fairlead, lc.fairlead, "{}", lo.name);
        assert_eq!(lo.length, lc.length);
        assert_eq!(lo.segments, lc.segments);
        let (to, tc) = (
            &original.line_types[lo.line_type.as_deref().expect("a uniform line")],
            &conv.line_types[lc.line_type.as_deref().expect("a uniform line")],
        );
        assert_eq!(to.mass_per_length, tc.mass_per_length);
        assert_eq!(tc.axial_stiffness, Some(to.ea()), "EA written exactly");
        assert_eq!(to.internal_damping, tc.internal_damping);
        assert_eq!((to.can, to.cat), (tc.can, tc.cat));
        // MoorDyn's one diameter is the volume-equivalent one; what acts on the other
        // diameter is rescaled (benches/moordyn/README.md, "Parameter mapping").
        let db = to.buoyancy_diameter.unwrap_or(to.diameter);
        assert_eq!(tc.diameter, db);
        assert_eq!(tc.buoyancy_diameter, None);
        let r = to.diameter / db;
        assert!(rel(tc.cdn, to.cdn * r) < 1e-12);
        assert!(rel(tc.cdt, to.cdt * r) < 1e-12);
        assert!(rel(conv.seabed.stiffness, original.seabed.stiffness * r) < 1e-12);
        assert!(rel(conv.seabed.damping, original.seabed.damping * r) < 1e-12);
        // Equal weight in water: the static physics is the same.
        assert!(
            rel(
                tc.weight_in_water(&conv.environment),
                to.weight_in_water(&original.environment)
            ) < 1e-12
        );
    }
    assert_eq!(
        conv.simulation.dt, None,
        "dtM 0.01 s is above our derived stable step at 20 segments: left out"
    );
}

#[test]
fn paper_systems_convert() {
    for name in ["slack", "moderate", "taut"] {
        let original =
            SystemConfig::from_file(root().join(format!("examples/{name}.json"))).unwrap();
        let conv = converted(name);
        assert_eq!(conv.name, name);
        one_to_one(&original, &conv);
        same_static_forces(&original, &conv);
    }
}

#[test]
fn spread8_converts() {
    let original = spread8();
    let conv = converted("spread8");
    one_to_one(&original, &conv);
    same_static_forces(&original, &conv);
    // The spread is symmetric: no mean force at zero offset.
    let r = StaticSystem::new(&conv).reaction(0.0).unwrap();
    assert!(
        r.abs() < 1e-6 * StaticSystem::new(&conv).pretensions().unwrap()[0],
        "{r}"
    );
}

#[test]
fn cli_writes_the_converted_system() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("slack.json");
    let input = root().join("examples/moordyn/slack.dat");
    let r = std::process::Command::new(common::mooring_bin())
        .args([
            "import-moordyn".as_ref(),
            input.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let back = SystemConfig::from_file(&out).unwrap();
    assert_eq!(back, converted("slack"));

    // An unsupported file: exit status 1, the file and the line named.
    let bad = dir.path().join("free.dat");
    let text = std::fs::read_to_string(&input)
        .unwrap()
        .replace("3  Vessel", "3  Free");
    std::fs::write(&bad, &text).unwrap();
    let line = 1 + text.lines().position(|l| l.starts_with("3  Free")).unwrap();
    let r = std::process::Command::new(common::mooring_bin())
        .args([
            "import-moordyn".as_ref(),
            bad.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success());
    assert!(
        err.contains(&format!("{}:{line}:", bad.display()))
            && err.contains("free connection points"),
        "{err}"
    );
}
