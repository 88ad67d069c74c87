//! The equivalent model of one line, in its own frame ([`super::frame`]):
//!
//! * in-line restoring force `R = H_qs(X0 + x) + sum_n c_n phi_n(x, u, a_u, z_1..z_m)` [N]:
//!   the exact quasi-static horizontal force of the canonical line ([`super::lines`],
//!   tabulated, [`QuasiStatic`]) plus the memory model's remainder with filters of the in-line
//!   velocity `u` (a [`MemoryModel`] without static part's terms and filters; its state
//!   `z_k` [m/s] is the line's);
//! * transverse restoring force `T = sum_n d_n psi_n(x, w, a_w, y_1..y_p)` [N]: the drag and
//!   inertia the transverse velocity `w` carries (a [`MemoryModel`] with the terms of
//!   [`transverse_terms`], odd in `w`, `a_w` and the filtered transverse velocities `y_k`);
//!   the quasi-static transverse force is zero in the line's own frame, the catenary's
//!   rotation with the line being exact in the composition;
//! * vertical force `V = V_qs(X0 + x) + sum_n e_n phi_n(x, u, a_u, z_1..z_m)` [N] (positive
//!   downwards): the catenary's, tabulated, plus (files identified since the vertical
//!   remainder was added; without it the table alone) a remainder over the in-line
//!   variables and the in-line filter states (a [`MemoryModel`] without static part whose
//!   filters are the in-line model's: it adds coefficients, no state).
//!
//! The filters step exactly along `u0 + a_u s` and `w0 + a_w s` over a step
//! ([`crate::identification::memory::filters`]).

use crate::identification::memory::filters::MAX_FILTERS;
use crate::identification::memory::model::MemoryModel;
use crate::identification::memory::quasistatic::QuasiStatic;
use crate::identification::spread::frame::LineFrame;
use crate::model::Surge;

/// The transverse term set for `m` filters over `x, w, a_w, y_1..y_m`: `w`, `a_w`, `w^3`,
/// `w x`, `w x^2`, `a_w x`, then for each filter `y_k`, `y_k x`, `y_k x^2` (odd in the
/// transverse variables: mirroring the line's plane negates `T`).
pub fn transverse_terms(m: usize) -> Vec<Vec<u8>> {
    let pad = |t: [u8; 3]| {
        let mut v = t.to_vec();
        v.resize(3 + m, 0);
        v
    };
    let mut terms: Vec<Vec<u8>> = [
        [0, 1, 0],
        [0, 0, 1],
        [0, 3, 0],
        [1, 1, 0],
        [2, 1, 0],
        [1, 0, 1],
    ]
    .iter()
    .map(|&t| pad(t))
    .collect();
    for k in 0..m {
        for xe in 0..=2u8 {
            let mut t = pad([xe, 0, 0]);
            t[3 + k] = 1;
            terms.push(t);
        }
    }
    terms
}

/// The partials of a line's `(R, T, V)` ([`LineModel::force_partials`]).
pub type ForcePartials = ([f64; 3], [f64; 3], [f64; 3]);

/// The decay factors of one step of a line's in-line and transverse filters.
pub type Decays = ([f64; MAX_FILTERS], [f64; MAX_FILTERS]);

/// One line's model (module docs).
#[derive(Clone, Debug)]
pub struct LineModel {
    /// Mean-pose horizontal span `X0` [m].
    pub span: f64,
    /// In-line: the static part `H_qs` and the remainder.
    pub inline: MemoryModel,
    /// Transverse remainder (no static part).
    pub transverse: MemoryModel,
    /// Vertical force table.
    pub vertical: QuasiStatic,
    /// Vertical remainder over the in-line variables and states (none: the table alone).
    pub vertical_remainder: Option<MemoryModel>,
}

/// Which force of the line a remainder carries: the in-line `R`, the transverse `T` or the
/// vertical `V` (the FMU's coefficient names, `m<k>_<part>_<name>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// `R`.
    Inline,
    /// `T`.
    Transverse,
    /// `V`.
    Vertical,
}

