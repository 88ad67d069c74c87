//! The exact quasi-static part `R_qs(x)` [N] of the memory model: the system's elastic
//! catenary with seabed ([`StaticSystem::reaction`], positive restoring) tabulated at
//! identification time and interpolated by cubic Hermite segments that use the catenary's own
//! slope `dR_qs/dx` [N/m] ([`StaticSystem::stiffness`]) at the nodes.
//!
//! Table: `x` from `min - margin` to `max + margin` of the identified offsets, with
//! `margin = max(0.1 (max - min), 5 m)`, [`NODES`] evenly spaced nodes. The interpolation
//! error is measured against the catenary at the midpoint and the quarter points of every
//! interval (where the Hermite error `f''''(xi) (s(1-s))^2 h^4 / 24` peaks, at the midpoint);
//! the stated bound [`QuasiStatic::error_bound`] is twice the largest measured error (a
//! margin for the variation of `f''''` inside an interval), and is tested at random points.
//! Beyond the table the catenary is evaluated directly (exact but slower; a catenary that
//! cannot be solved there is an out-of-range error).
//!
//! The tabulated quantity ([`Quantity`]) is the reaction `R_qs(x)` (the memory model) or the
//! lines' vertical fairlead force `V(x) = sum_i V_i` [N] (positive: the lines pull the
//! fairlead down; the spread model's per-line vertical force, [`crate::identification::spread`]),
//! whose node slopes are central differences of the catenary over [`VERTICAL_SLOPE_STEP`]
//! (the catenary gives no analytic `dV/dx`; the error bound is measured against the catenary
//! all the same).

use crate::io::config::SystemConfig;
use crate::physics::catenary::CatenaryError;
use crate::physics::statics::StaticSystem;

/// Number of table nodes.
pub const NODES: usize = 401;
/// Relative table margin beyond the identified range.
pub const MARGIN_FRACTION: f64 = 0.1;
/// Smallest table margin [m].
pub const MIN_MARGIN: f64 = 5.0;

/// Offset step of the central-difference slopes of the vertical force [m].
pub const VERTICAL_SLOPE_STEP: f64 = 1e-3;

/// What a [`QuasiStatic`] table holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// The horizontal reaction `R_qs(x)` [N] ([`StaticSystem::reaction`]).
    Reaction,
    /// The vertical fairlead force `V(x)` [N] of all lines, positive downwards on the vessel.
    Vertical,
}

impl Quantity {
    fn value(self, system: &StaticSystem, x: f64) -> Result<f64, CatenaryError> {
        match self {
            Quantity::Reaction => system.reaction(x),
            Quantity::Vertical => (0..system.line_count())
                .try_fold(0.0, |v, i| Ok(v - system.line_state(i, x)?.force[2])),
        }
    }

    fn slope(self, system: &StaticSystem, x: f64) -> Result<f64, CatenaryError> {
        match self {
            Quantity::Reaction => system.stiffness(x),
            Quantity::Vertical => {
                let d = VERTICAL_SLOPE_STEP;
                Ok((self.value(system, x + d)? - self.value(system, x - d)?) / (2.0 * d))
            }
        }
    }
}

/// The tabulated quasi-static reaction (or vertical force) and the catenary behind it.
#[derive(Clone, Debug)]
pub struct QuasiStatic {
    system: StaticSystem,
    quantity: Quantity,
    x: Vec<f64>,
    r: Vec<f64>,
    slope: Vec<f64>,
    error_bound: f64,
}

