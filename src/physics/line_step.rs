//! The hot loop of the whole program: the force evaluation and the explicit time step of one
//! lumped-mass line ([`crate::physics::line`]), over the structure-of-arrays node state of
//! [`crate::physics::nodes`], compiled three times and chosen once at run time.
//!
//! Units SI (m, s, kg, N). One step of `dt` [s] is symplectic Euler,
//! `v[i] += dt a_i(x, v)`, then `x[i] += dt v[i]` for the free nodes `1..N-1`, with
//! `a_i = M_i^-1 F_i` of [`crate::physics::node`] and the segment forces of
//! [`crate::physics::segment`]. It runs in three passes over contiguous `f64` arrays:
//! 1. segments `j = 0..N-1`: vector `d_j = r[j+1] - r[j]`, strain, tension and the force on
//!    node `j` (one square root, one division);
//! 2. free nodes: acceleration from the two adjacent segments (two square roots, one
//!    division);
//! 3. the update, with the health check (speed).
//!
//! Every iteration of a pass is independent of the others and every branch of the laws
//! (slack segment, degenerate tangent, seabed contact, the clamps at zero) is a select, so
//! each pass compiles to SIMD code over consecutive segments or nodes: with SSE2 (the
//! portable baseline of `x86_64`) two per instruction, with AVX2 four. The results do not
//! depend on the width: every lane does the same IEEE operations in the same order as the
//! scalar code (there is no reduction over floating-point values in the loops, and Rust
//! contracts no `a * b + c` into a fused multiply-add), so every path gives the same bits.
//!
//! **Padding.** Each pass runs over its count rounded up to a whole number of chunks of `W`
//! lanes (`W` = 4 on the portable and AVX2 paths, 8 on AVX-512; the arrays are padded to a
//! multiple of [`nodes::PAD`] = 8 plus one, [`nodes::storage`]), so that no scalar
//! remainder is left: pass 1 over `ceil(N/W) W` segments, passes 2 and 3 over
//! `ceil((N-1)/W) W` nodes. The padding lanes compute values that are never read back into
//! the lanes in use: the health checks skip them (`| (j >= n)`), pass 2 sets their
//! accelerations to zero, so that the padding nodes beyond the fairlead never move (they
//! keep the values they were built with), and the fairlead node, updated as a padding lane
//! of pass 3, is set from the vessel after every step, as before.
//!
//! [`Isa`] is the choice of path, made once when a line is built ([`Isa::detect`]): the
//! portable code, or the same code compiled for AVX2 and FMA, or for AVX-512 (F, VL), by the
//! `multiversion` crate (no `target-cpu` at build time: the library stays portable; that
//! crate's dispatcher falls back to the portable clone where the features are missing, and
//! runs an AVX-512 clone only on Ice Lake's AVX-512 set or later unless built with
//! `--cfg multiversion_allow_slow_avx512`, see `avx512_clone_runs`).

use crate::physics::line::StepHealth;
use crate::physics::nodes::{self, Nodes};
use crate::physics::sections::LineLaws;
use crate::physics::vector::Vec3;
use multiversion::multiversion;

/// Which compiled version of the step a line runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// The baseline instruction set of the target (SSE2 on `x86_64`).
    Portable,
    /// `x86_64` with AVX2 and FMA, detected at run time.
    Avx2Fma,
    /// `x86_64` with AVX-512 (F and VL), AVX2 and FMA, detected at run time.
    Avx512,
}

impl Isa {
    /// The best path this CPU supports (detected at run time).
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if avx512_clone_runs() {
                return Isa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return Isa::Avx2Fma;
            }
        }
        Isa::Portable
    }
}

