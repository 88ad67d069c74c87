//! The lumped-mass model's [`Jacobian`] for the current state: the partials of the loads of
//! [`LumpedMass::loads_at`] with respect to the vessel motion, every node but the fairleads
//! held where the state has them (the derivative of the output now; across a step the nodes
//! respond too, which this does not describe).
//!
//! The force of line `i` on its fairlead is `f = -F(d, dv)`, `F` the last segment's force on
//! its first node ([`SegmentLaw::force_partials`]) with `d = p - r_(N-1)`,
//! `dv = v_p - v_(N-1)`, the fairlead at `p = o + (x, y, 0) + rho`, moving at
//! `v_p = (vx - r rho_y, vy + r rho_x, 0)` ([`crate::physics::kinematics`]). With
//! `e_psi = (-rho_y, rho_x, 0)` (`d rho / d psi`):
//! `dp/dx = e_x`, `dp/dy = e_y`, `dp/dpsi = e_psi`; `dv_p/dvx = e_x`, `dv_p/dvy = e_y`,
//! `dv_p/dr = e_psi`, `dv_p/dpsi = -r (rho_x, rho_y, 0)`; nothing depends on the
//! accelerations (their three columns are 0). Then `df/dq = -(F_d dp/dq + F_dv dv_p/dq)`,
//! `Fx, Fy, Fz = sum f`, `dMz/dq = sum (rho_x df_y - rho_y df_x) + [q = psi] (e_psi,x f_y -
//! e_psi,y f_x)` and `dT_i/dq = f . df/dq / |f|` (0 for a slack line).
//!
//! [`SegmentLaw::force_partials`]: crate::physics::segment::SegmentLaw::force_partials

use crate::model::jacobian::{Input, Jacobian, Linearized, Output};
use crate::model::ModelError;
use crate::physics::kinematics::VesselMotion;
use crate::physics::lumped::LumpedMass;
use crate::physics::vector::Vec3;

/// `m v` for a 3x3 matrix `m` (row-major).
fn mul(m: &[[f64; 3]; 3], v: Vec3) -> Vec3 {
    Vec3::new(
        m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
        m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
        m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
    )
}

impl LumpedMass {
    /// The Jacobian at `now` with the state's nodes held (module docs).
    pub fn jacobian(&self, now: &VesselMotion) -> Result<Jacobian, ModelError> {
        // The checks of the loads (a diverged model, non-finite motion), and `f` itself.
        let loads = self.loads_at(now)?;
        let map = now.rigid_map(self.origin);
        let r = now.rate.r;
        let mut j = Jacobian::zeros(self.lines.len());
        for (i, l) in self.lines.iter().enumerate() {
            let n = l.params.segments;
            let (p, vp) = l.fairlead_kinematics(&map);
            let law = l.params.segment_law();
            let (f_d, f_dv) = l
                .law_of(n - 1, &law)
                .force_partials(p - l.pos.get(n - 1), vp - l.vel.get(n - 1));
            let f = l.fairlead_force_with(p, vp);
            let rho = map.rotate(l.fairlead_body);
            let e_psi = Vec3::new(-rho.y, rho.x, 0.0);
            let (ex, ey, zero) = (Vec3::x(), Vec3::y(), Vec3::zeros());
            let columns = [
                (Input::X, ex, zero),
                (Input::Y, ey, zero),
                (Input::Psi, e_psi, Vec3::new(-r * rho.x, -r * rho.y, 0.0)),
                (Input::Vx, zero, ex),
                (Input::Vy, zero, ey),
                (Input::R, zero, e_psi),
            ];
            let t = loads.tensions[i];
            for (q, dp, dvp) in columns {
                let df = -(mul(&f_d, dp) + mul(&f_dv, dvp));
                j.add(Output::Fx, q, df.x);
                j.add(Output::Fy, q, df.y);
                j.add(Output::Fz, q, df.z);
                let mut dmz = rho.x * df.y - rho.y * df.x;
                if q == Input::Psi {
                    dmz += e_psi.x * f.y - e_psi.y * f.x;
                }
                j.add(Output::Mz, q, dmz);
                if t > 0.0 {
                    j.set(Output::Tension(i), q, f.dot(&df) / t);
                }
            }
        }
        j.check_finite()?;
        Ok(j)
    }
}

