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

use crate::model::jacobian::Input;
use crate::physics::kinematics::{HorizontalLanes, PointKinematics, VesselMotion};
use crate::physics::vector::Vec3;

/// The partials of a [`LineFrame`]'s kinematics with respect to the nine motion columns
/// ([`Input::ALL`] order), the line's anchor fixed (module docs of
/// [`LineFrame::partials`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FramePartials {
    /// `dx/dq` [m per column unit].
    pub x: [f64; 9],
    /// `du/dq`.
    pub u: [f64; 9],
    /// `da_u/dq`.
    pub au: [f64; 9],
    /// `dw/dq`.
    pub w: [f64; 9],
    /// `da_w/dq`.
    pub aw: [f64; 9],
    /// The turn of the line's direction `(n . dp/dq) / X` [rad per column unit]:
    /// `de/dq = n turn`, `dn/dq = -e turn`.
    pub turn: [f64; 9],
}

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
    /// A frame at rest at the mean span (`e = x`, every kinematic quantity 0): a placeholder.
    pub const AT_REST: LineFrame = LineFrame {
        e: [1.0, 0.0],
        x: 0.0,
        u: 0.0,
        au: 0.0,
        w: 0.0,
        aw: 0.0,
    };

    /// The frame of a line anchored at `anchor` with mean-pose span `span0` [m] whose
    /// fairlead has the kinematics `k`. `None` when the fairlead is above the anchor.
    #[inline]
    pub fn new(anchor: [f64; 3], span0: f64, k: &PointKinematics) -> Option<LineFrame> {
        let (f, span) = LineFrame::unchecked(anchor, span0, k);
        (span > 0.0).then_some(f)
    }

    /// [`LineFrame::new`] without its check, and the horizontal span `X` [m]: with the
    /// fairlead above the anchor (`X` zero or NaN, not positive) the frame is NaN or
    /// infinite. Branch-free, for a loop over several lines that checks the spans after it.
    #[inline(always)]
    pub fn unchecked(anchor: [f64; 3], span0: f64, k: &PointKinematics) -> (LineFrame, f64) {
        let (p, v, a) = (k.position, k.velocity, k.acceleration);
        let k = HorizontalLanes {
            position: [[p.x], [p.y]],
            velocity: [[v.x], [v.y]],
            acceleration: [[a.x], [a.y]],
        };
        let mut f = FrameLanes::ZERO;
        let [span] = f.set_unchecked(&[[anchor[0]], [anchor[1]]], &[span0], &k);
        (f.lane(0), span)
    }

    /// The partials of this frame (of the fairlead kinematics `k`, offset `rho` [m] from the
    /// vessel's reference point, under the vessel motion `m`; anchor at `anchor`).
    ///
    /// The fairlead's horizontal position, velocity and acceleration move with the columns
    /// ([`crate::physics::kinematics::RigidMap::point`], `e_psi = (-rho_y, rho_x)` the
    /// derivative of `rho` with respect to `psi`): `dp/dx = e_x`, `dp/dy = e_y`,
    /// `dp/dpsi = e_psi`; `dv_p/dvx = e_x`, `dv_p/dvy = e_y`, `dv_p/dr = e_psi`,
    /// `dv_p/dpsi = -r rho`; `da_p/dax = e_x`, `da_p/day = e_y`, `da_p/dr_dot = e_psi`,
    /// `da_p/dr = -2 r rho`, `da_p/dpsi = -r_dot rho - r^2 e_psi`. With `turn = n . dp / X`
    /// (`de = n turn`, `dn = -e turn`): `dx = e . dp`, `du = e . dv_p + w turn`,
    /// `da_u = e . da_p + a_w turn`, `dw = n . dv_p - u turn`, `da_w = n . da_p - a_u turn`.
    pub fn partials(
        &self,
        anchor: [f64; 3],
        k: &PointKinematics,
        rho: Vec3,
        m: &VesselMotion,
    ) -> FramePartials {
        let e = self.e;
        let n = [-e[1], e[0]];
        let (dx, dy) = (k.position.x - anchor[0], k.position.y - anchor[1]);
        let span = (dx * dx + dy * dy).sqrt();
        let (r, r_dot) = (m.rate.r, m.accel.r_dot);
        let e_psi = [-rho.y, rho.x];
        let zero = [0.0; 2];
        let mut out = FramePartials {
            x: [0.0; 9],
            u: [0.0; 9],
            au: [0.0; 9],
            w: [0.0; 9],
            aw: [0.0; 9],
            turn: [0.0; 9],
        };
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        for q in Input::ALL {
            let (dp, dv, da) = match q {
                Input::X => ([1.0, 0.0], zero, zero),
                Input::Y => ([0.0, 1.0], zero, zero),
                Input::Psi => (
                    e_psi,
                    [-r * rho.x, -r * rho.y],
                    [
                        -r_dot * rho.x - r * r * e_psi[0],
                        -r_dot * rho.y - r * r * e_psi[1],
                    ],
                ),
                Input::Vx => (zero, [1.0, 0.0], zero),
                Input::Vy => (zero, [0.0, 1.0], zero),
                Input::R => (zero, e_psi, [-2.0 * r * rho.x, -2.0 * r * rho.y]),
                Input::Ax => (zero, zero, [1.0, 0.0]),
                Input::Ay => (zero, zero, [0.0, 1.0]),
                Input::RDot => (zero, zero, e_psi),
            };
            let c = q.index();
            let turn = dot(n, dp) / span;
            out.turn[c] = turn;
            out.x[c] = dot(e, dp);
            out.u[c] = dot(e, dv) + self.w * turn;
            out.au[c] = dot(e, da) + self.aw * turn;
            out.w[c] = dot(n, dv) - self.u * turn;
            out.aw[c] = dot(n, da) - self.au * turn;
        }
        out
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
        let [[x], [y], [z]] = FrameLanes::of(|_| *self).forces(&[[r], [t], [v]]);
        Vec3::new(x, y, z)
    }
}