/// A table's offsets [m], reactions [N] and slopes [N/m].
type Table = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The table `(x, R, dR/dx)` of `system` over `[lo, hi]` with `n` nodes.
fn tabulate(
    system: &StaticSystem,
    quantity: Quantity,
    lo: f64,
    hi: f64,
    n: usize,
) -> Result<Table, String> {
    let x: Vec<f64> = (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .collect();
    let mut r = Vec::with_capacity(n);
    let mut slope = Vec::with_capacity(n);
    for &xk in &x {
        r.push(
            quantity
                .value(system, xk)
                .map_err(|e| format!("static reaction at x = {xk} m: {e}"))?,
        );
        slope.push(
            quantity
                .slope(system, xk)
                .map_err(|e| format!("static stiffness at x = {xk} m: {e}"))?,
        );
    }
    Ok((x, r, slope))
}

impl QuasiStatic {
    /// Tabulate the catenary of `cfg` over the identified offsets `[x_min, x_max]` [m] plus the
    /// margin (module docs) and measure the interpolation error.
    pub fn build(cfg: &SystemConfig, x_min: f64, x_max: f64) -> Result<QuasiStatic, String> {
        Self::build_quantity(cfg, Quantity::Reaction, x_min, x_max)
    }

    /// [`QuasiStatic::build`] of `quantity`.
    pub fn build_quantity(
        cfg: &SystemConfig,
        quantity: Quantity,
        x_min: f64,
        x_max: f64,
    ) -> Result<QuasiStatic, String> {
        if !(x_min.is_finite() && x_max.is_finite() && x_min <= x_max) {
            return Err(format!("bad identified range [{x_min}, {x_max}] m"));
        }
        let margin = (MARGIN_FRACTION * (x_max - x_min)).max(MIN_MARGIN);
        let system = StaticSystem::new(cfg);
        let (x, r, slope) = tabulate(&system, quantity, x_min - margin, x_max + margin, NODES)?;
        let mut q = QuasiStatic {
            system,
            quantity,
            x,
            r,
            slope,
            error_bound: 0.0,
        };
        let mut worst = 0.0f64;
        for i in 0..q.x.len() - 1 {
            for f in [0.25, 0.5, 0.75] {
                let xm = q.x[i] + f * (q.x[i + 1] - q.x[i]);
                let exact = quantity
                    .value(&q.system, xm)
                    .map_err(|e| format!("static reaction at x = {xm} m: {e}"))?;
                worst = worst.max((q.hermite(i, q.weights(i, xm)) - exact).abs());
            }
        }
        q.error_bound = 2.0 * worst;
        Ok(q)
    }

    /// A table read from a file: `x` strictly increasing and evenly spaced (to rounding), the
    /// three arrays of one length >= 2, all finite, `error_bound` finite and >= 0.
    pub fn from_table(
        cfg: &SystemConfig,
        x: Vec<f64>,
        r: Vec<f64>,
        slope: Vec<f64>,
        error_bound: f64,
    ) -> Result<QuasiStatic, String> {
        Self::from_table_quantity(cfg, Quantity::Reaction, x, r, slope, error_bound)
    }

    /// [`QuasiStatic::from_table`] of `quantity`.
    pub fn from_table_quantity(
        cfg: &SystemConfig,
        quantity: Quantity,
        x: Vec<f64>,
        r: Vec<f64>,
        slope: Vec<f64>,
        error_bound: f64,
    ) -> Result<QuasiStatic, String> {
        let n = x.len();
        if n < 2 || r.len() != n || slope.len() != n {
            return Err(format!(
                "static table: {n} offsets, {} reactions, {} slopes (equal lengths >= 2 needed)",
                r.len(),
                slope.len()
            ));
        }
        if x.iter().chain(&r).chain(&slope).any(|v| !v.is_finite()) {
            return Err("static table: a value is not finite".into());
        }
        if x.windows(2).any(|w| w[1] <= w[0]) {
            return Err("static table: the offsets must increase strictly".into());
        }
        let dx = (x[n - 1] - x[0]) / (n - 1) as f64;
        if x.iter()
            .enumerate()
            .any(|(k, &xk)| (xk - (x[0] + dx * k as f64)).abs() > 1e-9 * (1.0 + dx))
        {
            return Err("static table: the offsets must be evenly spaced".into());
        }
        if !(error_bound.is_finite() && error_bound >= 0.0) {
            return Err(format!("static table: bad error bound {error_bound}"));
        }
        Ok(QuasiStatic {
            system: StaticSystem::new(cfg),
            quantity,
            x,
            r,
            slope,
            error_bound,
        })
    }

    /// The interval `i` of the evenly spaced nodes holding `x`, `None` outside the table.
    #[inline(always)]
    fn interval(&self, x: f64) -> Option<usize> {
        let n = self.x.len();
        let (lo, hi) = (self.x[0], self.x[n - 1]);
        (lo..=hi).contains(&x).then(|| {
            let dx = (hi - lo) / (n - 1) as f64;
            (((x - lo) / dx) as usize).min(n - 2)
        })
    }

    /// The Hermite basis of interval `i` at `x`: the interval's length `h` and the weights
    /// `h00, h10 h, h01, h11 h` of `R_i, m_i, R_i+1, m_i+1`.
    #[inline(always)]
    fn weights(&self, i: usize, x: f64) -> [f64; 4] {
        let h = self.x[i + 1] - self.x[i];
        let s = (x - self.x[i]) / h;
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        [h00, h10 * h, h01, h11 * h]
    }

    /// The Hermite cubic of interval `i` with the [`QuasiStatic::weights`] `w`.
    #[inline(always)]
    fn hermite(&self, i: usize, w: [f64; 4]) -> f64 {
        w[0] * self.r[i] + w[1] * self.slope[i] + w[2] * self.r[i + 1] + w[3] * self.slope[i + 1]
    }

    /// `R_qs(x)` [N]: the table inside `[x_0, x_N]`, the catenary beyond it.
    pub fn eval(&self, x: f64) -> Result<f64, String> {
        match self.interval(x) {
            Some(i) => Ok(self.hermite(i, self.weights(i, x))),
            None => self
                .quantity
                .value(&self.system, x)
                .map_err(|e| format!("the static catenary at x = {x} m: {e}")),
        }
    }

    /// `(self.eval(x), other.eval(x))` for a table `other` with the same nodes (the caller
    /// checks it once: `table_x()` equal), the interval and the Hermite weights found once;
    /// each result bit-identical to its own [`QuasiStatic::eval`].
    #[inline(always)]
    pub fn eval_pair(&self, other: &QuasiStatic, x: f64) -> Result<(f64, f64), String> {
        debug_assert!(
            self.x == other.x,
            "eval_pair needs tables with the same nodes"
        );
        match self.interval(x) {
            Some(i) => {
                let w = self.weights(i, x);
                Ok((self.hermite(i, w), other.hermite(i, w)))
            }
            None => Ok((self.eval(x)?, other.eval(x)?)),
        }
    }

    /// `dR_qs/dx` [N/m]: the derivative of the interpolant [`QuasiStatic::eval`] (the
    /// Hermite cubic's, `(h00' R_i + h10' h m_i + h01' R_i+1 + h11' h m_i+1) / h` with
    /// `h00' = 6 s^2 - 6 s`, `h10' = 3 s^2 - 4 s + 1`, `h01' = -h00'`, `h11' = 3 s^2 - 2 s`)
    /// inside the table, the catenary's stiffness beyond it.
    pub fn slope(&self, x: f64) -> Result<f64, String> {
        if let Some(i) = self.interval(x) {
            let h = self.x[i + 1] - self.x[i];
            let s = (x - self.x[i]) / h;
            let d00 = 6.0 * s * s - 6.0 * s;
            let d10 = 3.0 * s * s - 4.0 * s + 1.0;
            let d11 = 3.0 * s * s - 2.0 * s;
            Ok((d00 * (self.r[i] - self.r[i + 1])) / h
                + d10 * self.slope[i]
                + d11 * self.slope[i + 1])
        } else {
            self.system
                .stiffness(x)
                .map_err(|e| format!("the static catenary at x = {x} m: {e}"))
        }
    }

    /// The exact catenary value (no table) [N].
    pub fn exact(&self, x: f64) -> Result<f64, String> {
        self.quantity
            .value(&self.system, x)
            .map_err(|e| e.to_string())
    }

    /// The tabulated quantity.
    pub fn quantity(&self) -> Quantity {
        self.quantity
    }

    /// The stated bound of the interpolation error inside the table [N].
    pub fn error_bound(&self) -> f64 {
        self.error_bound
    }

    /// Table offsets [m].
    pub fn table_x(&self) -> &[f64] {
        &self.x
    }

    /// Table reactions [N].
    pub fn table_r(&self) -> &[f64] {
        &self.r
    }

    /// Table slopes [N/m].
    pub fn table_slope(&self) -> &[f64] {
        &self.slope
    }

    /// True when the static curve is not odd over `[-reach, reach]`:
    /// `|R_qs(x) + R_qs(-x)| > 1e-6 max |R_qs|` at some of 101 offsets.
    pub fn is_asymmetric(&self, reach: f64) -> Result<bool, String> {
        let mut worst = 0.0f64;
        let mut peak = 0.0f64;
        for k in 0..=100 {
            let x = reach * k as f64 / 100.0;
            let (p, m) = (self.eval(x)?, self.eval(-x)?);
            worst = worst.max((p + m).abs());
            peak = peak.max(p.abs()).max(m.abs());
        }
        Ok(worst > 1e-6 * peak)
    }
}
