//! Unit tests of one lumped-mass line (module `tests` of `src/physics/line.rs`).
use super::*;

pub(crate) fn slack() -> SystemConfig {
    SystemConfig::from_file(format!(
        "{}/examples/slack.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The reference step: all forces by [`LumpedLine::node_accelerations`] (fresh buffers,
/// whole state), then symplectic Euler component by component.
fn reference_step(line: &mut LumpedLine, dt: f64, x_next: f64, v_next: f64) {
    let n = line.params.segments;
    let (acc, _) = line.node_accelerations();
    for (i, a) in acc.iter().enumerate().take(n).skip(1) {
        let (mut r, mut v) = (line.pos.get(i), line.vel.get(i));
        for c in 0..3 {
            v[c] += dt * a[c];
            r[c] += dt * v[c];
        }
        line.pos.set(i, r);
        line.vel.set(i, v);
    }
    line.set_fairlead(x_next, v_next);
}

/// The fused, optimised [`LumpedLine::step`] (scratch reused, health check folded in)
/// follows the reference step: 20 s of a 10 m / 8 s surge with the line on and off the
/// seabed. (Both evaluate the forces by `accelerations`; they agree to the last bit.)
#[test]
fn fused_step_matches_the_reference_forces() {
    let cfg = slack();
    let mut a = LumpedLine::new(&cfg, 0);
    a.place_at_rest(0.0, 0.0).unwrap();
    let mut b = a.clone();
    let dt = 0.8 * a.params.critical_time_step();
    let w = 2.0 * std::f64::consts::PI / 8.0;
    let steps = (20.0 / dt) as usize;
    let (mut worst, mut peak): (f64, f64) = (0.0, 0.0);
    for k in 1..=steps {
        let t = k as f64 * dt;
        let (x, v) = (10.0 * (w * t).sin(), 10.0 * w * (w * t).cos());
        a.step(dt, x, v);
        reference_step(&mut b, dt, x, v);
        peak = peak.max(b.fairlead_force().norm());
        worst = worst.max((a.fairlead_force() - b.fairlead_force()).norm());
    }
    let worst = worst / peak;
    println!("largest fairlead-force difference over the peak force: {worst:.2e}");
    assert!(worst < 1e-8, "{worst}");
}

#[test]
fn mass_matrix_inverse_is_exact() {
    // M^-1 (M u) = u for a node whose mean tangent is oblique.
    let cfg = slack();
    let mut line = LumpedLine::new(&cfg, 0);
    line.params.added_tangential = 123.0;
    line.params.weight = 0.0;
    line.params.drag_normal = 0.0;
    line.params.drag_tangential = 0.0;
    line.params.ea = 0.0;
    line.params.ba = 0.0;
    let p = line.params;
    let n = p.segments;
    // Straight oblique line, well above the seabed.
    let dir = [0.6, 0.0, 0.8];
    for k in 0..=n {
        let s = k as f64 * p.l0 * 0.9;
        line.pos
            .set(k, Vec3::new(s * dir[0], 0.0, -300.0 + s * dir[2] * 0.01));
    }
    // With EA = 0 there is no force: set a force via a pseudo weight and check a.
    line.params.weight = 1000.0;
    let (acc, _) = line.node_accelerations();
    let q = (line.pos.get(3) - line.pos.get(1)).normalize();
    let a = acc[2];
    // M a should equal (0, 0, -1000).
    let at = a.dot(&q);
    let an = a - q * at;
    let ma: Vec<f64> = (0..3)
        .map(|c| (p.mass + p.added_normal) * an[c] + (p.mass + 123.0) * at * q[c])
        .collect();
    assert!(
        ma[0].abs() < 1e-9 && ma[1].abs() < 1e-9 && (ma[2] + 1000.0).abs() < 1e-9,
        "{ma:?}"
    );
}

/// Every compiled version of the step ([`Isa`]) gives the portable path's bits: 20 s of a
/// 10 m / 8 s surge (seabed contact, slack and taut segments) on lines of 20 segments (the
/// padded arrays' last chunk part-used on every path) and 13 (ragged for every width), each
/// path forced on a copy of the line. Where the CPU lacks a path's features its dispatcher
/// runs the portable clone, and the test compares the portable code with itself for it.
/// Tolerance zero: every SIMD lane does the scalar code's IEEE operations in its order and
/// no fused multiply-add is formed (see `line_step`).
#[test]
fn every_compiled_step_agrees_with_the_portable_one_to_the_bit() {
    for segments in [20, 13] {
        let cfg = slack().with_segments(segments);
        let mut portable = LumpedLine::new(&cfg, 0);
        portable.place_at_rest(0.0, 0.0).unwrap();
        assert_eq!(portable.isa, Isa::detect());
        println!("detected path: {:?}", portable.isa);
        portable.isa = Isa::Portable;
        let mut others: Vec<LumpedLine> = [Isa::Avx2Fma, Isa::Avx512]
            .into_iter()
            .map(|isa| {
                let mut l = portable.clone();
                l.isa = isa;
                l
            })
            .collect();
        let dt = 0.8 * portable.params.critical_time_step();
        let w = 2.0 * std::f64::consts::PI / 8.0;
        let mut bed = 0usize;
        for k in 1..=(20.0 / dt) as usize {
            let t = k as f64 * dt;
            let (x, v) = (10.0 * (w * t).sin(), 10.0 * w * (w * t).cos());
            let hp = portable.step(dt, x, v);
            for o in &mut others {
                let h = o.step(dt, x, v);
                assert_eq!(h.max_strain.to_bits(), hp.max_strain.to_bits());
                assert_eq!(h.max_speed.to_bits(), hp.max_speed.to_bits());
            }
            bed += portable
                .pos
                .iter()
                .filter(|r| r.z < -portable.params.seabed.depth)
                .count();
        }
        for o in &others {
            assert_eq!(o.pos, portable.pos, "{:?}, {segments} segments", o.isa);
            assert_eq!(o.vel, portable.vel, "{:?}, {segments} segments", o.isa);
        }
        assert!(bed > 0, "the run never touched the seabed");
    }
}
