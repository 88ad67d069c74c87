//! Real-time factor of the lumped-mass model (simulated seconds per wall-clock second) of the
//! slack system at 10, 20, 40 and 80 segments per line, and the growth exponent `p` of the
//! cost per simulated second, `cost ~ N^p` (least squares on log-log).
//!
//! `cargo bench -p mooring-bench --bench lumped` (criterion measures one simulated second per iteration; the
//! summary after it times 200 simulated seconds per discretisation and prints, per segment
//! count, the step in use, the thread CPU time and wall time per simulated second, the
//! real-time factor on CPU time (simulated seconds per CPU second; wall time is inflated on a
//! loaded machine, CPU time much less so) and the cost per node and step; then the fitted
//! growth exponent). Then the spread systems of docs/method.md (`examples/spread8.json`,
//! `examples/turret3.json`) under a three-degree-of-freedom motion: real-time factor per
//! segment count and the cost of one quasi-static evaluation of all lines' loads. See
//! `benches/PERFORMANCE.md`.
use criterion::{BenchmarkId, Criterion};
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::model::Surge;
use mooring_fmu::physics::kinematics::{Pose, PoseAccel, PoseRate, VesselMotion};
use mooring_fmu::physics::lumped::LumpedMass;
use mooring_fmu::physics::statics::StaticSystem;
use std::f64::consts::PI;
use std::time::{Duration, Instant};

const SEGMENTS: [usize; 4] = [10, 20, 40, 80];

/// Slow drift 100 s / 20 m plus a 10 s / 2 m wave-frequency component.
fn motion(t: f64) -> Surge {
    let (w1, a1) = (2.0 * PI / 100.0, 20.0);
    let (w2, a2) = (2.0 * PI / 10.0, 2.0);
    Surge {
        x: a1 * (w1 * t).sin() + a2 * (w2 * t).sin(),
        v: a1 * w1 * (w1 * t).cos() + a2 * w2 * (w2 * t).cos(),
        a: -a1 * w1 * w1 * (w1 * t).sin() - a2 * w2 * w2 * (w2 * t).sin(),
    }
}

fn config(segments: usize) -> SystemConfig {
    SystemConfig::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/slack.json"
    ))
    .expect("examples/slack.json")
    .with_segments(segments)
}

fn advance_one_second(m: &mut LumpedMass) {
    let t0 = m.time();
    m.advance_with(1.0, &|s| motion(t0 + s))
        .expect("no divergence");
}

fn main() {
    let test_mode = std::env::args().any(|a| a == "--test");
    let mut c = Criterion::default()
        .sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1))
        .configure_from_args();
    {
        let mut group = c.benchmark_group("lumped_slack_one_simulated_second");
        for n in SEGMENTS {
            group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
                let mut m = LumpedMass::new(&config(n)).expect("model");
                b.iter(|| advance_one_second(&mut m));
            });
        }
        group.finish();
    }
    c.final_summary();
    if test_mode {
        return;
    }

    let sim = 200.0;
    println!(
        "\nlumped-mass model, slack system (2 lines), {sim} simulated s of a 20 m / 100 s drift \
         + 2 m / 10 s surge, advanced 1 s per call:"
    );
    println!(
        "{:>8} {:>11} {:>11} {:>15} {:>15} {:>12} {:>14}",
        "segments",
        "dt [s]",
        "steps/s",
        "CPU [ms/sim s]",
        "wall [ms/sim s]",
        "RTF (CPU)",
        "ns/(node step)"
    );
    let mut pts = Vec::new();
    for n in SEGMENTS {
        let cfg = config(n);
        let mut m = LumpedMass::new(&cfg).expect("model");
        for _ in 0..5 {
            advance_one_second(&mut m);
        }
        let cpu0 = mooring_fmu::cputime::thread();
        let start = Instant::now();
        for _ in 0..sim as usize {
            advance_one_second(&mut m);
        }
        let wall = start.elapsed().as_secs_f64();
        // Wall time when the CPU time cannot be read.
        let cpu = match (cpu0, mooring_fmu::cputime::thread()) {
            (Some(a), Some(b)) => b - a,
            _ => wall,
        };
        let steps_per_s = (1.0 / m.time_step()).ceil();
        let node_steps = steps_per_s * sim * (n as f64 - 1.0) * cfg.lines.len() as f64;
        println!(
            "{n:>8} {:>11.5} {steps_per_s:>11.0} {:>15.3} {:>15.3} {:>12.0} {:>14.1}",
            m.time_step(),
            1e3 * cpu / sim,
            1e3 * wall / sim,
            sim / cpu,
            1e9 * cpu / node_steps
        );
        pts.push(((n as f64).ln(), (cpu / sim).ln()));
    }
    let k = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / k,
        pts.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let p = pts.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum::<f64>()
        / pts.iter().map(|q| (q.0 - mx).powi(2)).sum::<f64>();
    println!(
        "fitted growth exponent (least squares on log-log, {:?} segments): \
         CPU per simulated second ~ N^{p:.2} \
         (N nodes times N/dt steps would be N^2 at a step ~ 1/N; the seabed-limited step \
         of the coarse lines makes it smaller)",
        SEGMENTS
    );
    spread_rows();
}

