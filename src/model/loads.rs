//! The loads of the mooring lines on the vessel: what every [`crate::model::ForceModel`]
//! returns through the seam.
//!
//! Earth frame of [`crate::io::config`] (`z` up): `Fx`, `Fy`, `Fz` [N] the sum over the lines
//! of the force of each line on its fairlead; `Mz` [N m] the moment about the vessel reference
//! point's vertical, `sum (rho_x f_y - rho_y f_x)` with `rho` the fairlead's offset from the
//! reference point (earth axes), positive counter-clockwise seen from above; `tensions[i]` [N]
//! line `i`'s fairlead tension `|f_i|`, in configuration order.
//!
//! A surge-only model (the identified equivalent models) gives `Fx = -R` (the paper's reaction
//! `R`, positive restoring), `Fy = Fz = Mz = 0` and no tensions: it models no line.
//!
//! The host owns the value and hands it to every call: a model writes the four sums and
//! rewrites `tensions` with `clear` and `push` (no allocation once its capacity is the number
//! of lines, [`Loads::with_lines`]).

/// The loads of all lines on the vessel (module docs).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Loads {
    /// Force along earth x [N].
    pub fx: f64,
    /// Force along earth y [N].
    pub fy: f64,
    /// Vertical force [N] (negative: the lines pull down).
    pub fz: f64,
    /// Moment about the reference point's vertical [N m], counter-clockwise positive.
    pub mz: f64,
    /// Fairlead tension of each line [N].
    pub tensions: Vec<f64>,
}

impl Loads {
    /// Zero loads with room for the tensions of `lines` lines.
    pub fn with_lines(lines: usize) -> Loads {
        Loads {
            tensions: Vec::with_capacity(lines),
            ..Loads::default()
        }
    }

    /// Set the four sums to zero and empty the tensions (capacity kept).
    #[inline]
    pub fn clear(&mut self) {
        self.fx = 0.0;
        self.fy = 0.0;
        self.fz = 0.0;
        self.mz = 0.0;
        self.tensions.clear();
    }

    /// Add line `f`'s force on its fairlead `f` [N] (earth axes), whose offset from the
    /// reference point is `rho` (earth x, y) [m], and its fairlead tension [N] (module docs).
    #[inline]
    pub fn add_line(&mut self, f: [f64; 3], rho: [f64; 2], tension: f64) {
        self.fx += f[0];
        self.fy += f[1];
        self.fz += f[2];
        self.mz += rho[0] * f[1] - rho[1] * f[0];
        self.tensions.push(tension);
    }

    /// True when the four sums are finite.
    pub fn is_finite(&self) -> bool {
        [self.fx, self.fy, self.fz, self.mz]
            .iter()
            .all(|q| q.is_finite())
    }
}
