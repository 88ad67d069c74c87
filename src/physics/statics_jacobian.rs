//! The quasi-static model's [`Jacobian`]: the partials of the loads of
//! [`StaticSystem::loads`] with respect to the pose (the model is memoryless and has no rate
//! or acceleration dependence: those six columns are 0).
//!
//! Per line, with the fairlead's horizontal offset from the anchor `d` (span `X = |d|`,
//! direction `u = d / X`), its offset from the reference point `rho` and the pose columns
//! `J = d p / d (x, y, psi) = [[1, 0, -rho_y], [0, 1, rho_x]]` (the height is fixed in the
//! horizontal plane): `dX/dq = u^T J_q`. The catenary gives `k_H = dH/dX` and `k_V = dV/dX` at
//! fixed height [N/m] ([`super::LineShape`]). Then
//! * `Fx`, `Fy`, `Mz`: `-K` of [`StaticSystem::stiffness_matrix`] (written once there);
//! * `Fz = -sum V`: `dFz/dq = -sum k_V dX/dq` [N/m, N/rad];
//! * `T = |(H, V)|`: `dT/dq = (H k_H + V k_V) / T dX/dq`.

use super::StaticSystem;
use crate::model::jacobian::{Input, Jacobian, Linearized, Output};
use crate::model::ModelError;
use crate::physics::kinematics::VesselMotion;

impl StaticSystem {
    /// The Jacobian at the pose of `now` (module docs); the rate and acceleration columns
    /// are 0.
    pub fn jacobian(&self, now: &VesselMotion) -> Result<Jacobian, ModelError> {
        if !now.pose.is_finite() {
            return Err(ModelError::InvalidInput(format!(
                "non-finite pose ({})",
                now.pose
            )));
        }
        let out_of_range = |e| ModelError::OutOfRange(format!("pose ({}): {e}", now.pose));
        let k = self.stiffness_matrix(now.pose).map_err(out_of_range)?;
        let mut j = Jacobian::zeros(self.line_count());
        for (row, o) in [(0, Output::Fx), (1, Output::Fy), (2, Output::Mz)] {
            for (c, q) in Input::POSE.iter().enumerate() {
                j.set(o, *q, -k[row][c]);
            }
        }
        let map = VesselMotion::at_rest(now.pose).rigid_map(self.origin);
        for i in 0..self.line_count() {
            let (s, rho) = self.line_state_at(i, &map).map_err(out_of_range)?;
            let [ux, uy] = s.direction;
            let dspan = [ux, uy, -ux * rho.y + uy * rho.x];
            let (h, v) = (s.catenary.h(), s.catenary.v());
            let (kh, kv) = (
                s.catenary.horizontal_stiffness(),
                s.catenary.vertical_stiffness(),
            );
            let t = s.catenary.fairlead_tension();
            let dt = if t > 0.0 { (h * kh + v * kv) / t } else { 0.0 };
            for (c, q) in Input::POSE.iter().enumerate() {
                j.add(Output::Fz, *q, -kv * dspan[c]);
                j.set(Output::Tension(i), *q, dt * dspan[c]);
            }
        }
        j.check_finite()?;
        Ok(j)
    }
}

impl Linearized for StaticSystem {
    fn jacobian(&self, now: &VesselMotion) -> Result<Jacobian, ModelError> {
        StaticSystem::jacobian(self, now)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::config::SystemConfig;
    use crate::physics::kinematics::Pose;
    use crate::physics::statics::Loads;

    fn outputs(l: &Loads) -> Vec<f64> {
        let mut o = vec![l.fx, l.fy, l.fz, l.mz];
        o.extend(&l.tensions);
        o
    }

    /// Against central differences of [`StaticSystem::loads`] with steps 1e-4 m and 1e-6 rad:
    /// the truncation error is `f''' d^2 / 6`, about 1e-8 of an entry for these smooth
    /// catenaries (a curvature length of tens of metres, radians of order 1e-2 at the
    /// fairleads' 50 m lever), and the rounding error `eps |F| / d` about 1e-12 |F| / 1e-4 =
    /// 1e-8 |F| per metre; relative tolerance 1e-5 of the column's largest entry.
    #[test]
    fn matches_central_differences_of_the_loads() {
        for name in ["slack", "moderate", "taut", "spread8", "turret3"] {
            let path = format!("{}/examples/{name}.json", env!("CARGO_MANIFEST_DIR"));
            let cfg = SystemConfig::from_file(&path).unwrap();
            let s = StaticSystem::new(&cfg);
            for pose in [
                Pose::default(),
                Pose {
                    x: 7.5,
                    y: 0.0,
                    psi: 0.0,
                },
                Pose {
                    x: -4.0,
                    y: 3.0,
                    psi: 0.02,
                },
            ] {
                let now = VesselMotion::at_rest(pose);
                let j = s.jacobian(&now).unwrap();
                for (q, d) in Input::POSE.iter().zip([1e-4, 1e-4, 1e-6]) {
                    let plus = outputs(&s.loads(q.moved(&now, d).pose).unwrap());
                    let minus = outputs(&s.loads(q.moved(&now, -d).pose).unwrap());
                    let fd: Vec<f64> = plus
                        .iter()
                        .zip(&minus)
                        .map(|(p, m)| (p - m) / (2.0 * d))
                        .collect();
                    let rows: Vec<Output> = [Output::Fx, Output::Fy, Output::Fz, Output::Mz]
                        .into_iter()
                        .chain((0..s.line_count()).map(Output::Tension))
                        .collect();
                    let scale = fd.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    for (o, f) in rows.iter().zip(&fd) {
                        let a = j.get(*o, *q);
                        assert!(
                            (a - f).abs() <= 1e-5 * scale,
                            "{name} {pose:?} d{o:?}/d{q:?}: analytic {a}, differences {f}"
                        );
                    }
                }
                for q in Input::RATE.iter().chain(&Input::ACCEL) {
                    assert_eq!(j.get(Output::Fx, *q), 0.0);
                }
                // The surge entry is the surge stiffness.
                let k = s.stiffness(pose.x).unwrap();
                if pose.y == 0.0 && pose.psi == 0.0 {
                    let a = j.get(Output::Fx, Input::X);
                    assert!((a + k).abs() <= 1e-12 * k, "{a} vs -{k}");
                }
            }
        }
    }
}
