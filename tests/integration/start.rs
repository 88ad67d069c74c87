//! Starting the lumped-mass model (the static equilibrium of src/physics/static_shape.rs) for
//! lines partly resting on the seabed, and the two spread test systems of
//! docs/method.md as written in examples/spread8.json and examples/turret3.json. Run with
//! `cargo test --release --test integration start:: -- --nocapture` to see the measured numbers.

use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::model::{ForceModel, Surge};
use mooring_fmu::physics::lumped::LumpedMass;
use mooring_fmu::physics::statics::StaticSystem;

fn load(name: &str) -> SystemConfig {
    SystemConfig::from_file(format!(
        "{}/examples/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn still(x: f64) -> Surge {
    Surge { x, v: 0.0, a: 0.0 }
}

/// examples/slack.json moved to 100 m depth with 1150 m lines, anchors at +-1080 m on the
/// seabed: most of each line rests on the seabed.
fn slack_at_100m() -> SystemConfig {
    let mut cfg = load("slack");
    cfg.environment.water_depth = 100.0;
    for l in &mut cfg.lines {
        l.anchor[2] = -100.0;
        l.length = Some(1150.0);
    }
    cfg.validate().unwrap();
    cfg
}

/// The model starts at surge offset `x` [m] (its static solve converges, which checks the
/// nodal force imbalance) and, held still for 2 s, stays still: every fairlead force
/// component moves by less than 1e-6 of the force (the criterion of tests/integration/lumped.rs
/// `held_still_matches_catenary`), or of one segment's weight in water where that is larger.
/// Returns the model after the 2 s.
fn starts_at(cfg: &SystemConfig, x: f64, label: &str) -> LumpedMass {
    let mut m = LumpedMass::new(cfg).unwrap_or_else(|e| panic!("{label}: {e}"));
    if x != 0.0 {
        m.initialize(&(still(x)).motion())
            .unwrap_or_else(|e| panic!("{label}: {e}"));
    }
    let f0 = m.fairlead_forces();
    m.advance(&(still(x)).motion(), 2.0)
        .unwrap_or_else(|e| panic!("{label}: {e}"));
    let mut worst: f64 = 0.0;
    for (i, (f, g)) in m.fairlead_forces().iter().zip(&f0).enumerate() {
        let mv = (0..3).map(|c| (f[c] - g[c]).abs()).fold(0.0, f64::max);
        // A top segment slack at rest (slack at 100 m, 10 segments) has no force; its
        // internal damping then moves it by the settling nodes' speeds, measured against
        // one segment's weight in water.
        worst = worst.max(mv / g.norm().max(segment_weight(cfg, i)));
    }
    println!("{label}: started, force moved by {worst:.1e} of itself in 2 s");
    assert!(worst < 1e-6, "{label}: force moved by {worst:e}");
    m
}

/// The weight in water [N] of one segment of line `i`: `w L / N`.
fn segment_weight(cfg: &SystemConfig, i: usize) -> f64 {
    cfg.line_type(i).weight_in_water(&cfg.environment) * cfg.lines[i].total_length()
        / cfg.lines[i].total_segments() as f64
}

/// Horizontal (magnitude) and vertical fairlead force of each line against the catenary,
/// as tests/integration/lumped.rs `held_still_matches_catenary` compares them (the vertical with the
/// fairlead node's half-segment weight `w l0 / 2` added back); returns the largest relative
/// differences `(H, V)`.
fn against_catenary(cfg: &SystemConfig, m: &LumpedMass, label: &str) -> (f64, f64) {
    let st = StaticSystem::new(cfg);
    let (mut dh_max, mut dv_max): (f64, f64) = (0.0, 0.0);
    for (i, f) in m.fairlead_forces().iter().enumerate() {
        let s = st.line_state(i, 0.0).unwrap();
        let h = f[0].hypot(f[1]);
        let dh = h / s.catenary.h() - 1.0;
        let half = 0.5 * segment_weight(cfg, i);
        let dv = (f[2] - half) / s.force[2] - 1.0;
        // The horizontal force points from the fairlead to the anchor.
        let dir = (f[0] / h + s.direction[0]).hypot(f[1] / h + s.direction[1]);
        println!(
            "{label} line {}: H {h:.1} N, catenary {:.1} N ({:+.3}%), V {:+.3}% (with w l0/2), \
             direction off by {dir:.1e}",
            cfg.lines[i].name,
            s.catenary.h(),
            100.0 * dh,
            100.0 * dv
        );
        assert!(dir < 1e-9, "{label} line {i}: direction off by {dir}");
        dh_max = dh_max.max(dh.abs());
        dv_max = dv_max.max(dv.abs());
    }
    (dh_max, dv_max)
}

/// Slack-at-100-m and turret3 start at 10, 20, 40 and 80 segments, at the mean
/// position and at surge offsets of +-20 m (before the fix slack-at-100-m started only at 10
/// segments, and turret3 at +20 m not at 20 or 40).
#[test]
fn seabed_systems_start_from_coarse_to_fine() {
    for (name, cfg) in [
        ("slack at 100 m", slack_at_100m()),
        ("turret3", load("turret3")),
    ] {
        for n in [10, 20, 40, 80] {
            for x in [0.0, -20.0, 20.0] {
                let label = format!("{name}, {n} segments, x = {x} m");
                starts_at(&cfg.with_segments(n), x, &label);
            }
        }
    }
}

/// turret3 at its 80 segments (8.5 m): each line's static fairlead force equals the catenary
/// within 1% (at 20 segments it is several per cent off, docs/method.md).
#[test]
fn turret3_at_rest_matches_catenary() {
    let cfg = load("turret3");
    let m = starts_at(&cfg, 0.0, "turret3");
    let (dh, dv) = against_catenary(&cfg, &m, "turret3");
    assert!(dh < 0.01 && dv < 0.01, "H off by {dh}, V by {dv}");
}

/// spread8 starts at its 20 segments; each line's static horizontal force at rest equals the
/// catenary's within 1% (the tolerance of `held_still_matches_catenary`), the vertical too,
/// and every line's force points at its anchor; the eight forces sum to zero by symmetry.
#[test]
fn spread8_starts_and_matches_catenary() {
    let cfg = load("spread8");
    assert!(cfg.lines.iter().all(|l| l.segments == Some(20)));
    let m = starts_at(&cfg, 0.0, "spread8");
    let (dh, dv) = against_catenary(&cfg, &m, "spread8");
    assert!(dh < 0.01 && dv < 0.01, "H off by {dh}, V by {dv}");
    let f = m.fairlead_forces();
    let (sx, sy): (f64, f64) = (f.iter().map(|f| f[0]).sum(), f.iter().map(|f| f[1]).sum());
    let h = f[0][0].hypot(f[0][1]);
    println!("spread8: sum of the horizontal forces ({sx:.2e}, {sy:.2e}) N, one line's H {h:.1} N");
    assert!(sx.abs() < 1e-6 * h && sy.abs() < 1e-6 * h, "({sx}, {sy})");
}

/// `anchor == fairlead + radius (cos, sin)(azimuth)` on the seabed, within 1e-9 m.
fn assert_anchor(cfg: &SystemConfig, i: usize, azimuth_deg: f64, radius: f64) {
    let l = &cfg.lines[i];
    let (s, c) = azimuth_deg.to_radians().sin_cos();
    let want = [l.fairlead[0] + radius * c, l.fairlead[1] + radius * s];
    let dx = l.anchor[0] - l.fairlead[0];
    let dy = l.anchor[1] - l.fairlead[1];
    assert!(
        (l.anchor[0] - want[0]).abs() < 1e-9 && (l.anchor[1] - want[1]).abs() < 1e-9,
        "{}: anchor {:?}, want {want:?}",
        l.name,
        l.anchor
    );
    assert!(((dx.hypot(dy)) - radius).abs() < 1e-9, "{}", l.name);
    assert_eq!(l.anchor[2], -cfg.environment.water_depth, "{}", l.name);
}

/// examples/spread8.json is docs/method.md's spread8: the slack system's line type, seabed,
/// environment; fairleads at the hull corners, two lines per corner at the given azimuths,
/// each anchored 1080 m from its fairlead on the seabed at 400 m; 1200 m lines.
#[test]
fn spread8_is_as_specified() {
    let cfg = load("spread8");
    let slack = load("slack");
    assert_eq!(cfg.environment, slack.environment);
    assert_eq!(cfg.environment.water_depth, 400.0);
    assert_eq!(cfg.seabed, slack.seabed);
    assert_eq!(cfg.line_types, slack.line_types);
    let corners = [
        ("bow_port", [100.0, 25.0, 0.0], [40.0, 50.0]),
        ("stern_port", [-100.0, 25.0, 0.0], [130.0, 140.0]),
        ("stern_starboard", [-100.0, -25.0, 0.0], [220.0, 230.0]),
        ("bow_starboard", [100.0, -25.0, 0.0], [310.0, 320.0]),
    ];
    assert_eq!(cfg.lines.len(), 8);
    let mut i = 0;
    for (corner, fairlead, azimuths) in corners {
        for az in azimuths {
            let l = &cfg.lines[i];
            assert_eq!(l.name, format!("{corner}_{az}"));
            assert_eq!(l.fairlead, fairlead, "{}", l.name);
            assert_eq!(l.length, Some(1200.0));
            assert_eq!(l.line_type.as_deref(), Some("paper_line"));
            assert_anchor(&cfg, i, az, 1080.0);
            i += 1;
        }
    }
}

/// examples/turret3.json is docs/method.md's turret3: 150 m depth, the turret at
/// (80, 0, -15) m, three lines at 0, 120, 240 deg anchored 600 m from it on the seabed,
/// 680 m long, 80 segments, the 0.095 m studless chain's rule-of-thumb properties.
#[test]
fn turret3_is_as_specified() {
    let cfg = load("turret3");
    assert_eq!(cfg.environment.water_depth, 150.0);
    assert_eq!(cfg.seabed, load("slack").seabed);
    assert_eq!(cfg.lines.len(), 3);
    for (i, az) in [0.0, 120.0, 240.0].into_iter().enumerate() {
        let l = &cfg.lines[i];
        assert_eq!(l.fairlead, [80.0, 0.0, -15.0]);
        assert_eq!(l.length, Some(680.0));
        assert_eq!(l.segments, Some(80));
        assert_anchor(&cfg, i, az, 600.0);
        let lt = cfg.line_type(i);
        assert!((lt.diameter - 1.8 * 0.095).abs() < 1e-15, "{}", lt.diameter);
        assert_eq!(lt.displaced_area(), lt.area());
        assert_eq!(lt.mass_per_length, 180.0);
        assert_eq!(lt.ea(), 7.71e8);
        assert_eq!((lt.cdn, lt.cdt, lt.can, lt.cat), (1.333, 0.64, 1.0, 0.5));
    }
}
