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

use crate::identification::memory::filters::{step_decayed, MAX_FILTERS};
use crate::identification::memory::model::MemoryModel;
use crate::identification::memory::quasistatic::QuasiStatic;
use crate::identification::spread::frame::{FrameLanes, LineFrame};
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
    span: f64,
    /// In-line: the static part `H_qs` and the remainder.
    inline: MemoryModel,
    /// Transverse remainder (no static part).
    transverse: MemoryModel,
    /// Vertical force table.
    vertical: QuasiStatic,
    /// Vertical remainder over the in-line variables and states (none: the table alone).
    vertical_remainder: Option<MemoryModel>,
    /// What the in-line and vertical evaluations can share (found once in [`LineModel::new`]).
    shared: Shared,
}

/// The work the in-line and the vertical forces of a line can share, each result
/// bit-identical to its own evaluation: the term products when the vertical remainder has
/// the in-line terms ([`MemoryModel::remainder_pair_lanes`]), the table interval and Hermite
/// weights when the two tables have the same nodes ([`QuasiStatic::eval_pair`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Shared {
    terms: bool,
    nodes: bool,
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
        let shared = Shared {
            terms: vertical_remainder
                .as_ref()
                .is_some_and(|v| v.terms() == inline.terms()),
            nodes: inline
                .statics()
                .is_some_and(|q| q.table_x() == vertical.table_x()),
        };
        Ok(LineModel {
            span,
            inline,
            transverse,
            vertical,
            vertical_remainder,
            shared,
        })
    }

    /// Mean-pose horizontal span `X0` [m].
    pub fn span(&self) -> f64 {
        self.span
    }

    /// The in-line model (static part and remainder).
    pub fn inline(&self) -> &MemoryModel {
        &self.inline
    }

    /// The transverse remainder.
    pub fn transverse(&self) -> &MemoryModel {
        &self.transverse
    }

    /// The vertical force table.
    pub fn vertical(&self) -> &QuasiStatic {
        &self.vertical
    }

    /// The vertical remainder, when the model has one.
    pub fn vertical_remainder(&self) -> Option<&MemoryModel> {
        self.vertical_remainder.as_ref()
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
        self.forces_lanes(&FrameLanes::of(|_| *f), &[z], 1)
            .map(|[[r], [t], [v]]| (r, t, v))
    }

    /// [`LineModel::forces`] of the first `used` of `N` lines of this model at once (frame
    /// lane `l` of `f`, states `z[l]`), by lanes (`R`, `T`, `V` [N]), each bit-identical to
    /// its own evaluation: the remainders' terms are decoded once for all the lanes
    /// ([`MemoryModel::remainder_lanes`]); the static tables are read for the lanes in use
    /// only (the others stay 0).
    #[inline(always)]
    pub fn forces_lanes<const N: usize>(
        &self,
        f: &FrameLanes<N>,
        z: &[&[f64]; N],
        used: usize,
    ) -> Result<[[f64; N]; 3], String> {
        let k = self.inline_states();
        let statics = self.inline.statics().expect("checked in LineModel::new");
        let inline = [f.x, f.u, f.au];
        let transverse = [f.x, f.w, f.aw];
        let zi: [&[f64]; N] = std::array::from_fn(|l| &z[l][..k]);
        let (r, v) = match &self.vertical_remainder {
            Some(vm) if self.shared.terms => {
                let (r, v) = self
                    .inline
                    .remainder_pair_lanes(vm.coefficients(), &inline, &zi);
                (r, Some(v))
            }
            vm => (
                self.inline.remainder_lanes(&inline, &zi),
                vm.as_ref().map(|m| m.remainder_lanes(&inline, &zi)),
            ),
        };
        let t = self
            .transverse
            .remainder_lanes(&transverse, &std::array::from_fn(|l| &z[l][k..]));
        let mut out = [[0.0; N]; 3];
        for l in 0..used.min(N) {
            let x = f.x[l];
            let (h, table) = if self.shared.nodes {
                statics.eval_pair(&self.vertical, x)?
            } else {
                (statics.eval(x)?, self.vertical.eval(x)?)
            };
            out[0][l] = h + r[l];
            out[1][l] = t[l];
            out[2][l] = v.map_or(table, |v| table + v[l]);
        }
        Ok(out)
    }

    /// The partials of [`LineModel::forces`] in the frame `f` with states `z` held:
    /// `[dR/dx, dR/du, dR/da_u]` (the static part's slope [`QuasiStatic::slope`] plus the
    /// remainder's), `[dT/dx, dT/dw, dT/da_w]` and `[dV/dx, dV/du, dV/da_u]` [N/m, N s/m,
    /// N s2/m].
    pub fn force_partials(&self, f: &LineFrame, z: &[f64]) -> Result<ForcePartials, String> {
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

    /// [`LineModel::step`] of the first `used` lines of `f` at once, all of this model:
    /// line `l`'s frame lane `l` of `f`, its states the `l`-th chunk of
    /// [`LineModel::states`] values of `z`. Filter by filter across the lines; each state
    /// bit-identical to its own step.
    #[inline(always)]
    pub fn step_lanes<const N: usize>(
        &self,
        f: &FrameLanes<N>,
        used: usize,
        z: &mut [f64],
        h: f64,
        d: &Decays,
    ) {
        let (k, n) = (self.inline_states(), self.states());
        if n == 0 {
            return;
        }
        // The chunks end with `z`; the frames have `N` lanes.
        let lines = used.min(N);
        let inline = self.inline.filters().taus().iter().zip(&d.0);
        for (j, (&tau, &e)) in inline.enumerate() {
            for (l, zl) in z.chunks_exact_mut(n).take(lines).enumerate() {
                zl[j] = step_decayed(zl[j], e, tau, f.u[l], f.au[l], h);
            }
        }
        let transverse = self.transverse.filters().taus().iter().zip(&d.1);
        for (j, (&tau, &e)) in transverse.enumerate() {
            for (l, zl) in z.chunks_exact_mut(n).take(lines).enumerate() {
                zl[k + j] = step_decayed(zl[k + j], e, tau, f.w[l], f.aw[l], h);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identification::memory::filters::FilterBank;
    use crate::identification::memory::quasistatic::Quantity;
    use crate::identification::memory::terms::{default_terms, filter_product_terms};
    use crate::io::config::SystemConfig;

    /// The shared evaluation (the term products and the table weights computed once for the
    /// in-line and the vertical force) gives each force bit for bit as its own evaluation,
    /// inside the tables and beyond them (the catenary).
    #[test]
    fn shared_evaluation_is_bit_identical() {
        let cfg = SystemConfig::from_file(format!(
            "{}/examples/slack.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        let table = |q| QuasiStatic::build_quantity(&cfg, q, -8.0, 8.0).unwrap();
        let mut terms = default_terms(2, true);
        terms.extend(filter_product_terms(2));
        let coefficients = |k: f64| -> Vec<f64> {
            (0..terms.len())
                .map(|n| k * (1.0 + n as f64).sqrt() * if n % 3 == 0 { -1.0 } else { 1.0 })
                .collect()
        };
        let bank = || FilterBank::new(vec![0.6, 1.5]).unwrap();
        let inline = MemoryModel::new(
            Some(table(Quantity::Reaction)),
            bank(),
            terms.clone(),
            coefficients(1.3e4),
        )
        .unwrap();
        let t_terms = transverse_terms(2);
        let transverse = MemoryModel::new(
            None,
            FilterBank::new(vec![6.0, 10.0]).unwrap(),
            t_terms.clone(),
            vec![2.0e3; t_terms.len()],
        )
        .unwrap();
        let vertical = MemoryModel::new(None, bank(), terms.clone(), coefficients(-7.1e3)).unwrap();
        let shared = LineModel::new(
            1000.0,
            inline,
            transverse,
            table(Quantity::Vertical),
            Some(vertical),
        )
        .unwrap();
        assert_eq!(
            shared.shared,
            Shared {
                terms: true,
                nodes: true
            }
        );
        let alone = LineModel {
            shared: Shared {
                terms: false,
                nodes: false,
            },
            ..shared.clone()
        };
        let frames: [LineFrame; 8] = std::array::from_fn(|l| {
            let s = l as f64;
            LineFrame {
                e: [1.0, 0.0],
                // -20 to 22 m: four lanes beyond the tables (-8 to 8 m and the margin, 5 m).
                x: -20.0 + 6.0 * s,
                u: 0.4 * (s - 3.0),
                au: -0.1 * s,
                w: 0.2 * (2.0 - s),
                aw: 0.05 * s,
            }
        });
        let states: Vec<[f64; 4]> = (0..8)
            .map(|l| {
                let s = l as f64;
                [0.3 - 0.1 * s, 0.05 * s, -0.2, 0.1 * s]
            })
            .collect();
        let z: [&[f64]; 8] = std::array::from_fn(|l| &states[l][..]);
        let lanes = FrameLanes::of(|l| frames[l]);
        let a = shared.forces_lanes(&lanes, &z, 8).unwrap();
        let b = alone.forces_lanes(&lanes, &z, 8).unwrap();
        let bits = |r: &[[f64; 8]; 3]| -> Vec<u64> {
            r.as_flattened().iter().map(|x| x.to_bits()).collect()
        };
        assert_eq!(bits(&a), bits(&b));
        assert!((0..8).all(|l| a[0][l].is_finite() && a[2][l].is_finite() && a[2][l] != 0.0));
        let (lo, hi) = (
            shared.vertical.table_x()[0],
            *shared.vertical.table_x().last().unwrap(),
        );
        let outside = frames.iter().filter(|f| f.x < lo || f.x > hi).count();
        assert_eq!(outside, 4, "table [{lo}, {hi}] m");
    }
}
