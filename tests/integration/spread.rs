//! Spread moorings in three degrees of freedom: the quasi-static loads and stiffness
//! of spread8 and turret3 (docs/method.md; `examples/spread8.json`, `examples/turret3.json`), a line of sections
//! against the lumped-mass static shape, the lumped-mass model held still at a pose, and the
//! three-degree-of-freedom path under a pure surge motion against the surge interface. Run with
//! `cargo test --release --test integration spread:: -- --nocapture` to see the measured numbers.
use crate::common;

use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::model::{ForceModel, Surge, SurgeReaction};
use mooring_fmu::physics::catenary::{Catenary, LineProps};
use mooring_fmu::physics::kinematics::{Pose, VesselMotion};
use mooring_fmu::physics::lumped::LumpedMass;
use mooring_fmu::physics::statics::StaticSystem;

fn data(name: &str) -> SystemConfig {
    SystemConfig::from_file(format!(
        "{}/examples/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn example(name: &str) -> SystemConfig {
    SystemConfig::from_file(format!(
        "{}/examples/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn pose(x: f64, y: f64, psi: f64) -> Pose {
    Pose { x, y, psi }
}

/// Each line's force, and the sums, from an independent evaluation: the fairlead rotated and
/// moved by hand, the single-line catenary for its span and height.
#[test]
fn every_line_is_its_own_catenary() {
    for name in ["spread8", "turret3"] {
        let cfg = data(name);
        let sys = StaticSystem::new(&cfg);
        for q in [
            pose(0.0, 0.0, 0.0),
            pose(12.0, -7.0, 0.05),
            pose(-20.0, 15.0, -0.08),
        ] {
            let loads = sys.loads(q).unwrap();
            let (s, c) = q.psi.sin_cos();
            let (mut fx, mut fy, mut fz, mut mz) = (0.0, 0.0, 0.0, 0.0);
            for (i, l) in cfg.lines.iter().enumerate() {
                let b = l.fairlead;
                let rho = [c * b[0] - s * b[1], s * b[0] + c * b[1]];
                let p = [q.x + rho[0], q.y + rho[1], b[2]];
                let d = [p[0] - l.anchor[0], p[1] - l.anchor[1]];
                let span = d[0].hypot(d[1]);
                let lt = cfg.line_type(i);
                let cat = Catenary::solve(
                    LineProps {
                        length: l.total_length(),
                        weight: lt.weight_in_water(&cfg.environment),
                        ea: lt.ea(),
                    },
                    span,
                    p[2] - l.anchor[2],
                )
                .unwrap();
                let f = [-cat.h * d[0] / span, -cat.h * d[1] / span, -cat.v];
                fx += f[0];
                fy += f[1];
                fz += f[2];
                mz += rho[0] * f[1] - rho[1] * f[0];
                let t = loads.tensions[i];
                assert!(
                    (t - cat.fairlead_tension()).abs() <= 1e-9 * t,
                    "{name} {q:?} line {i}"
                );
            }
            let scale = loads.tensions.iter().sum::<f64>();
            for (a, b, what) in [
                (loads.fx, fx, "Fx"),
                (loads.fy, fy, "Fy"),
                (loads.fz, fz, "Fz"),
                (loads.mz / 100.0, mz / 100.0, "Mz/100 m"),
            ] {
                assert!(
                    (a - b).abs() <= 1e-9 * scale,
                    "{name} {q:?} {what}: {a} vs {b}"
                );
            }
        }
    }
    // Every spread8 line alone is the paper's slack line at its mean position.
    let slack = StaticSystem::new(&example("slack"));
    let t0 = slack.pretensions().unwrap()[0];
    let spread = data("spread8");
    for t in StaticSystem::new(&spread)
        .loads(Pose::default())
        .unwrap()
        .tensions
    {
        assert!((t / t0 - 1.0).abs() < 1e-9, "{t} vs {t0}");
    }
}

#[test]
fn spread8_symmetry_surge_and_yaw_sweeps() {
    let sys = StaticSystem::new(&data("spread8"));
    let mean = sys.loads(Pose::default()).unwrap();
    let scale = mean.tensions.iter().sum::<f64>();
    assert!(mean.fx.abs() < 1e-9 * scale && mean.fy.abs() < 1e-9 * scale);
    assert!(mean.mz.abs() < 1e-9 * scale * 100.0, "mean Mz {}", mean.mz);
    let (mut worst_fy, mut worst_yaw): (f64, f64) = (0.0, 0.0);
    for k in 0..=40 {
        let x = -40.0 + 2.0 * k as f64;
        let l = sys.loads(pose(x, 0.0, 0.0)).unwrap();
        worst_fy = worst_fy.max(l.fy.abs() / scale);
        if x > 0.0 {
            assert!(l.fx < 0.0, "restoring at x = {x}: Fx {}", l.fx);
        }
        let psi = -0.2 + 0.01 * k as f64;
        let l = sys.loads(pose(0.0, 0.0, psi)).unwrap();
        worst_yaw = worst_yaw.max(l.fx.abs().max(l.fy.abs()) / scale);
        if psi > 1e-12 {
            assert!(
                l.mz < 0.0,
                "restoring yaw moment at psi = {psi}: Mz {}",
                l.mz
            );
        }
    }
    println!("spread8: |Fy|/sum T on the surge sweep <= {worst_fy:.2e}; |Fx|,|Fy| on the yaw sweep <= {worst_yaw:.2e}");
    assert!(worst_fy < 1e-9, "{worst_fy}");
    assert!(worst_yaw < 1e-9, "{worst_yaw}");
}

/// The analytic stiffness matrix is symmetric and equals central differences of the loads.
#[test]
fn stiffness_matrix_is_symmetric_and_matches_differences() {
    for name in ["spread8", "turret3"] {
        let sys = StaticSystem::new(&data(name));
        for q in [pose(0.0, 0.0, 0.0), pose(8.0, -5.0, 0.04)] {
            let k = sys.stiffness_matrix(q).unwrap();
            let steps = [1e-3, 1e-3, 1e-5];
            let g = |p: Pose| {
                let l = sys.loads(p).unwrap();
                [l.fx, l.fy, l.mz]
            };
            let mut worst_sym: f64 = 0.0;
            let mut worst_fd: f64 = 0.0;
            for b in 0..3 {
                let (mut p, mut m) = (q, q);
                match b {
                    0 => (p.x += steps[0], m.x -= steps[0]),
                    1 => (p.y += steps[1], m.y -= steps[1]),
                    _ => (p.psi += steps[2], m.psi -= steps[2]),
                };
                let (gp, gm) = (g(p), g(m));
                for a in 0..3 {
                    let fd = -(gp[a] - gm[a]) / (2.0 * steps[b]);
                    let scale = (k[a][a] * k[b][b]).abs().sqrt();
                    worst_fd = worst_fd.max((fd - k[a][b]).abs() / scale);
                    worst_sym = worst_sym.max((k[a][b] - k[b][a]).abs() / scale);
                }
            }
            println!(
                "{name} at {q:?}: K = {k:?}; asymmetry {worst_sym:.1e}, central differences {worst_fd:.1e} (relative to sqrt(K_aa K_bb))"
            );
            assert!(worst_sym < 1e-6, "{name}: asymmetry {worst_sym}");
            assert!(worst_fd < 1e-5, "{name}: vs differences {worst_fd}");
            assert!(k[0][0] > 0.0 && k[1][1] > 0.0 && k[2][2] > 0.0, "{k:?}");
        }
    }
}

/// A chain - wire - chain line in 300 m of water, the lower chain partly on the seabed.
fn chain_wire_chain(segments: [usize; 3]) -> SystemConfig {
    let mut v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(format!(
            "{}/examples/turret3.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap(),
    )
    .unwrap();
    v["name"] = "chain_wire_chain".into();
    v["environment"]["water_depth"] = 300.0.into();
    v["line_types"]["wire"] = serde_json::json!({
        "diameter": 0.09, "mass_per_length": 35.0, "axial_stiffness": 6.0e8,
        "cdn": 1.2, "cdt": 0.01, "can": 1.0, "cat": 0.0, "internal_damping": 4.0e5
    });
    v["lines"] = serde_json::json!([{
        "name": "cwc",
        "anchor": [-1100.0, 0.0, -300.0],
        "fairlead": [0.0, 0.0, 0.0],
        "sections": [
            {"line_type": "chain_95", "length": 300.0, "segments": segments[0]},
            {"line_type": "wire", "length": 800.0, "segments": segments[1]},
            {"line_type": "chain_95", "length": 100.0, "segments": segments[2]}
        ]
    }]);
    SystemConfig::from_json_value(v, None).unwrap()
}

#[test]
fn sectioned_catenary_equals_the_lumped_static_shape() {
    let qs = StaticSystem::new(&chain_wire_chain([1, 1, 1]));
    for x in [0.0, 20.0] {
        let l = qs.loads(pose(x, 0.0, 0.0)).unwrap();
        let h_qs = l.fx.hypot(l.fy);
        for segs in [[30, 40, 10], [90, 120, 30]] {
            let cfg = chain_wire_chain(segs);
            let mut m = LumpedMass::new(&cfg).unwrap();
            m.initialize_motion(&VesselMotion::at_rest(pose(x, 0.0, 0.0)))
                .unwrap();
            let f = m
                .loads_at(&VesselMotion::at_rest(pose(x, 0.0, 0.0)))
                .unwrap();
            let h = f.fx.hypot(f.fy);
            let rel = h / h_qs - 1.0;
            println!("chain-wire-chain at x = {x} m, {segs:?} segments: H {h:.1} N, catenary {h_qs:.1} N ({:+.3}%)", 100.0 * rel);
            if segs[0] == 90 {
                assert!(rel.abs() < 0.005, "{rel}");
            }
        }
    }
}

/// Held still at a pose with x, y and psi all non-zero, the lumped-mass loads equal the
/// quasi-static ones within 0.5% (and stay so for two seconds). spread8 at 40 segments per
/// line: at its file's 20, Fx and Fy are within 0.25% but Mz, a sum of moments that partly
/// cancel, is 0.51% off (printed); turret3 at its file's 80 (docs/method.md).
#[test]
fn lumped_mass_held_still_at_a_pose_equals_quasi_static() {
    for (name, segments, q, tol) in [
        ("spread8", 20, pose(15.0, -9.0, 0.04), 0.01),
        ("spread8", 40, pose(15.0, -9.0, 0.04), 0.005),
        ("turret3", 80, pose(12.0, 8.0, -0.05), 0.005),
    ] {
        let cfg = data(name).with_segments(segments);
        let qs = StaticSystem::new(&cfg).loads(q).unwrap();
        let mut m = LumpedMass::new(&cfg).unwrap();
        let still = VesselMotion::at_rest(q);
        m.initialize_motion(&still).unwrap();
        let start = m.loads_at(&still).unwrap();
        m.advance_from(&still, 2.0).unwrap();
        let after = m.loads_at(&still).unwrap();
        let hsum: f64 = qs.tensions.iter().sum();
        for (l, when) in [(&start, "start"), (&after, "after 2 s")] {
            let d = [
                (l.fx - qs.fx) / hsum,
                (l.fy - qs.fy) / hsum,
                (l.mz - qs.mz) / (100.0 * hsum),
            ];
            println!(
                "{name} ({segments} segments) at {q:?} ({when}): Fx {:.1} / {:.1} N, Fy {:.1} / {:.1} N, Mz {:.4e} / {:.4e} N m (lumped / catenary); differences over the sum of tensions {:.2e}, {:.2e}, {:.2e}",
                l.fx, qs.fx, l.fy, qs.fy, l.mz, qs.mz, d[0], d[1], d[2]
            );
            for (k, (a, b)) in [(l.fx, qs.fx), (l.fy, qs.fy), (l.mz, qs.mz)]
                .iter()
                .enumerate()
            {
                assert!(
                    (a - b).abs()
                        <= tol * b.abs().max(0.05 * if k == 2 { 100.0 * hsum } else { hsum }),
                    "{name} {when} component {k}: {a} vs {b}"
                );
            }
            // The lumped fairlead force leaves out half a segment's weight in water
            // (line.rs): the catenary's tension with that taken off its vertical force.
            let sys = StaticSystem::new(&cfg);
            let map = still.rigid_map(cfg.reference_point().into());
            for (i, t) in l.tensions.iter().enumerate() {
                let (st, _) = sys.line_state_at(i, &map).unwrap();
                let lt = cfg.line_type(i);
                let half = 0.5 * lt.weight_in_water(&cfg.environment) * cfg.lines[i].total_length()
                    / cfg.lines[i].total_segments() as f64;
                let tq = st.catenary.h().hypot(st.catenary.v() - half);
                assert!(
                    (t / tq - 1.0).abs() < tol,
                    "{name} {when}: tension {t} vs {tq}"
                );
            }
        }
    }
}

/// A pure surge motion through the three-degree-of-freedom interface gives exactly what the
/// surge interface gives: `Fx = -R` and the same tensions, bit for bit.
#[test]
fn pure_surge_through_the_spread_path_is_bit_identical() {
    for name in ["slack", "taut"] {
        let cfg = example(name);
        let mut a = LumpedMass::new(&cfg).unwrap();
        let mut b = LumpedMass::new(&cfg).unwrap();
        let h = 0.05;
        let at = |t: f64| {
            let w = 2.0 * std::f64::consts::PI / 9.0;
            Surge {
                x: 6.0 * (w * t).sin() + 0.5 * t,
                v: 6.0 * w * (w * t).cos() + 0.5,
                a: -6.0 * w * w * (w * t).sin(),
            }
        };
        a.initialize(&(at(0.0)).motion()).unwrap();
        let s0 = at(0.0);
        b.initialize_motion(&VesselMotion::surge(s0.x, s0.v, s0.a))
            .unwrap();
        for i in 0..400 {
            let s = at(i as f64 * h);
            let m = VesselMotion::surge(s.x, s.v, s.a);
            let r = a.reaction(s).unwrap().newtons();
            let l = b.loads_at(&m).unwrap();
            assert_eq!(l.fx.to_bits(), (-r).to_bits(), "{name} sample {i}");
            let ta = a.tensions_at(s);
            for (x, y) in ta.iter().zip(&l.tensions) {
                assert_eq!(x.to_bits(), y.to_bits());
            }
            a.advance(&s.motion(), h).unwrap();
            b.advance_from(&m, h).unwrap();
        }
        assert_eq!(a.save_state(), b.save_state());
    }
}

/// A three-degree-of-freedom motion file through `mooring simulate`: the columns and the
/// numbers of the library's loop.
#[test]
fn simulate_command_with_a_three_dof_file() {
    let dir = tempfile::tempdir().unwrap();
    let motion = dir.path().join("m.csv");
    let out = dir.path().join("out.csv");
    let mut text = String::from("t,x,y,psi,vx,vy,r\n");
    for k in 0..60 {
        let t = k as f64 * 0.1;
        text.push_str(&format!(
            "{t},{},{},{},{},{},{}\n",
            0.2 * t * t,
            -0.1 * t * t,
            0.002 * t * t,
            0.4 * t,
            -0.2 * t,
            0.004 * t
        ));
    }
    std::fs::write(&motion, &text).unwrap();
    let system = format!("{}/examples/spread8.json", env!("CARGO_MANIFEST_DIR"));
    let st = std::process::Command::new(common::mooring_bin())
        .args(["simulate", "--system", &system, "--motion"])
        .arg(&motion)
        .arg("-o")
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let csv = std::fs::read_to_string(&out).unwrap();
    let mut rows = csv.lines();
    let header = rows.next().unwrap();
    assert!(
        header.starts_with("t,x,y,psi,Fx,Fy,Fz,Mz,T_bow_port_40,"),
        "{header}"
    );
    let series =
        mooring_fmu::io::motion::MotionSeries::from_csv_str(&text, std::path::Path::new("m"))
            .unwrap();
    let mut m = LumpedMass::new(&data("spread8")).unwrap();
    m.initialize_motion(&series.motion(0)).unwrap();
    for i in 0..series.len() {
        let now = series.motion(i);
        let l = m.loads_at(&now).unwrap();
        let row: Vec<f64> = rows
            .next()
            .unwrap()
            .split(',')
            .map(|f| f.parse().unwrap())
            .collect();
        assert_eq!(row.len(), 8 + 8);
        assert_eq!(
            &row[..8],
            &[
                series.t[i],
                now.pose.x,
                now.pose.y,
                now.pose.psi,
                l.fx,
                l.fy,
                l.fz,
                l.mz
            ]
        );
        assert_eq!(&row[8..], &l.tensions[..]);
        if i + 1 < series.len() {
            m.advance_from(&now, series.t[i + 1] - series.t[i]).unwrap();
        }
    }
}

/// `mooring static --sweep` and `mooring stiffness` write what the library computes.
#[test]
fn static_sweep_and_stiffness_commands() {
    let system = format!("{}/examples/turret3.json", env!("CARGO_MANIFEST_DIR"));
    let o = std::process::Command::new(common::mooring_bin())
        .args([
            "static",
            "--system",
            &system,
            "--sweep",
            "yaw",
            "--range",
            "0.1",
            "--points",
            "3",
            "--pose",
            "1,-2,0.01",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "x,y,psi,Fx,Fy,Fz,Mz,T_chain_0,T_chain_120,T_chain_240"
    );
    let sys = StaticSystem::new(&data("turret3"));
    for (k, line) in lines.enumerate() {
        let v: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        let q = pose(1.0, -2.0, 0.01 + (-0.1 + 0.1 * k as f64));
        assert_eq!(v[2], q.psi);
        let l = sys.loads(q).unwrap();
        assert_eq!(&v[3..7], &[l.fx, l.fy, l.fz, l.mz]);
    }
    let o = std::process::Command::new(common::mooring_bin())
        .args(["stiffness", "--system", &system])
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("N m/rad") && text.contains("Mz"), "{text}");
    let k = sys.stiffness_matrix(Pose::default()).unwrap();
    assert!(text.contains(&format!("{:.6e}", k[0][0])), "{text}");
}
