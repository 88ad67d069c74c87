//! Vessel kinematics in the horizontal plane and the rigid-body map of a fairlead.
//!
//! Frames (docs/method.md, "Spread moorings in three degrees of freedom"):
//! * the earth frame of [`crate::io::config`] (`z` up, `z = 0` at the still-water surface);
//! * the vessel's body frame: origin at the vessel's reference point, axes rotated by the yaw
//!   `psi` about `+z`; at the mean pose (`x = y = psi = 0`) its axes are the earth axes.
//!
//! The pose [`Pose`] is the reference point's horizontal offset `x`, `y` [m] from its mean
//! position and the yaw `psi` [rad], positive counter-clockwise seen from above. Its rates
//! ([`PoseRate`]: `vx`, `vy` [m/s], `r` [rad/s]) and accelerations ([`PoseAccel`]: `ax`,
//! `ay` [m/s2], `r_dot` [rad/s2]) are earth-frame time derivatives of `x`, `y`, `psi`.
//!
//! A point fixed to the vessel at body-frame position `p_b` ([`BodyPoint`], relative to the
//! reference point) with `rho = Rz(psi) p_b` (its offset from the reference point, in earth
//! axes) is at, moves with and accelerates with ([`RigidMap`])
//! * `p = o + (x, y, 0) + rho` (`o` the reference point's mean position, earth frame);
//! * `v_p = (vx, vy, 0) + r e_z x rho = (vx - r rho_y, vy + r rho_x, 0)`;
//! * `a_p = (ax, ay, 0) + r_dot e_z x rho - r^2 (rho_x, rho_y, 0)` (tangential and centripetal).
//!
//! With `Rz(psi) = [[c, -s, 0], [s, c, 0], [0, 0, 1]]`, `c = cos psi`, `s = sin psi`. At
//! `y = psi = 0` (`c = 1`, `s = 0` exactly) and `o = 0` the position is `p_b + (x, 0, 0)` to
//! the last bit (`1 p = p`, `0 q = 0`, `p - 0 = p`, `0 + p = p`), so a surge-only motion
//! reproduces the surge model's fairlead `fairlead + x` exactly.

use crate::physics::vector::Vec3;

/// The vessel pose: reference-point offset `x`, `y` [m] and yaw `psi` [rad] (about `+z`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    /// Offset along earth x [m].
    pub x: f64,
    /// Offset along earth y [m].
    pub y: f64,
    /// Yaw [rad], counter-clockwise seen from above.
    pub psi: f64,
}

/// Earth-frame time derivatives of a [`Pose`]: `vx`, `vy` [m/s] and `r` [rad/s].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PoseRate {
    /// `dx/dt` [m/s].
    pub vx: f64,
    /// `dy/dt` [m/s].
    pub vy: f64,
    /// `dpsi/dt` [rad/s].
    pub r: f64,
}

/// Second time derivatives of a [`Pose`]: `ax`, `ay` [m/s2] and `r_dot` [rad/s2].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PoseAccel {
    /// `d2x/dt2` [m/s2].
    pub ax: f64,
    /// `d2y/dt2` [m/s2].
    pub ay: f64,
    /// `d2psi/dt2` [rad/s2].
    pub r_dot: f64,
}

/// The vessel's horizontal motion at one instant: pose, rates and accelerations.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VesselMotion {
    /// Pose.
    pub pose: Pose,
    /// Earth-frame rates.
    pub rate: PoseRate,
    /// Earth-frame accelerations.
    pub accel: PoseAccel,
}

/// A point fixed to the vessel, in the body frame relative to the reference point [m].
/// (A distinct type from earth-frame [`Vec3`]s: it becomes one only through [`RigidMap`].)
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyPoint(pub Vec3);

impl std::fmt::Display for Pose {
    /// `x = 1 m, y = 0 m, psi = 0.1 rad` (numbers as [`crate::io::number::Num`]).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::io::number::Num;
        write!(
            f,
            "x = {} m, y = {} m, psi = {} rad",
            Num(self.x),
            Num(self.y),
            Num(self.psi)
        )
    }
}

