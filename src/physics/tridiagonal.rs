//! Solvers of the block-tridiagonal systems of a chain of nodes, whose matrices couple each
//! node (a 3x3 block) only with its neighbours: the symmetric tangent stiffness [N/m] of the
//! Newton static solve ([`crate::physics::static_shape`]) and the general (non-symmetric)
//! iteration matrix [kg] of the implicit time step ([`crate::physics::implicit_step`]).

use crate::physics::vector::Vec3;
use nalgebra::Matrix3;

/// Solve `(K + mu I) x = b` for a symmetric block-tridiagonal `K` (3x3 blocks: `diag[i]`,
/// `off[i]` coupling block rows `i` and `i+1`), by block Gaussian elimination (the Thomas
/// algorithm, [`BlockLu`] with `lower[i] = off[i]^T`). `None` when a pivot block is singular.
pub(crate) fn solve_block_tridiagonal(
    diag: &[Matrix3<f64>],
    off: &[Matrix3<f64>],
    b: &[Vec3],
    mu: f64,
) -> Option<Vec<Vec3>> {
    let lower: Vec<Matrix3<f64>> = off.iter().map(|o| o.transpose()).collect();
    let mut lu = BlockLu::default();
    if !lu.factor(diag, &lower, off, mu) {
        return None;
    }
    let mut x = Vec::new();
    lu.solve(b, &mut x).then_some(x)
}

/// The block LU factors of a general block-tridiagonal matrix `A + mu I` (3x3 blocks:
/// `diag[i]` on the diagonal, `lower[i]` at block (i+1, i), `upper[i]` at block (i, i+1)),
/// kept so that one factorisation serves several right-hand sides (the modified Newton
/// iterations of [`crate::physics::implicit_step`]). Buffers are reused: no allocation once
/// they have grown to the line's size.
///
/// Elimination (Thomas): `D'_0 = D_0`, `L_i = lower[i-1] D'^-1_(i-1)`,
/// `D'_i = D_i - L_i upper[i-1]`; forward `b'_i = b_i - L_i b'_(i-1)`, back
/// `x_i = D'^-1_i (b'_i - upper[i] x_(i+1))`. No pivoting across blocks: meant for matrices
/// whose diagonal blocks dominate (a stiffness plus `mu I`, a mass plus step-scaled
/// stiffness and damping).
#[derive(Clone, Debug, Default)]
pub(crate) struct BlockLu {
    dinv: Vec<Matrix3<f64>>,
    l: Vec<Matrix3<f64>>,
    upper: Vec<Matrix3<f64>>,
    bp: Vec<Vec3>,
}

impl BlockLu {
    /// Factor `A + mu I`; false when a pivot block is singular (the factors are then unusable).
    pub(crate) fn factor(
        &mut self,
        diag: &[Matrix3<f64>],
        lower: &[Matrix3<f64>],
        upper: &[Matrix3<f64>],
        mu: f64,
    ) -> bool {
        let m = diag.len();
        let eye = Matrix3::identity() * mu;
        self.dinv.clear();
        self.l.clear();
        self.upper.clear();
        self.upper.extend_from_slice(&upper[..m.saturating_sub(1)]);
        let mut d = diag[0] + eye;
        for i in 0..m {
            if i > 0 {
                let l: Matrix3<f64> = lower[i - 1] * self.dinv[i - 1];
                d = diag[i] + eye - l * upper[i - 1];
                self.l.push(l);
            }
            match d.try_inverse() {
                Some(inv) => self.dinv.push(inv),
                None => return false,
            }
        }
        true
    }

    /// Solve with the factors into `x` (resized); false when a value is not finite.
    pub(crate) fn solve(&mut self, b: &[Vec3], x: &mut Vec<Vec3>) -> bool {
        let m = self.dinv.len();
        self.bp.clear();
        self.bp.push(b[0]);
        for (bi, l) in b[1..m].iter().zip(&self.l) {
            let r = bi - l * self.bp[self.bp.len() - 1];
            self.bp.push(r);
        }
        x.clear();
        x.resize(m, Vec3::zeros());
        x[m - 1] = self.dinv[m - 1] * self.bp[m - 1];
        for i in (0..m - 1).rev() {
            x[i] = self.dinv[i] * (self.bp[i] - self.upper[i] * x[i + 1]);
        }
        x.iter().all(|v| v.iter().all(|c| c.is_finite()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_tridiagonal_solver_matches_dense() {
        // A random-ish SPD block-tridiagonal system of 4 blocks.
        let m = 4;
        let mut diag = Vec::new();
        let mut off = Vec::new();
        for i in 0..m {
            let a = Matrix3::new(
                1.0, 0.2, 0.1, //
                0.3, 2.0, 0.4, //
                0.0, 0.5, 1.5,
            ) * (1.0 + i as f64);
            diag.push(a * a.transpose() + Matrix3::identity() * 10.0);
            off.push(Matrix3::new(0.5, 0.1, 0.0, 0.1, -0.3, 0.2, 0.0, 0.2, 0.7));
        }
        let b: Vec<Vec3> = (0..m)
            .map(|i| Vec3::new(1.0 + i as f64, -2.0, 0.5 * i as f64))
            .collect();
        let x = solve_block_tridiagonal(&diag, &off[..m - 1], &b, 0.0).unwrap();
        let mut k = nalgebra::DMatrix::<f64>::zeros(3 * m, 3 * m);
        for i in 0..m {
            k.view_mut((3 * i, 3 * i), (3, 3)).copy_from(&diag[i]);
            if i + 1 < m {
                k.view_mut((3 * i, 3 * i + 3), (3, 3)).copy_from(&off[i]);
                k.view_mut((3 * i + 3, 3 * i), (3, 3))
                    .copy_from(&off[i].transpose());
            }
        }
        let bb = nalgebra::DVector::from_iterator(3 * m, b.iter().flat_map(|v| v.iter().copied()));
        let xd = k.lu().solve(&bb).unwrap();
        for i in 0..m {
            for c in 0..3 {
                assert!((x[i][c] - xd[3 * i + c]).abs() < 1e-12, "{i} {c}");
            }
        }
    }
}
