//! Dump the line-frame records of a spread's first distinct line, for offline experiments on
//! the line model's regressors (tools/experiments/line_terms.py, docs/validation.md):
//!
//! ```text
//! cargo run --release --example line_records -- examples/spread8.json OUT_DIR
//! ```
//!
//! writes `OUT_DIR/id.csv`, the identification record of `mooring identify` (default
//! experiment), and `OUT_DIR/val<i>.csv` for the system's first two lines alone under the
//! validation motion of `mooring predict` (each line of a spread moves independently of the
//! others, so a one-line system is that line of the spread). Columns `t,x,u,au,w,aw,R,T,V,Rqs,Vqs`:
//! the line frame's offset [m], in-line and transverse velocity [m/s] and acceleration
//! [m/s2], the lumped-mass force split into in-line `R`, transverse `T` and vertical `V` [N],
//! and the catenary's `R_qs(x)`, `V_qs(x)` [N].

use mooring_fmu::identification::memory::quasistatic::{Quantity, QuasiStatic};
use mooring_fmu::identification::spread::frame::LineFrame;
use mooring_fmu::identification::spread::identify::{line_record, LineSetup};
use mooring_fmu::identification::spread::lines::DistinctLines;
use mooring_fmu::identification::spread::record::simulate_motion;
use mooring_fmu::identification::spread::validate::{validation_motion, VALIDATION_RAMP};
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::physics::kinematics::BodyPoint;
use mooring_fmu::physics::vector::Vec3;
use std::io::Write;

/// The validation window after the ramp and the sample interval of `mooring predict` [s].
const WINDOW: f64 = 800.0;
const DT: f64 = 0.05;

/// Half-width of the tabulated offsets [m] (the default experiment reaches 26 m).
const TABLE: f64 = 30.0;

type Row = [f64; 11];

fn write(path: &str, rows: &[Row]) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, "t,x,u,au,w,aw,R,T,V,Rqs,Vqs")?;
    for r in rows {
        let s: Vec<String> = r.iter().map(|v| v.to_string()).collect();
        writeln!(f, "{}", s.join(","))?;
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, system, out] = &args[..] else {
        return Err("usage: line_records SYSTEM.json OUT_DIR".into());
    };
    let cfg = SystemConfig::from_file(system)?;
    let class = &DistinctLines::of(&cfg).models[0];
    let (lo, hi) = (-TABLE, TABLE);
    let hq = QuasiStatic::build_quantity(&class.canonical, Quantity::Reaction, lo, hi)?;
    let vq = QuasiStatic::build_quantity(&class.canonical, Quantity::Vertical, lo, hi)?;
    let row = |t: f64, f: &LineFrame, (r, tr, v): (f64, f64, f64)| -> Result<Row, String> {
        Ok([
            t,
            f.x,
            f.u,
            f.au,
            f.w,
            f.aw,
            r,
            tr,
            v,
            hq.eval(f.x)?,
            vq.eval(f.x)?,
        ])
    };
    let rec = line_record(class, &LineSetup::default(), &|_| {})?;
    let mut rows = Vec::new();
    for k in 0..rec.inline.t.len() {
        let (a, b) = (&rec.inline.surge[k], &rec.transverse.surge[k]);
        let f = LineFrame {
            e: [1.0, 0.0],
            x: a.x,
            u: a.v,
            au: a.a,
            w: b.v,
            aw: b.a,
        };
        let forces = (rec.inline.r[k], rec.transverse.r[k], rec.vertical[k]);
        rows.push(row(rec.inline.t[k], &f, forces)?);
    }
    std::fs::create_dir_all(out)?;
    write(&format!("{out}/id.csv"), &rows)?;
    let motion = validation_motion();
    for i in 0..cfg.lines.len().min(2) {
        let mut one = cfg.clone();
        one.lines = vec![cfg.lines[i].clone()];
        let r = simulate_motion(&one, &motion, VALIDATION_RAMP + WINDOW, DT, &|_| {})?;
        let body = BodyPoint(Vec3::from(cfg.lines[i].fairlead));
        let mut rows = Vec::new();
        for ((t, m), l) in r.t.iter().zip(&r.motion).zip(&r.loads) {
            let k = m.rigid_map(Vec3::from(cfg.reference_point())).point(body);
            let f = LineFrame::new(cfg.lines[i].anchor, class.span, &k)
                .ok_or("the fairlead passed over the anchor")?;
            rows.push(row(*t, &f, f.split(Vec3::new(l.fx, l.fy, l.fz)))?);
        }
        write(&format!("{out}/val{i}.csv"), &rows)?;
    }
    Ok(())
}