/// Whether the AVX-512 clone of [`step_avx512`] is the one its dispatcher runs on this CPU.
/// The `multiversion` crate requires, besides the features named, the AVX-512 set of Ice Lake
/// and later (it treats earlier AVX-512 as slow, e.g. Skylake-SP, which lowers its clock
/// under 512-bit code) unless built with `--cfg multiversion_allow_slow_avx512`; elsewhere it
/// would run the portable clone, so the AVX2 path is chosen instead.
#[cfg(target_arch = "x86_64")]
fn avx512_clone_runs() -> bool {
    use std::arch::is_x86_feature_detected as has;
    let named = has!("avx512f") && has!("avx512vl") && has!("avx2") && has!("fma");
    let fast = cfg!(multiversion_allow_slow_avx512)
        || (has!("avx512bitalg")
            && has!("avx512bw")
            && has!("avx512cd")
            && has!("avx512dq")
            && has!("avx512ifma")
            && has!("avx512vbmi")
            && has!("avx512vbmi2")
            && has!("avx512vnni")
            && has!("avx512vpopcntdq")
            && has!("gfni")
            && has!("vaes")
            && has!("vpclmulqdq"));
    named && fast
}

/// The scratch of a step, reused every step (no allocation in the time loop): the segment
/// vectors `d_j` [m] and the forces of the segments on their first nodes [N] (`N` each), the
/// node accelerations [m/s2] (`N + 1`, the anchor's and fairlead's unused).
#[derive(Clone, Debug)]
pub(crate) struct Scratch {
    pub(crate) seg_d: Nodes,
    pub(crate) seg_f: Nodes,
    pub(crate) acc: Nodes,
}

impl Scratch {
    /// The scratch of a line of `n` segments.
    pub(crate) fn new(n: usize) -> Scratch {
        let storage = nodes::storage(n);
        Scratch {
            seg_d: Nodes::padded(n, storage, Vec3::zeros()),
            seg_f: Nodes::padded(n, storage, Vec3::zeros()),
            acc: Nodes::padded(n + 1, storage, Vec3::zeros()),
        }
    }
}

/// NaN-propagating maximum (a NaN, once in, stays).
#[inline]
pub(crate) fn nan_max(acc: f64, x: f64) -> f64 {
    if x > acc || x.is_nan() {
        x
    } else {
        acc
    }
}

/// The accelerations of the free nodes (into `s.acc[1..N]`) for the state `pos`, `vel`
/// (`N + 1` nodes, `N = s.seg_d.len()`), with the segment vectors and the forces of the
/// segments on their first nodes into `s.seg_d`, `s.seg_f`: passes 1 and 2 of the module docs.
/// Returns whether every segment strain is at most `strain_limit` (false for a NaN).
///
/// The one force evaluation of the step and of the accelerations the energy reads.
#[inline(always)]
pub(crate) fn accelerations<L: LineLaws, const W: usize>(
    laws: &L,
    pos: &Nodes,
    vel: &Nodes,
    s: &mut Scratch,
    strain_limit: f64,
) -> bool {
    let n = s.seg_d.len();
    // The segments and free nodes, each rounded up to whole chunks of `W` (padding).
    let ns = n.div_ceil(W) * W;
    let (d, f, a) = (&mut s.seg_d, &mut s.seg_f, &mut s.acc);
    let (p, v) = (pos, vel);
    let healthy = segment_pass(
        laws,
        n,
        (&p.x[..ns], &p.y[..ns], &p.z[..ns]),
        (&p.x[1..=ns], &p.y[1..=ns], &p.z[1..=ns]),
        (&v.x[..ns], &v.y[..ns], &v.z[..ns]),
        (&v.x[1..=ns], &v.y[1..=ns], &v.z[1..=ns]),
        (&mut d.x[..ns], &mut d.y[..ns], &mut d.z[..ns]),
        (&mut f.x[..ns], &mut f.y[..ns], &mut f.z[..ns]),
        strain_limit,
    );
    if n > 1 {
        let m = n - 1;
        let ms = m.div_ceil(W) * W;
        node_pass(
            laws,
            m,
            (&f.x[1..], &f.y[1..], &f.z[1..]),
            (&f.x[..ms], &f.y[..ms], &f.z[..ms]),
            (&d.x[1..], &d.y[1..], &d.z[1..]),
            (&d.x[..ms], &d.y[..ms], &d.z[..ms]),
            (&v.x[1..=ms], &v.y[1..=ms], &v.z[1..=ms]),
            &p.z[1..=ms],
            (&mut a.x[1..=ms], &mut a.y[1..=ms], &mut a.z[1..=ms]),
        );
    }
    healthy
}