impl std::fmt::Display for VesselMotion {
    /// The pose, then `vx = .. m/s, vy = .. m/s, r = .. rad/s, ax = .. m/s2, ay = .. m/s2,
    /// r_dot = .. rad/s2`, for messages.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::io::number::Num;
        let (v, a) = (&self.rate, &self.accel);
        write!(
            f,
            "{}, vx = {} m/s, vy = {} m/s, r = {} rad/s, ax = {} m/s2, ay = {} m/s2, r_dot = {} \
             rad/s2",
            self.pose,
            Num(v.vx),
            Num(v.vy),
            Num(v.r),
            Num(a.ax),
            Num(a.ay),
            Num(a.r_dot)
        )
    }
}

impl Pose {
    /// True when all three components are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.psi.is_finite()
    }
}

impl VesselMotion {
    /// A surge-only motion: offset `x` [m], velocity `v` [m/s], acceleration `a` [m/s2].
    #[inline]
    pub fn surge(x: f64, v: f64, a: f64) -> VesselMotion {
        VesselMotion {
            pose: Pose {
                x,
                ..Pose::default()
            },
            rate: PoseRate {
                vx: v,
                ..PoseRate::default()
            },
            accel: PoseAccel {
                ax: a,
                ..PoseAccel::default()
            },
        }
    }

    /// At rest at `pose`.
    pub fn at_rest(pose: Pose) -> VesselMotion {
        VesselMotion {
            pose,
            ..VesselMotion::default()
        }
    }

    /// Motion `s` seconds later, extrapolated at constant acceleration, each degree of
    /// freedom as [`crate::model::Surge::extrapolate`]: `q + s (q' + s q''/2)`, `q' + s q''`.
    #[inline]
    pub fn extrapolate(&self, s: f64) -> VesselMotion {
        let (p, r, a) = (&self.pose, &self.rate, &self.accel);
        VesselMotion {
            pose: Pose {
                x: p.x + s * (r.vx + 0.5 * s * a.ax),
                y: p.y + s * (r.vy + 0.5 * s * a.ay),
                psi: p.psi + s * (r.r + 0.5 * s * a.r_dot),
            },
            rate: PoseRate {
                vx: r.vx + s * a.ax,
                vy: r.vy + s * a.ay,
                r: r.r + s * a.r_dot,
            },
            accel: *a,
        }
    }

    /// True when all nine components are finite.
    pub fn is_finite(&self) -> bool {
        let (r, a) = (&self.rate, &self.accel);
        self.pose.is_finite()
            && [r.vx, r.vy, r.r, a.ax, a.ay, a.r_dot]
                .iter()
                .all(|q| q.is_finite())
    }

    /// The rigid-body map of this motion for a vessel whose reference point's mean position
    /// is `origin` [m] (earth frame).
    #[inline]
    pub fn rigid_map(&self, origin: Vec3) -> RigidMap {
        // sin_cos(0) is (0, 1) exactly; skipping it keeps a surge-only step free of trig.
        let (s, c) = if self.pose.psi == 0.0 {
            (0.0, 1.0)
        } else {
            self.pose.psi.sin_cos()
        };
        RigidMap {
            motion: *self,
            origin,
            c,
            s,
        }
    }
}

/// Kinematics of one vessel-fixed point in the earth frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointKinematics {
    /// Position [m].
    pub position: Vec3,
    /// Velocity [m/s].
    pub velocity: Vec3,
    /// Acceleration [m/s2].
    pub acceleration: Vec3,
}

/// A [`VesselMotion`] with its rotation evaluated once (`cos psi`, `sin psi`), mapping
/// body-frame points to earth-frame kinematics (formulas in the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidMap {
    motion: VesselMotion,
    origin: Vec3,
    c: f64,
    s: f64,
}

impl RigidMap {
    /// `rho = Rz(psi) p_b` [m]: the point's offset from the reference point, earth axes.
    #[inline(always)]
    pub fn rotate(&self, p: BodyPoint) -> Vec3 {
        let p = p.0;
        let [[x], [y]] = self.rotate_lanes(&[[p.x], [p.y]]);
        Vec3::new(x, y, p.z)
    }

