//! A line's own frame at an instant: the horizontal unit vector `e` from the anchor towards
//! the fairlead and its normal `n = e_z x e = (-e_y, e_x)`.
//!
//! With the fairlead at `p` [m], moving with `v_p` [m/s] and accelerating with `a_p` [m/s2]
//! (earth frame, [`crate::physics::kinematics::RigidMap::point`]) and the anchor at `q`:
//! `d = (p_x - q_x, p_y - q_y)`, `X = |d|`, `e = d / X`, and the line-frame kinematics
//! * in-line offset `x = X - X0` [m] (`X0` the model's mean-pose span), in-line velocity
//!   `u = v_p . e` [m/s] and acceleration `a_u = a_p . e` [m/s2];
//! * transverse velocity `w = v_p . n` [m/s] and acceleration `a_w = a_p . n` [m/s2].
//!
//! (`a_u`, `a_w` are the projections of the acceleration, not the derivatives of `u`, `w`,
//! which add the rotation of `e`, `w^2 / X` and `-u w / X`: of the order 1e-4 m/s2 for a 1 m/s
//! velocity on a 1 km line.) A force `f` [N] of the line on the fairlead splits into the
//! in-line restoring force `R = -f . e` (positive towards the anchor), the transverse
//! restoring force `T = -f . n` and the vertical force `V = -f_z` (positive downwards); the
//! inverse is `f = -R e - T n - V e_z`.

use crate::physics::kinematics::PointKinematics;
use crate::physics::vector::Vec3;

/// Line-frame kinematics (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineFrame {
    /// `e` [-].
    pub e: [f64; 2],
    /// In-line offset `x = X - X0` [m].
    pub x: f64,
    /// In-line velocity `u` [m/s].
    pub u: f64,
    /// In-line acceleration `a_u` [m/s2].
    pub au: f64,
    /// Transverse velocity `w` [m/s].
    pub w: f64,
    /// Transverse acceleration `a_w` [m/s2].
    pub aw: f64,
}

impl LineFrame {
    /// The frame of a line anchored at `anchor` with mean-pose span `span0` [m] whose
    /// fairlead has the kinematics `k`. `None` when the fairlead is above the anchor.
    #[inline]
    pub fn new(anchor: [f64; 3], span0: f64, k: &PointKinematics) -> Option<LineFrame> {
        let (dx, dy) = (k.position.x - anchor[0], k.position.y - anchor[1]);
        let span = dx.hypot(dy);
        if span.is_nan() || span <= 0.0 {
            return None;
        }
        let e = [dx / span, dy / span];
        let (v, a) = (k.velocity, k.acceleration);
        Some(LineFrame {
            e,
            x: span - span0,
            u: v.x * e[0] + v.y * e[1],
            au: a.x * e[0] + a.y * e[1],
            w: -v.x * e[1] + v.y * e[0],
            aw: -a.x * e[1] + a.y * e[0],
        })
    }

    /// `(R, T, V)` of the force `f` (module docs).
    #[inline]
    pub fn split(&self, f: Vec3) -> (f64, f64, f64) {
        let e = self.e;
        (
            -(f.x * e[0] + f.y * e[1]),
            -(-f.x * e[1] + f.y * e[0]),
            -f.z,
        )
    }

    /// `f = -R e - T n - V e_z` [N].
    #[inline]
    pub fn force(&self, r: f64, t: f64, v: f64) -> Vec3 {
        let e = self.e;
        Vec3::new(-r * e[0] + t * e[1], -r * e[1] - t * e[0], -v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_inverts_force() {
        let k = PointKinematics {
            position: Vec3::new(30.0, -40.0, 0.0),
            velocity: Vec3::new(0.3, 0.7, 0.0),
            acceleration: Vec3::new(-0.1, 0.2, 0.0),
        };
        let f = LineFrame::new([0.0, 0.0, -100.0], 49.0, &k).unwrap();
        assert!((f.x - 1.0).abs() < 1e-12);
        assert!((f.u - (0.3 * 0.6 - 0.7 * 0.8)).abs() < 1e-15);
        assert!((f.w - (0.3 * 0.8 + 0.7 * 0.6)).abs() < 1e-15);
        let force = Vec3::new(1.5e5, -2.0e5, -3.0e5);
        let (r, t, v) = f.split(force);
        let back = f.force(r, t, v);
        assert!((back - force).norm() < 1e-9);
        // A force towards the anchor is a positive R.
        let (r, t, _) = f.split(Vec3::new(-0.6, 0.8, 0.0));
        assert!((r - 1.0).abs() < 1e-15 && t.abs() < 1e-15);
    }
}
