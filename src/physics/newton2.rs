//! The damped Newton solve of a catenary's two equations for its fairlead forces, shared by
//! the uniform line ([`crate::physics::catenary`]) and the line of sections
//! ([`crate::physics::multisection`]).
//!
//! Unknowns `H`, `V` [N] (both positive), equations `f(H, V) = (X, Z)` [m] with the analytic
//! Jacobian `J = df/d(H, V)` [m/N]. Each iteration takes the Newton step
//! `(dH, dV) = -J^-1 (f - (X, Z))`, halved until `H` and `V` stay positive and the residual
//! `|f - (X, Z)|` decreases (a step below 1e-6 of Newton's is taken as it is); when no step
//! down to 1e-12 of it makes progress, `H` and `V` are halved, which moves the iterate back
//! into the basin of a slack line. At most [`MAX_ITERATIONS`] iterations; converged when the
//! residual is at most `tol` [m].

/// The most Newton iterations of one solve.
pub const MAX_ITERATIONS: usize = 200;

/// The `2 x 2` determinant of `J`.
pub fn det(j: &[[f64; 2]; 2]) -> f64 {
    j[0][0] * j[1][1] - j[0][1] * j[1][0]
}

/// `dH/dX` and `dV/dX` at fixed height [N/m] from the Jacobian at the solution: the first
/// column of `J^-1`.
pub fn stiffness(j: &[[f64; 2]; 2]) -> (f64, f64) {
    let d = det(j);
    (j[1][1] / d, -j[1][0] / d)
}

/// Solve `equations(H, V) = target` from `start` (module docs): `Ok((H, V, iterations))`, or
/// `Err(residual)` [m] of the last iterate when it did not converge.
pub fn solve(
    equations: impl Fn(f64, f64) -> ([f64; 2], [[f64; 2]; 2]),
    target: [f64; 2],
    start: (f64, f64),
    tol: f64,
) -> Result<(f64, f64, usize), f64> {
    let residual = |h: f64, v: f64| {
        let (f, _) = equations(h, v);
        ((f[0] - target[0]).powi(2) + (f[1] - target[1]).powi(2)).sqrt()
    };
    let (mut h, mut v) = start;
    let mut r = residual(h, v);
    for it in 0..MAX_ITERATIONS {
        if r <= tol {
            return Ok((h, v, it));
        }
        let (f, j) = equations(h, v);
        let (r0, r1) = (f[0] - target[0], f[1] - target[1]);
        let d = det(&j);
        if !(d.is_finite() && d != 0.0) {
            break;
        }
        let dh = -(j[1][1] * r0 - j[0][1] * r1) / d;
        let dv = -(-j[1][0] * r0 + j[0][0] * r1) / d;
        let mut step = 1.0;
        loop {
            let (hn, vn) = (h + step * dh, v + step * dv);
            if hn > 0.0 && vn > 0.0 {
                let rn = residual(hn, vn);
                if rn < r || step < 1e-6 {
                    h = hn;
                    v = vn;
                    r = rn;
                    break;
                }
            }
            step *= 0.5;
            if step < 1e-12 {
                h *= 0.5;
                v *= 0.5;
                r = residual(h, v);
                break;
            }
        }
    }
    Err(r)
}