/// The components of 3-vectors, read.
type In<'a> = (&'a [f64], &'a [f64], &'a [f64]);
/// The components of 3-vectors, written.
type Out<'a> = (&'a mut [f64], &'a mut [f64], &'a mut [f64]);

/// Pass 1 over the segments: [`segment_loop`] with its arrays as separate arguments.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn segment_pass<L: LineLaws>(
    laws: &L,
    n: usize,
    ra: In,
    rb: In,
    va: In,
    vb: In,
    d: Out,
    f: Out,
    strain_limit: f64,
) -> bool {
    segment_loop(
        laws,
        n,
        ra.0,
        ra.1,
        ra.2,
        rb.0,
        rb.1,
        rb.2,
        va.0,
        va.1,
        va.2,
        vb.0,
        vb.1,
        vb.2,
        d.0,
        d.1,
        d.2,
        f.0,
        f.1,
        f.2,
        strain_limit,
    )
}

/// Pass 1 over the segments `j`: from node `j` at `(xa, ya, za)[j]` to node `j + 1` at
/// `(xb, yb, zb)[j]` (velocities `v*a`, `v*b`), the segment vector into `d*` and the force on
/// node `j` into `f*`. Every array is cut to the length of `dx` first (no bounds checks in
/// the loop), and each is an argument of its own: the compiler then knows that no output
/// aliases an input (Rust's references are `noalias`, kept as scoped metadata when inlined)
/// and vectorises without run-time overlap checks.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn segment_loop<L: LineLaws>(
    laws: &L,
    n_used: usize,
    xa: &[f64],
    ya: &[f64],
    za: &[f64],
    xb: &[f64],
    yb: &[f64],
    zb: &[f64],
    vxa: &[f64],
    vya: &[f64],
    vza: &[f64],
    vxb: &[f64],
    vyb: &[f64],
    vzb: &[f64],
    dx: &mut [f64],
    dy: &mut [f64],
    dz: &mut [f64],
    fx: &mut [f64],
    fy: &mut [f64],
    fz: &mut [f64],
    strain_limit: f64,
) -> bool {
    let n = dx.len();
    let (xa, ya, za, xb, yb, zb) = (&xa[..n], &ya[..n], &za[..n], &xb[..n], &yb[..n], &zb[..n]);
    let (vxa, vya, vza) = (&vxa[..n], &vya[..n], &vza[..n]);
    let (vxb, vyb, vzb) = (&vxb[..n], &vyb[..n], &vzb[..n]);
    let (dy, dz, fx, fy, fz) = (
        &mut dy[..n],
        &mut dz[..n],
        &mut fx[..n],
        &mut fy[..n],
        &mut fz[..n],
    );
    let mut healthy = true;
    for j in 0..n {
        let seg = laws.seg(j).evaluate(
            Vec3::new(xa[j], ya[j], za[j]),
            Vec3::new(xb[j], yb[j], zb[j]),
            Vec3::new(vxb[j] - vxa[j], vyb[j] - vya[j], vzb[j] - vza[j]),
        );
        // False for NaN; the padding segments `j >= n_used` are not checked.
        healthy &= (seg.strain <= strain_limit) | (j >= n_used);
        (dx[j], dy[j], dz[j]) = (seg.d.x, seg.d.y, seg.d.z);
        (fx[j], fy[j], fz[j]) = (seg.force.x, seg.force.y, seg.force.z);
    }
    healthy
}

/// Pass 2 over the free nodes: [`node_loop`] with its arrays as separate arguments.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn node_pass<L: LineLaws>(
    laws: &L,
    m_used: usize,
    fa: In,
    fb: In,
    da: In,
    db: In,
    u: In,
    z: &[f64],
    acc: Out,
) {
    node_loop(
        laws, m_used, fa.0, fa.1, fa.2, fb.0, fb.1, fb.2, da.0, da.1, da.2, db.0, db.1, db.2, u.0,
        u.1, u.2, z, acc.0, acc.1, acc.2,
    )
}