/// Surge, sway and yaw together: 10 m / 100 s and 1 m / 10 s in surge, 6 m / 120 s in sway,
/// 0.03 rad / 150 s in yaw (exact rates and accelerations).
fn motion3(t: f64) -> VesselMotion {
    let h = |a: f64, period: f64| {
        let w = 2.0 * PI / period;
        (
            a * (w * t).sin(),
            a * w * (w * t).cos(),
            -a * w * w * (w * t).sin(),
        )
    };
    let (x1, v1, a1) = h(10.0, 100.0);
    let (x2, v2, a2) = h(1.0, 10.0);
    let (y, vy, ay) = h(6.0, 120.0);
    let (psi, r, r_dot) = h(0.03, 150.0);
    VesselMotion {
        pose: Pose { x: x1 + x2, y, psi },
        rate: PoseRate { vx: v1 + v2, vy, r },
        accel: PoseAccel {
            ax: a1 + a2,
            ay,
            r_dot,
        },
    }
}

fn spread_rows() {
    let sim = 50.0;
    println!(
        "\nspread systems, {sim} simulated s of a surge + sway + yaw motion, advanced 1 s per call:"
    );
    println!(
        "{:>8} {:>8} {:>11} {:>15} {:>12} {:>20}",
        "system", "segments", "dt [s]", "CPU [ms/sim s]", "RTF (CPU)", "quasi-static [us]"
    );
    for (name, segments) in [
        ("spread8", [10, 20, 40].as_slice()),
        ("turret3", [40, 80].as_slice()),
    ] {
        let path = format!("{}/../examples/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let base = SystemConfig::from_file(&path).expect("examples/ system");
        // One quasi-static evaluation of all lines' loads.
        let qs = StaticSystem::new(&base);
        let reps = 2000;
        let start = Instant::now();
        let mut acc = 0.0;
        for k in 0..reps {
            acc += qs.loads(motion3(k as f64 * 0.1).pose).expect("loads").fx;
        }
        let per_eval = start.elapsed().as_secs_f64() / reps as f64;
        std::hint::black_box(acc);
        for &n in segments {
            let cfg = base.with_segments(n);
            let mut m = LumpedMass::new(&cfg).expect("model");
            m.initialize_motion(&motion3(0.0)).expect("start");
            let cpu0 = mooring_fmu::cputime::thread();
            let wall0 = Instant::now();
            for k in 0..sim as usize {
                let t0 = k as f64;
                m.advance_motion(1.0, &|s| motion3(t0 + s))
                    .expect("no divergence");
            }
            let wall = wall0.elapsed().as_secs_f64();
            let cpu = match (cpu0, mooring_fmu::cputime::thread()) {
                (Some(a), Some(b)) => b - a,
                _ => wall,
            };
            println!(
                "{name:>8} {n:>8} {:>11.5} {:>15.3} {:>12.0} {:>20.1}",
                m.time_step(),
                1e3 * cpu / sim,
                sim / cpu,
                1e6 * per_eval
            );
        }
    }
}
