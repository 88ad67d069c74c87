//! `mooring report`: the paper's study on the three example systems (see
//! [`mooring_cli::report`]): figures, `index.md`, `index.html` and `results.json`.
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use mooring_cli::report::{self, Progress, Settings};
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Output directory (created); receives index.md, index.html, results.json, figures/.
    #[arg(long, default_value = "report")]
    out: PathBuf,
    /// Smoke test: 200 s records after the ramp, 10 segments per line.
    #[arg(long)]
    quick: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
}

/// A progress bar on standard error, hidden when it is not a terminal.
struct Bar(ProgressBar);

impl Progress for Bar {
    fn set_total(&self, total: u64) {
        self.0.set_length(total);
    }
    fn advance(&self, amount: u64) {
        self.0.inc(amount);
    }
}

pub fn run(a: Args) -> Result<()> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = a.jobs {
        if n == 0 || n > 1024 {
            bail!("--jobs must be between 1 and 1024, got {n}");
        }
        pool = pool.num_threads(n);
    }
    let pool = pool.build().context("cannot start the worker threads")?;
    let settings = if a.quick {
        Settings::quick()
    } else {
        Settings::full()
    };
    let bar = if std::io::stderr().is_terminal() {
        let b = ProgressBar::new(0);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {percent:>3}% {elapsed} elapsed, ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    let started = std::time::Instant::now();
    let progress = Bar(bar);
    let rep = pool.install(|| report::generate(&settings, &a.out, &progress))?;
    progress.0.finish_and_clear();
    eprintln!(
        "report: {} cases, {} lumped-mass simulations, {:.1} s; wrote {}",
        rep.cases.len(),
        rep.simulations,
        started.elapsed().as_secs_f64(),
        a.out.join("index.html").display()
    );
    Ok(())
}