/// Pass 2 over the free nodes `i = k + 1`: the segment after the node (force `f*a[k]` on it,
/// vector `d*a`), the one before (force `f*b` on its first node, vector `d*b`), the node's
/// velocity `u*` and height `z`; the acceleration into `a*` (arrays as in [`segment_loop`]).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn node_loop<L: LineLaws>(
    laws: &L,
    m_used: usize,
    fxa: &[f64],
    fya: &[f64],
    fza: &[f64],
    fxb: &[f64],
    fyb: &[f64],
    fzb: &[f64],
    dxa: &[f64],
    dya: &[f64],
    dza: &[f64],
    dxb: &[f64],
    dyb: &[f64],
    dzb: &[f64],
    ux: &[f64],
    uy: &[f64],
    uz: &[f64],
    z: &[f64],
    ax: &mut [f64],
    ay: &mut [f64],
    az: &mut [f64],
) {
    let m = ax.len();
    let (fxa, fya, fza, fxb, fyb, fzb) = (
        &fxa[..m],
        &fya[..m],
        &fza[..m],
        &fxb[..m],
        &fyb[..m],
        &fzb[..m],
    );
    let (dxa, dya, dza, dxb, dyb, dzb) = (
        &dxa[..m],
        &dya[..m],
        &dza[..m],
        &dxb[..m],
        &dyb[..m],
        &dzb[..m],
    );
    let (ux, uy, uz, z, ay, az) = (
        &ux[..m],
        &uy[..m],
        &uz[..m],
        &z[..m],
        &mut ay[..m],
        &mut az[..m],
    );
    for k in 0..m {
        let a = laws.node(k + 1).acceleration(
            Vec3::new(fxa[k], fya[k], fza[k]),
            Vec3::new(fxb[k], fyb[k], fzb[k]),
            Vec3::new(dxa[k], dya[k], dza[k]),
            Vec3::new(dxb[k], dyb[k], dzb[k]),
            Vec3::new(ux[k], uy[k], uz[k]),
            z[k],
        );
        // The padding nodes `k >= m_used` (the fairlead and beyond) do not move.
        let a = if k < m_used { a } else { Vec3::zeros() };
        (ax[k], ay[k], az[k]) = (a.x, a.y, a.z);
    }
}

/// Pass 3 over the free nodes: `v += dt a`, then `r += dt v`; whether every squared speed is
/// at most `speed2_limit` (false for a NaN). Arrays as in [`segment_loop`].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn update_loop(
    m_used: usize,
    ax: &[f64],
    ay: &[f64],
    az: &[f64],
    vx: &mut [f64],
    vy: &mut [f64],
    vz: &mut [f64],
    x: &mut [f64],
    y: &mut [f64],
    z: &mut [f64],
    dt: f64,
    speed2_limit: f64,
) -> bool {
    let m = ax.len();
    let (ay, az, vx, vy, vz) = (&ay[..m], &az[..m], &mut vx[..m], &mut vy[..m], &mut vz[..m]);
    let (x, y, z) = (&mut x[..m], &mut y[..m], &mut z[..m]);
    let mut healthy = true;
    for k in 0..m {
        let mut v = Vec3::new(vx[k], vy[k], vz[k]);
        v += Vec3::new(ax[k], ay[k], az[k]) * dt;
        // False for NaN; the padding nodes `k >= m_used` are not checked.
        healthy &= (v.dot(&v) <= speed2_limit) | (k >= m_used);
        let r = Vec3::new(x[k], y[k], z[k]) + v * dt;
        (vx[k], vy[k], vz[k]) = (v.x, v.y, v.z);
        (x[k], y[k], z[k]) = (r.x, r.y, r.z);
    }
    healthy
}

/// One step of `dt` [s] of the free nodes (module docs), the fairlead node as stored: `None`
/// when every strain is at most `strain_limit` [-] and every free node's squared speed at most
/// `speed2_limit` [m2/s2], else the exact largest strain (before the update) and speed
/// (after it), as passes 1 and 3 computed them.
#[inline(always)]
fn step_kernel<L: LineLaws, const W: usize>(
    laws: &L,
    pos: &mut Nodes,
    vel: &mut Nodes,
    s: &mut Scratch,
    dt: f64,
    strain_limit: f64,
    speed2_limit: f64,
) -> Option<StepHealth> {
    let m = s.seg_d.len() - 1;
    let ms = m.div_ceil(W) * W;
    let mut healthy = accelerations::<L, W>(laws, pos, vel, s, strain_limit);
    let (a, v, p) = (&s.acc, &mut *vel, &mut *pos);
    healthy &= update_loop(
        m,
        &a.x[1..=ms],
        &a.y[1..=ms],
        &a.z[1..=ms],
        &mut v.x[1..=ms],
        &mut v.y[1..=ms],
        &mut v.z[1..=ms],
        &mut p.x[1..=ms],
        &mut p.y[1..=ms],
        &mut p.z[1..=ms],
        dt,
        speed2_limit,
    );
    if healthy {
        None
    } else {
        Some(health(laws, vel, &s.seg_d))
    }
}