    /// [`RigidMap::rotate`] of `N` points at once, by lanes: `p[0][l]`, `p[1][l]` the `x`,
    /// `y` of point `l` (the `z` of a point does not turn). The same operations lane by lane.
    #[inline(always)]
    pub fn rotate_lanes<const N: usize>(&self, p: &[[f64; N]; 2]) -> [[f64; N]; 2] {
        let (c, s) = (self.c, self.s);
        [
            std::array::from_fn(|l| c * p[0][l] - s * p[1][l]),
            std::array::from_fn(|l| s * p[0][l] + c * p[1][l]),
        ]
    }

    /// The reference point's current position [m] (earth frame).
    #[inline]
    pub fn reference(&self) -> Vec3 {
        let q = &self.motion.pose;
        Vec3::new(self.origin.x + q.x, self.origin.y + q.y, self.origin.z)
    }

    /// Earth-frame position [m] of the body point `p`: `o + (x, y, 0) + Rz p_b`.
    #[inline(always)]
    pub fn position(&self, p: BodyPoint) -> Vec3 {
        let rho = self.rotate(p);
        let q = &self.motion.pose;
        Vec3::new(
            self.origin.x + q.x + rho.x,
            self.origin.y + q.y + rho.y,
            self.origin.z + rho.z,
        )
    }

    /// Earth-frame velocity [m/s] of the body point `p`: `(vx, vy, 0) + r e_z x rho`.
    #[inline(always)]
    pub fn velocity(&self, p: BodyPoint) -> Vec3 {
        let rho = self.rotate(p);
        let v = &self.motion.rate;
        Vec3::new(v.vx - v.r * rho.y, v.vy + v.r * rho.x, 0.0)
    }

    /// Position and velocity of `p` (one rotation).
    #[inline(always)]
    pub fn position_velocity(&self, p: BodyPoint) -> (Vec3, Vec3) {
        let rho = self.rotate(p);
        let (q, v) = (&self.motion.pose, &self.motion.rate);
        (
            Vec3::new(
                self.origin.x + q.x + rho.x,
                self.origin.y + q.y + rho.y,
                self.origin.z + rho.z,
            ),
            Vec3::new(v.vx - v.r * rho.y, v.vy + v.r * rho.x, 0.0),
        )
    }

    /// Position, velocity and acceleration of `p`; the acceleration is
    /// `(ax, ay, 0) + r_dot e_z x rho - r^2 (rho_x, rho_y, 0)`.
    #[inline]
    pub fn point(&self, p: BodyPoint) -> PointKinematics {
        self.point_at(self.rotate(p))
    }

    /// [`RigidMap::point`] of the point whose offset is `rho = self.rotate(p)` [m] (one
    /// rotation for a caller that also needs `rho`; bit-identical).
    #[inline(always)]
    pub fn point_at(&self, rho: Vec3) -> PointKinematics {
        let h = self.horizontal_lanes(&[[rho.x], [rho.y]]);
        PointKinematics {
            position: Vec3::new(h.position[0][0], h.position[1][0], self.origin.z + rho.z),
            velocity: Vec3::new(h.velocity[0][0], h.velocity[1][0], 0.0),
            acceleration: Vec3::new(h.acceleration[0][0], h.acceleration[1][0], 0.0),
        }
    }

    /// The horizontal parts of [`RigidMap::point_at`] of `N` points at once, by lanes (the
    /// offsets `rho[0][l]`, `rho[1][l]` of point `l` from [`RigidMap::rotate_lanes`]). The
    /// same operations lane by lane, so the same bits.
    #[inline(always)]
    pub fn horizontal_lanes<const N: usize>(&self, rho: &[[f64; N]; 2]) -> HorizontalLanes<N> {
        let (q, v, a) = (&self.motion.pose, &self.motion.rate, &self.motion.accel);
        let (o, r) = (self.origin, v.r);
        let [rx, ry] = rho;
        HorizontalLanes {
            position: [
                std::array::from_fn(|l| o.x + q.x + rx[l]),
                std::array::from_fn(|l| o.y + q.y + ry[l]),
            ],
            velocity: [
                std::array::from_fn(|l| v.vx - r * ry[l]),
                std::array::from_fn(|l| v.vy + r * rx[l]),
            ],
            acceleration: [
                std::array::from_fn(|l| a.ax - a.r_dot * ry[l] - r * r * rx[l]),
                std::array::from_fn(|l| a.ay + a.r_dot * rx[l] - r * r * ry[l]),
            ],
        }
    }
}