impl Part {
    /// The part's name in coefficient names and files.
    pub fn name(self) -> &'static str {
        match self {
            Part::Inline => "inline",
            Part::Transverse => "transverse",
            Part::Vertical => "vertical",
        }
    }
}

impl LineModel {
    /// A model from its parts: `inline` must have a static part, `transverse` and
    /// `vertical_remainder` none, and `vertical_remainder` the in-line filters.
    pub fn new(
        span: f64,
        inline: MemoryModel,
        transverse: MemoryModel,
        vertical: QuasiStatic,
        vertical_remainder: Option<MemoryModel>,
    ) -> Result<LineModel, String> {
        if inline.statics().is_none() {
            return Err("the in-line model needs its quasi-static part".into());
        }
        if transverse.statics().is_some() {
            return Err("the transverse model has no quasi-static part".into());
        }
        if let Some(v) = &vertical_remainder {
            if v.statics().is_some() {
                return Err("the vertical remainder has no quasi-static part".into());
            }
            if v.filters().taus() != inline.filters().taus() {
                return Err(format!(
                    "the vertical remainder's time constants {:?} s are not the in-line \
                     model's {:?} s (it reads the in-line filter states)",
                    v.filters().taus(),
                    inline.filters().taus()
                ));
            }
        }
        if !(span.is_finite() && span > 0.0) {
            return Err(format!("bad span {span} m"));
        }
        Ok(LineModel {
            span,
            inline,
            transverse,
            vertical,
            vertical_remainder,
        })
    }

    /// The remainders, in the order of the coefficients ([`LineModel::coefficients`]).
    pub fn remainders(&self) -> impl Iterator<Item = (Part, &MemoryModel)> {
        [
            (Part::Inline, Some(&self.inline)),
            (Part::Transverse, Some(&self.transverse)),
            (Part::Vertical, self.vertical_remainder.as_ref()),
        ]
        .into_iter()
        .filter_map(|(p, m)| m.map(|m| (p, m)))
    }

    /// Every remainder's coefficients, in-line, transverse, then vertical (the FMU's
    /// tunable coefficients of this model).
    pub fn coefficients(&self) -> Vec<f64> {
        self.remainders()
            .flat_map(|(_, m)| m.coefficients().iter().copied())
            .collect()
    }

    /// Number of [`LineModel::coefficients`].
    pub fn coefficient_count(&self) -> usize {
        self.remainders().map(|(_, m)| m.coefficients().len()).sum()
    }

    /// Number of in-line filter states.
    pub fn inline_states(&self) -> usize {
        self.inline.filters().len()
    }

    /// Number of states (in-line, then transverse).
    pub fn states(&self) -> usize {
        self.inline.filters().len() + self.transverse.filters().len()
    }

    /// `(R, T, V)` [N] in the frame `f` with states `z` (in-line, then transverse).
    #[inline]
    pub fn forces(&self, f: &LineFrame, z: &[f64]) -> Result<(f64, f64, f64), String> {
        self.forces_lanes(&[*f], &[z], 1).map(|[r]| r)
    }

    /// [`LineModel::forces`] of the first `used` of `N` lines of this model at once (frames
    /// `f[l]`, states `z[l]`), each bit-identical to its own evaluation: the remainders'
    /// terms are decoded once for all the lanes ([`MemoryModel::remainder_lanes`]); the
    /// static tables are read for the lanes in use only (the others stay 0).
    #[inline]
    pub fn forces_lanes<const N: usize>(
        &self,
        f: &[LineFrame; N],
        z: &[&[f64]; N],
        used: usize,
    ) -> Result<[(f64, f64, f64); N], String> {
        let k = self.inline_states();
        let statics = self.inline.statics().expect("checked in LineModel::new");
        let inline: [Surge; N] = std::array::from_fn(|l| Surge {
            x: f[l].x,
            v: f[l].u,
            a: f[l].au,
        });
        let transverse: [Surge; N] = std::array::from_fn(|l| Surge {
            x: f[l].x,
            v: f[l].w,
            a: f[l].aw,
        });
        let r = self
            .inline
            .remainder_lanes(&inline, &std::array::from_fn(|l| &z[l][..k]));
        let t = self
            .transverse
            .remainder_lanes(&transverse, &std::array::from_fn(|l| &z[l][k..]));
        let v = self
            .vertical_remainder
            .as_ref()
            .map(|m| m.remainder_lanes(&inline, &std::array::from_fn(|l| &z[l][..k])));
        let mut out = [(0.0, 0.0, 0.0); N];
        for l in 0..used.min(N) {
            let table = self.vertical.eval(f[l].x)?;
            out[l] = (
                statics.eval(f[l].x)? + r[l],
                t[l],
                v.map_or(table, |v| table + v[l]),
            );
        }
        Ok(out)
    }