/// The largest strain of the segments `seg_d` and the largest speed of the free nodes of
/// `vel` (the unhealthy step's report).
#[inline(never)]
fn health<L: LineLaws>(laws: &L, vel: &Nodes, seg_d: &Nodes) -> StepHealth {
    let n = seg_d.len();
    let max_strain = seg_d
        .iter()
        .enumerate()
        .map(|(j, d)| laws.seg(j).strain(d.norm()))
        .fold(f64::NEG_INFINITY, nan_max);
    let max_v2 = (1..n)
        .map(|i| {
            let v = vel.get(i);
            v.dot(&v)
        })
        .fold(0.0, nan_max);
    StepHealth {
        max_strain,
        max_speed: max_v2.sqrt(),
    }
}

/// The chunk width of the portable path (SSE2: two registers of two lanes).
const PORTABLE_LANES: usize = 4;
/// The chunk width of the AVX2 path (one register of four lanes).
const AVX2_LANES: usize = 4;
/// The chunk width of the AVX-512 path (one register of eight lanes).
const AVX512_LANES: usize = 8;

/// [`step_kernel`] compiled for the baseline instruction set.
#[inline(never)]
fn step_portable<L: LineLaws>(
    laws: &L,
    pos: &mut Nodes,
    vel: &mut Nodes,
    s: &mut Scratch,
    dt: f64,
    strain_limit: f64,
    speed2_limit: f64,
) -> Option<StepHealth> {
    step_kernel::<L, PORTABLE_LANES>(laws, pos, vel, s, dt, strain_limit, speed2_limit)
}

/// [`step_kernel`] compiled for AVX2 and FMA (and the portable clone where they are missing).
#[multiversion(targets("x86_64+avx2+fma"), dispatcher = "direct")]
fn step_avx2<L: LineLaws>(
    laws: &L,
    pos: &mut Nodes,
    vel: &mut Nodes,
    s: &mut Scratch,
    dt: f64,
    strain_limit: f64,
    speed2_limit: f64,
) -> Option<StepHealth> {
    step_kernel::<L, AVX2_LANES>(laws, pos, vel, s, dt, strain_limit, speed2_limit)
}

/// [`step_kernel`] compiled for AVX-512 (F, VL) with AVX2 and FMA (and the portable clone
/// where they are missing).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma"), dispatcher = "direct")]
fn step_avx512<L: LineLaws>(
    laws: &L,
    pos: &mut Nodes,
    vel: &mut Nodes,
    s: &mut Scratch,
    dt: f64,
    strain_limit: f64,
    speed2_limit: f64,
) -> Option<StepHealth> {
    step_kernel::<L, AVX512_LANES>(laws, pos, vel, s, dt, strain_limit, speed2_limit)
}

/// One step of the free nodes of a line of `s.seg_d.len()` segments on the path `isa`:
/// [`step_kernel`].
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn step<L: LineLaws>(
    isa: Isa,
    laws: &L,
    pos: &mut Nodes,
    vel: &mut Nodes,
    s: &mut Scratch,
    dt: f64,
    strain_limit: f64,
    speed2_limit: f64,
) -> Option<StepHealth> {
    match isa {
        Isa::Portable => step_portable(laws, pos, vel, s, dt, strain_limit, speed2_limit),
        Isa::Avx2Fma => step_avx2(laws, pos, vel, s, dt, strain_limit, speed2_limit),
        Isa::Avx512 => step_avx512(laws, pos, vel, s, dt, strain_limit, speed2_limit),
    }
}