/// The frames of `N` lines by lanes: lane `l` of each array is line `l`'s [`LineFrame`]
/// quantity (`e[0][l]`, `e[1][l]` its `e`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameLanes<const N: usize> {
    /// `e` [-] by component.
    pub e: [[f64; N]; 2],
    /// `x` [m].
    pub x: [f64; N],
    /// `u` [m/s].
    pub u: [f64; N],
    /// `a_u` [m/s2].
    pub au: [f64; N],
    /// `w` [m/s].
    pub w: [f64; N],
    /// `a_w` [m/s2].
    pub aw: [f64; N],
}

impl<const N: usize> FrameLanes<N> {
    /// Every number 0 (not a frame: room to be written).
    pub const ZERO: FrameLanes<N> = FrameLanes {
        e: [[0.0; N]; 2],
        x: [0.0; N],
        u: [0.0; N],
        au: [0.0; N],
        w: [0.0; N],
        aw: [0.0; N],
    };

    /// Lane `l`'s frame.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> LineFrame {
        LineFrame {
            e: [self.e[0][l], self.e[1][l]],
            x: self.x[l],
            u: self.u[l],
            au: self.au[l],
            w: self.w[l],
            aw: self.aw[l],
        }
    }

    /// [`LineFrame::force`] of every lane, `f = -R e - T n - V e_z` [N] by component: lane
    /// `l` from `rtv[0][l]`, `rtv[1][l]`, `rtv[2][l]` = `R`, `T`, `V` [N].
    #[inline(always)]
    pub fn forces(&self, rtv: &[[f64; N]; 3]) -> [[f64; N]; 3] {
        let ([r, t, v], e) = (rtv, &self.e);
        [
            std::array::from_fn(|l| -r[l] * e[0][l] + t[l] * e[1][l]),
            std::array::from_fn(|l| -r[l] * e[1][l] - t[l] * e[0][l]),
            std::array::from_fn(|l| -v[l]),
        ]
    }

    /// The lanes of the frames `frame(0)`, .., `frame(N - 1)`.
    #[inline(always)]
    pub fn of(frame: impl Fn(usize) -> LineFrame) -> FrameLanes<N> {
        let f: [LineFrame; N] = std::array::from_fn(frame);
        FrameLanes {
            e: [
                std::array::from_fn(|l| f[l].e[0]),
                std::array::from_fn(|l| f[l].e[1]),
            ],
            x: std::array::from_fn(|l| f[l].x),
            u: std::array::from_fn(|l| f[l].u),
            au: std::array::from_fn(|l| f[l].au),
            w: std::array::from_fn(|l| f[l].w),
            aw: std::array::from_fn(|l| f[l].aw),
        }
    }

    /// [`LineFrame::unchecked`] of `N` lines at once into `self`: anchors `anchor[0][l]`,
    /// `anchor[1][l]` [m], mean-pose spans `span0[l]` [m], fairlead kinematics `k` (lane `l`
    /// of each); returns the spans `X` [m]. The one formula of a line frame (module docs),
    /// lane by lane; written in place (a returned frame of 8 lanes is copied).
    #[inline(always)]
    pub fn set_unchecked(
        &mut self,
        anchor: &[[f64; N]; 2],
        span0: &[f64; N],
        k: &HorizontalLanes<N>,
    ) -> [f64; N] {
        let (p, v, a) = (&k.position, &k.velocity, &k.acceleration);
        let dx: [f64; N] = std::array::from_fn(|l| p[0][l] - anchor[0][l]);
        let dy: [f64; N] = std::array::from_fn(|l| p[1][l] - anchor[1][l]);
        // sqrt of the sum of squares, not `hypot` (a libm call, 10 % of an FMU cycle; the
        // spans are O(1e3) m, far from overflow or underflow; they differ by at most an ulp).
        let span: [f64; N] = std::array::from_fn(|l| (dx[l] * dx[l] + dy[l] * dy[l]).sqrt());
        for l in 0..N {
            let e = [dx[l] / span[l], dy[l] / span[l]];
            let (v, a) = ([v[0][l], v[1][l]], [a[0][l], a[1][l]]);
            self.e[0][l] = e[0];
            self.e[1][l] = e[1];
            self.x[l] = span[l] - span0[l];
            self.u[l] = v[0] * e[0] + v[1] * e[1];
            self.au[l] = a[0] * e[0] + a[1] * e[1];
            self.w[l] = -v[0] * e[1] + v[1] * e[0];
            self.aw[l] = -a[0] * e[1] + a[1] * e[0];
        }
        span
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
