//! The composed model's [`Jacobian`]: every line's model Jacobian through the rigid-body
//! kinematics, the filter states held (the derivative of the outputs now, as for the memory
//! model: across a step the states respond too, which this does not describe).
//!
//! For line `i` ([`super`]'s notation), column `q` of [`Input::ALL`]: the frame's partials
//! `dx, du, da_u, dw, da_w, turn` ([`LineFrame::partials`]), the line model's
//! ([`LineModel::force_partials`])
//! `dR = R_x dx + R_u du + R_a da_u`, `dT = T_x dx + T_w dw + T_a da_w`,
//! `dV = V_x dx + V_u du + V_a da_u`; the
//! force `f = -R e - T n - V e_z` turns with the line (`de = n turn`, `dn = -e turn`), so
//! `df = -(dR - T turn) e - (dT + R turn) n - dV e_z` [N per column unit]. Then
//! `dFx, dFy, dFz = sum df`, `dMz = sum (rho_x df_y - rho_y df_x)` plus, for `q = psi`,
//! `-(rho_x f_x + rho_y f_y)` (`d rho / d psi = (-rho_y, rho_x)`), and the tension estimate
//! `|f| = sqrt(R^2 + T^2 + V^2)`: `d|f| = (R dR + T dT + V dV) / |f|` (0 where `|f| = 0`).
//!
//! [`LineFrame::partials`]: crate::identification::spread::frame::LineFrame::partials
//! [`LineModel::force_partials`]: crate::identification::spread::line_model::LineModel::force_partials

use super::{check_motion, SpreadEquivalent};
use crate::model::jacobian::{Input, Jacobian, Linearized, Output};
use crate::model::ModelError;
use crate::physics::kinematics::VesselMotion;

impl SpreadEquivalent {
    /// The Jacobian at `now` with the current filter states (module docs).
    pub fn jacobian(&self, now: &VesselMotion) -> Result<Jacobian, ModelError> {
        check_motion(now)?;
        let map = now.rigid_map(self.origin);
        let mut j = Jacobian::zeros(self.lines.len());
        for (i, l) in self.lines.iter().enumerate() {
            let (frame, m) = self.frame(&map, i)?;
            let z = &self.z[l.first..l.first + m.states()];
            let (r, t, v) = m.forces(&frame, z).map_err(ModelError::OutOfRange)?;
            let (dr, dt, dv) = m
                .force_partials(&frame, z)
                .map_err(ModelError::OutOfRange)?;
            let k = map.point(l.body);
            let rho = map.rotate(l.body);
            let p = frame.partials(l.anchor, &k, rho, now);
            let f = frame.force(r, t, v);
            let tension = f.norm();
            for q in Input::ALL {
                let c = q.index();
                let d_r = dr[0] * p.x[c] + dr[1] * p.u[c] + dr[2] * p.au[c];
                let d_t = dt[0] * p.x[c] + dt[1] * p.w[c] + dt[2] * p.aw[c];
                let d_v = dv[0] * p.x[c] + dv[1] * p.u[c] + dv[2] * p.au[c];
                let df = frame.force(d_r - t * p.turn[c], d_t + r * p.turn[c], d_v);
                j.add(Output::Fx, q, df.x);
                j.add(Output::Fy, q, df.y);
                j.add(Output::Fz, q, df.z);
                let mut dmz = rho.x * df.y - rho.y * df.x;
                if q == Input::Psi {
                    dmz -= rho.x * f.x + rho.y * f.y;
                }
                j.add(Output::Mz, q, dmz);
                if tension > 0.0 {
                    j.set(
                        Output::Tension(i),
                        q,
                        (r * d_r + t * d_t + v * d_v) / tension,
                    );
                }
            }
        }
        j.check_finite()?;
        Ok(j)
    }
}

impl Linearized for SpreadEquivalent {
    fn jacobian(&self, now: &VesselMotion) -> Result<Jacobian, ModelError> {
        SpreadEquivalent::jacobian(self, now)
    }
}