    /// The partials of [`LineModel::forces`] in the frame `f` with states `z` held:
    /// `[dR/dx, dR/du, dR/da_u]` (the static part's slope [`QuasiStatic::slope`] plus the
    /// remainder's), `[dT/dx, dT/dw, dT/da_w]` and `[dV/dx, dV/du, dV/da_u]` [N/m, N s/m,
    /// N s2/m].
    pub fn force_partials(
        &self,
        f: &LineFrame,
        z: &[f64],
    ) -> Result<ForcePartials, String> {
        let (zi, zt) = z.split_at(self.inline_states());
        let statics = self.inline.statics().expect("checked in LineModel::new");
        let inline = Surge {
            x: f.x,
            v: f.u,
            a: f.au,
        };
        let mut dr = self.inline.remainder_partials(inline, zi);
        dr[0] += statics.slope(f.x)?;
        let mut dv = match &self.vertical_remainder {
            Some(m) => m.remainder_partials(inline, zi),
            None => [0.0; 3],
        };
        dv[0] += self.vertical.slope(f.x)?;
        let dt = self.transverse.remainder_partials(
            Surge {
                x: f.x,
                v: f.w,
                a: f.aw,
            },
            zt,
        );
        Ok((dr, dt, dv))
    }

    /// The same model with the coefficients `c` in the order of [`LineModel::coefficients`]
    /// (the FMU's tunable coefficients).
    pub fn with_coefficients(&self, c: &[f64]) -> Result<LineModel, String> {
        if c.len() != self.coefficient_count() {
            return Err(format!(
                "{} coefficients for a line model with {}",
                c.len(),
                self.coefficient_count()
            ));
        }
        let mut rest = c;
        let mut take = |m: &MemoryModel| {
            let (head, tail) = rest.split_at(m.coefficients().len());
            rest = tail;
            m.with_coefficients(head.to_vec())
        };
        let inline = take(&self.inline)?;
        let transverse = take(&self.transverse)?;
        let vertical_remainder = match &self.vertical_remainder {
            Some(m) => Some(take(m)?),
            None => None,
        };
        LineModel::new(
            self.span,
            inline,
            transverse,
            self.vertical.clone(),
            vertical_remainder,
        )
    }

    /// The states at rest-consistent start: `z_k = u`, `y_k = w`.
    pub fn start(&self, f: &LineFrame, z: &mut [f64]) {
        let (zi, zt) = z.split_at_mut(self.inline_states());
        zi.iter_mut().for_each(|q| *q = f.u);
        zt.iter_mut().for_each(|q| *q = f.w);
    }

    /// The decay factors of a step of `h` [s] of the in-line and the transverse filters
    /// ([`crate::identification::memory::filters::FilterBank::decays`]).
    pub fn decays(&self, h: f64) -> Decays {
        (
            self.inline.filters().decays(h),
            self.transverse.filters().decays(h),
        )
    }

    /// Advance the states over `h` [s] from the frame `f`, with `d = self.decays(h)`.
    #[inline]
    pub fn step(&self, f: &LineFrame, z: &mut [f64], h: f64, d: &Decays) {
        let (zi, zt) = z.split_at_mut(self.inline_states());
        self.inline.filters().step_with(zi, f.u, f.au, h, &d.0);
        self.transverse.filters().step_with(zt, f.w, f.aw, h, &d.1);
    }
}
