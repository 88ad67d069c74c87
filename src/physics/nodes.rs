//! The node arrays of a lumped-mass line in structure-of-arrays layout: one contiguous array
//! per component (`x`, `y`, `z`) instead of one array of 3-vectors, so that the loops of the
//! time step ([`crate::physics::line_step`]) run over unit-stride `f64` arrays, which the
//! compiler turns into SIMD code (two or four nodes per instruction).
//!
//! Units are those of what is stored (positions [m], velocities [m/s], accelerations
//! [m/s2], segment vectors [m] or forces [N]); global frame of [`crate::io::config`].
//!
//! The arrays of a line's step are padded ([`Nodes::padded`], [`storage`]): `len` vectors
//! in use, followed by padding up to a multiple of [`PAD`] segments plus one, so that every
//! pass of the step runs over whole chunks of lanes with no scalar remainder. The padding
//! holds values the step computes and never reads back into the vectors in use; every
//! method here but [`Nodes::copy_from`] sees only the `len` vectors in use.

use crate::physics::vector::Vec3;

/// The lane count every padded array is a whole multiple of (plus one), the widest chunk a
/// compiled path of the step processes at once (eight `f64`: one AVX-512 register, two AVX2,
/// four SSE2).
pub const PAD: usize = 8;

/// The storage of each padded array of a line of `n` segments: `n` rounded up to a multiple
/// of [`PAD`], plus one (the nodes `0..=n` and the segments `0..n`, with their padding).
pub fn storage(n: usize) -> usize {
    n.div_ceil(PAD) * PAD + 1
}

/// `len` 3-vectors, component by component, possibly followed by padding.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Nodes {
    /// The `x` components (padding included).
    pub(crate) x: Vec<f64>,
    /// The `y` components (padding included).
    pub(crate) y: Vec<f64>,
    /// The `z` components (padding included).
    pub(crate) z: Vec<f64>,
    /// The number of vectors in use.
    len: usize,
}

impl Nodes {
    /// `len` copies of `v`, no padding.
    pub fn filled(len: usize, v: Vec3) -> Nodes {
        Nodes::padded(len, len, v)
    }

    /// `len` copies of `v` in arrays of `storage >= len` values, the padding also `v`.
    pub fn padded(len: usize, storage: usize, v: Vec3) -> Nodes {
        assert!(storage >= len, "Nodes::padded: storage below the length");
        Nodes {
            x: vec![v.x; storage],
            y: vec![v.y; storage],
            z: vec![v.z; storage],
            len,
        }
    }

    /// The number of vectors in use.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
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

    /// Make `self` a copy of `other`, padding included, reusing its storage (no allocation
    /// when `self` already holds as much, e.g. the same line's nodes).
    pub fn copy_from(&mut self, other: &Nodes) {
        self.x.clone_from(&other.x);
        self.y.clone_from(&other.y);
        self.z.clone_from(&other.z);
        self.len = other.len;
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
        // Padding: storage for 20 segments is 25 values, only the 21 in use are seen.
        assert_eq!(storage(20), 25);
        assert_eq!(storage(24), 25);
        assert_eq!(storage(25), 33);
        let p = Nodes::padded(21, storage(20), Vec3::z());
        assert_eq!((p.len(), p.x.len(), p.to_vec().len()), (21, 25, 21));
    }
}
