//! Solver of the symmetric block-tridiagonal systems of the Newton static solve
//! ([`crate::physics::static_shape`]): the tangent stiffness of a chain of nodes couples each
//! node (a 3x3 block, [N/m]) only with its neighbours.

use crate::physics::vector::Vec3;
use nalgebra::Matrix3;

/// Solve `(K + mu I) x = b` for a symmetric block-tridiagonal `K` (3x3 blocks: `diag[i]`,
/// `off[i]` coupling block rows `i` and `i+1`), by block Gaussian elimination (the Thomas
/// algorithm). `None` when a pivot block is singular.
pub(crate) fn solve_block_tridiagonal(
    diag: &[Matrix3<f64>],
    off: &[Matrix3<f64>],
    b: &[Vec3],
    mu: f64,
) -> Option<Vec<Vec3>> {
    let m = diag.len();
    let eye = Matrix3::identity() * mu;
    let mut dinv = Vec::with_capacity(m);
    let mut bp = Vec::with_capacity(m);
    let mut d = diag[0] + eye;
    let mut rhs = b[0];
    for i in 0..m {
        if i > 0 {
            // L = K[i][i-1] D'^-1_{i-1}; K[i][i-1] = off[i-1]^T = off[i-1] (symmetric blocks).
            let l: Matrix3<f64> = off[i - 1].transpose() * dinv[i - 1];
            d = diag[i] + eye - l * off[i - 1];
            rhs = b[i] - l * bp[i - 1];
        }
        let inv = d.try_inverse()?;
        dinv.push(inv);
        bp.push(rhs);
    }
    let mut x = vec![Vec3::zeros(); m];
    x[m - 1] = dinv[m - 1] * bp[m - 1];
    for i in (0..m - 1).rev() {
        x[i] = dinv[i] * (bp[i] - off[i] * x[i + 1]);
    }
    if x.iter().all(|v| v.iter().all(|c| c.is_finite())) {
        Some(x)
    } else {
        None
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