impl Linearized for LumpedMass {
    fn jacobian(&self, now: &VesselMotion) -> Result<Jacobian, ModelError> {
        LumpedMass::jacobian(self, now)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::config::SystemConfig;
    use crate::physics::kinematics::{Pose, PoseAccel, PoseRate};
    use crate::physics::statics::Loads;

    fn outputs(l: &Loads) -> Vec<f64> {
        let mut o = vec![l.fx, l.fy, l.fz, l.mz];
        o.extend(&l.tensions);
        o
    }

    /// Against central differences of [`LumpedMass::loads_at`] at several states of a run of
    /// a surge-only system and a spread system: steps 1e-6 m, 1e-6 m/s, 1e-8 rad,
    /// 1e-8 rad/s. The force is smooth while every last segment is taut (truncation
    /// `f''' d^2 / 6`, about 1e-12 relative for a segment of tens of metres); rounding is
    /// `eps |f| / d`, about 2e-10 |f| per metre with 1e-6 m (and 50 m levers for the angles,
    /// so 1e-8 rad is a 5e-7 m move). Tolerance 1e-5 of the column's largest entry.
    #[test]
    fn matches_central_differences_at_several_states() {
        for name in ["moderate", "spread8"] {
            let cfg = SystemConfig::from_file(format!(
                "{}/examples/{name}.json",
                env!("CARGO_MANIFEST_DIR")
            ))
            .unwrap();
            let mut m = LumpedMass::new(&cfg).unwrap();
            let spread = name == "spread8";
            let motion = |t: f64| {
                let (w, s, c) = (0.3, (0.3 * t).sin(), (0.3 * t).cos());
                let k = if spread { 1.0 } else { 0.0 };
                VesselMotion {
                    pose: Pose {
                        x: 4.0 * s,
                        y: k * 2.0 * s,
                        psi: k * 0.02 * s,
                    },
                    rate: PoseRate {
                        vx: 4.0 * w * c,
                        vy: k * 2.0 * w * c,
                        r: k * 0.02 * w * c,
                    },
                    accel: PoseAccel {
                        ax: -4.0 * w * w * s,
                        ay: -k * 2.0 * w * w * s,
                        r_dot: -k * 0.02 * w * w * s,
                    },
                }
            };
            m.initialize_motion(&motion(0.0)).unwrap();
            let h = 0.05;
            let mut checked = 0;
            for k in 0..200 {
                let now = motion(k as f64 * h);
                if k % 40 == 7 {
                    let j = m.jacobian(&now).unwrap();
                    let rows: Vec<Output> = [Output::Fx, Output::Fy, Output::Fz, Output::Mz]
                        .into_iter()
                        .chain((0..j.lines()).map(Output::Tension))
                        .collect();
                    let steps = [1e-6, 1e-6, 1e-8, 1e-6, 1e-6, 1e-8, 1e-3, 1e-3, 1e-3];
                    for (q, d) in Input::ALL.iter().zip(steps) {
                        let plus = outputs(&m.loads_at(&q.moved(&now, d)).unwrap());
                        let minus = outputs(&m.loads_at(&q.moved(&now, -d)).unwrap());
                        let fd: Vec<f64> = plus
                            .iter()
                            .zip(&minus)
                            .map(|(p, n)| (p - n) / (2.0 * d))
                            .collect();
                        let scale = fd.iter().fold(0.0f64, |s, v| s.max(v.abs()));
                        for (o, f) in rows.iter().zip(&fd) {
                            let a = j.get(*o, *q);
                            assert!(
                                (a - f).abs() <= 1e-5 * scale,
                                "{name} step {k} d{o:?}/d{q:?}: analytic {a}, differences {f}"
                            );
                        }
                        if Input::ACCEL.contains(q) {
                            assert!(fd.iter().all(|v| *v == 0.0), "no acceleration dependence");
                        }
                    }
                    checked += 1;
                }
                m.advance_from(&now, h).unwrap();
            }
            assert_eq!(checked, 5);
        }
    }
}
