//! The node arrays of a lumped-mass line in structure-of-arrays layout: one contiguous array
//! per component (`x`, `y`, `z`) instead of one array of 3-vectors, so that the loops of the
//! time step ([`crate::physics::line_step`]) run over unit-stride `f64` arrays, which the
//! compiler turns into SIMD code (two or four nodes per instruction).
//!
//! Units are those of what is stored (positions [m], velocities [m/s], accelerations
//! [m/s2], segment vectors [m] or forces [N]); global frame of [`crate::io::config`].

use crate::physics::vector::Vec3;

/// `len` 3-vectors, component by component.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Nodes {
    /// The `x` components.
    pub(crate) x: Vec<f64>,
    /// The `y` components.
    pub(crate) y: Vec<f64>,
    /// The `z` components.
    pub(crate) z: Vec<f64>,
}

impl Nodes {
    /// `len` copies of `v`.
    pub fn filled(len: usize, v: Vec3) -> Nodes {
        Nodes {
            x: vec![v.x; len],
            y: vec![v.y; len],
            z: vec![v.z; len],
        }
    }

    /// The number of vectors.
    #[inline]
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are none.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Vector `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Vec3 {
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }

    /// Set vector `i` to `v`.
    #[inline(always)]
    pub fn set(&mut self, i: usize, v: Vec3) {
        self.x[i] = v.x;
        self.y[i] = v.y;
        self.z[i] = v.z;
    }

    /// The vectors in order.
    pub fn iter(&self) -> impl Iterator<Item = Vec3> + '_ {
        (0..self.len()).map(|i| self.get(i))
    }

    /// The vectors as an array of 3-vectors.
    pub fn to_vec(&self) -> Vec<Vec3> {
        self.iter().collect()
    }

    /// Set every vector from `v` (of the same length).
    pub fn assign(&mut self, v: &[Vec3]) {
        assert_eq!(v.len(), self.len(), "Nodes::assign: lengths differ");
        for (i, r) in v.iter().enumerate() {
            self.set(i, *r);
        }
    }

    /// Copy `other` (of the same length) into `self`, without allocating.
    pub fn copy_from(&mut self, other: &Nodes) {
        self.x.copy_from_slice(&other.x);
        self.y.copy_from_slice(&other.y);
        self.z.copy_from_slice(&other.z);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_round_trip() {
        let v = [Vec3::new(1.0, 2.0, 3.0), Vec3::new(-4.0, 5.5, -6.25)];
        let mut n = Nodes::filled(2, Vec3::zeros());
        n.assign(&v);
        assert_eq!(n.to_vec(), v.to_vec());
        assert_eq!((n.x[1], n.y[1], n.z[1]), (-4.0, 5.5, -6.25));
        let mut m = Nodes::filled(2, Vec3::x());
        m.copy_from(&n);
        assert_eq!(m, n);
        m.set(0, Vec3::y());
        assert_eq!(m.get(0), Vec3::y());
        assert_eq!(m.iter().count(), 2);
    }
}