/// The horizontal kinematics of `N` vessel-fixed points by lanes ([`RigidMap::horizontal_lanes`]):
/// `[x, y]` of each quantity, lane `l` the `l`-th point. Position [m], velocity [m/s],
/// acceleration [m/s2], earth frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HorizontalLanes<const N: usize> {
    pub position: [[f64; N]; 2],
    pub velocity: [[f64; N]; 2],
    pub acceleration: [[f64; N]; 2],
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Messages show a motion with units and readable numbers, not a Rust `Debug` struct.
    #[test]
    fn a_motion_reads_as_its_named_values() {
        let mut m = VesselMotion::surge(1.5, f64::INFINITY, f64::NAN);
        m.pose.psi = 1e-300;
        assert_eq!(
            m.to_string(),
            "x = 1.5 m, y = 0 m, psi = 1e-300 rad, vx = inf m/s, vy = 0 m/s, r = 0 rad/s, \
             ax = NaN m/s2, ay = 0 m/s2, r_dot = 0 rad/s2"
        );
    }

    #[test]
    fn surge_only_is_bit_identical_to_a_translation() {
        let p = BodyPoint(Vec3::new(-537.25, 12.5e-3, -0.0));
        for x in [0.0, 1e-300, -3.7, 12_345.678_9] {
            let m = VesselMotion::surge(x, 0.3, -1.1).rigid_map(Vec3::zeros());
            let pos = m.position(p);
            assert_eq!(pos.x.to_bits(), (p.0.x + x).to_bits());
            assert_eq!(pos.y.to_bits(), p.0.y.to_bits());
            assert_eq!(pos.z, p.0.z);
            let v = m.velocity(p);
            assert_eq!((v.x, v.y, v.z), (0.3, 0.0, 0.0));
        }
    }

    /// Velocity and acceleration are the time derivatives of the position along an
    /// extrapolated (constant-acceleration) path: central differences.
    #[test]
    fn velocity_and_acceleration_are_derivatives_of_the_position() {
        let m0 = VesselMotion {
            pose: Pose {
                x: 3.0,
                y: -2.0,
                psi: 0.4,
            },
            rate: PoseRate {
                vx: 0.5,
                vy: -0.2,
                r: 0.03,
            },
            accel: PoseAccel {
                ax: 0.1,
                ay: 0.05,
                r_dot: -0.01,
            },
        };
        let p = BodyPoint(Vec3::new(80.0, -25.0, -15.0));
        let o = Vec3::new(1.0, 2.0, 0.0);
        let h = 1e-3;
        let at = |s: f64| m0.extrapolate(s).rigid_map(o).position(p);
        let k = m0.rigid_map(o).point(p);
        let v_fd = (at(h) - at(-h)) / (2.0 * h);
        let a_fd = (at(h) - at(0.0) * 2.0 + at(-h)) / (h * h);
        assert!(
            (v_fd - k.velocity).norm() < 1e-6,
            "{v_fd} vs {}",
            k.velocity
        );
        assert!(
            (a_fd - k.acceleration).norm() < 1e-4,
            "{a_fd} vs {}",
            k.acceleration
        );
        // Yaw by 90 degrees maps body x to earth y.
        let q = VesselMotion::at_rest(Pose {
            x: 0.0,
            y: 0.0,
            psi: std::f64::consts::FRAC_PI_2,
        })
        .rigid_map(Vec3::zeros())
        .position(BodyPoint(Vec3::new(1.0, 0.0, 0.0)));
        assert!(q.x.abs() < 1e-15 && (q.y - 1.0).abs() < 1e-15);
    }
}
