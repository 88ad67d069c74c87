//! The CLI on malformed input files: every system configuration, motion CSV, data CSV and
//! coefficient file that cannot be used gets a message naming the file and the problem and a
//! non-zero exit status, never a panic ("panicked" must not appear on stderr), in bounded
//! time (30 s) and memory (each run under a 2 GiB address-space limit).
//!
//! Subcommands covered: `static --system`, `simulate --system --motion`,
//! `identify --system --data`, `predict --coefficients --motion [--system]`; a subcommand
//! missing from the binary is reported and skipped.
use std::ffi::OsStr;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::{root, BIN};
const MEMORY_LIMIT: u64 = 2 << 30;
const TIME_LIMIT: Duration = Duration::from_secs(30);

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
    elapsed: Duration,
    timed_out: bool,
}

fn mooring(args: &[&std::ffi::OsStr]) -> Run {
    mooring_within(args, TIME_LIMIT)
}

/// [`mooring`] killed after `limit`.
fn mooring_within(args: &[&std::ffi::OsStr], limit: Duration) -> Run {
    let t = Instant::now();
    let mut cmd = Command::new(BIN);
    cmd.args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    cmd.env("RUST_BACKTRACE", "1");
    // SAFETY: only async-signal-safe setrlimit between fork and exec.
    unsafe {
        cmd.pre_exec(|| {
            let lim = libc::rlimit {
                rlim_cur: MEMORY_LIMIT,
                rlim_max: MEMORY_LIMIT,
            };
            libc::setrlimit(libc::RLIMIT_AS, &lim);
            Ok(())
        });
    }
    let mut child = cmd.spawn().expect("cannot run the mooring binary");
    // Drain the pipes on threads so that a chatty child cannot block.
    let mut so = child.stdout.take().unwrap();
    let mut se = child.stderr.take().unwrap();
    let ho = std::thread::spawn(move || {
        let mut s = Vec::new();
        std::io::Read::read_to_end(&mut so, &mut s).ok();
        s
    });
    let he = std::thread::spawn(move || {
        let mut s = Vec::new();
        std::io::Read::read_to_end(&mut se, &mut s).ok();
        s
    });
    let mut timed_out = false;
    let status = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        if t.elapsed() > limit {
            timed_out = true;
            let _ = child.kill();
            break child.wait().unwrap();
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    Run {
        code: status.code(),
        stdout: String::from_utf8_lossy(&ho.join().unwrap()).into_owned(),
        stderr: String::from_utf8_lossy(&he.join().unwrap()).into_owned(),
        elapsed: t.elapsed(),
        timed_out,
    }
}

fn os<S: AsRef<std::ffi::OsStr> + ?Sized>(s: &S) -> &std::ffi::OsStr {
    s.as_ref()
}

fn has_subcommand(name: &str) -> bool {
    let r = mooring(&[os(name), os("--help")]);
    r.code == Some(0)
}

/// What a case requires of the message, beyond exit != 0 and no panic.
#[derive(Clone, Copy, PartialEq)]
enum Expect {
    /// The message names the file (its path or file name).
    NamesFile,
    /// A model-range problem: a message, but it need not name the file.
    Message,
}

struct Checker {
    failures: Vec<String>,
    cases: usize,
}

impl Checker {
    fn new() -> Checker {
        Checker {
            failures: vec![],
            cases: 0,
        }
    }

    /// One `mooring` run per case: `args` (the subcommand first, then the good files) plus
    /// `flag <the case's file>`, each checked as [`Checker::check`] does.
    fn each(&mut self, cases: Vec<(String, PathBuf, Expect)>, args: &[&OsStr], flag: &str) {
        for (name, file, expect) in cases {
            let mut all = args.to_vec();
            all.extend([os(flag), os(&file)]);
            let r = mooring(&all);
            let label = format!("{} {flag} {name}", args[0].to_string_lossy());
            self.check(&label, &file, expect, &r);
        }
    }

    fn check(&mut self, label: &str, file: &Path, expect: Expect, r: &Run) {
        self.cases += 1;
        let name = file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let first = r
            .stderr
            .lines()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("")
            .to_string();
        let short: String = first.chars().take(220).collect();
        eprintln!(
            "{label}: exit {:?} in {:.0} ms: {short}",
            r.code,
            r.elapsed.as_secs_f64() * 1e3
        );
        let mut bad = vec![];
        if r.timed_out {
            bad.push(format!("no answer within {TIME_LIMIT:?}"));
        }
        if r.code == Some(0) {
            bad.push("exit status 0".into());
        }
        if r.code.is_none() && !r.timed_out {
            bad.push("killed by a signal (abort? out of memory?)".into());
        }
        if r.stderr.contains("panicked") {
            bad.push("panic on stderr".into());
        }
        if r.stderr.trim().is_empty() {
            bad.push("no message".into());
        }
        // A number in a message is readable: 1e300 is `1e300`, not three hundred digits.
        if r.stderr.contains(&"0".repeat(40)) {
            bad.push("a number in the message is printed with 40 or more zeros".into());
        }
        if expect == Expect::NamesFile && !r.stderr.contains(&name) {
            bad.push(format!("the message does not name the file `{name}`"));
        }
        if !bad.is_empty() {
            let tail: Vec<&str> = r.stderr.lines().take(4).collect();
            self.failures.push(format!(
                "{label}: {}\n      stderr: {}\n      stdout: {}",
                bad.join("; "),
                tail.join(" | "),
                r.stdout.chars().take(200).collect::<String>()
            ));
        }
    }

    fn finish(self, what: &str) {
        eprintln!(
            "{what}: {} cases, {} failed",
            self.cases,
            self.failures.len()
        );
        assert!(
            self.failures.is_empty(),
            "{what}: {} of {} cases failed:\n  {}",
            self.failures.len(),
            self.cases,
            self.failures.join("\n  ")
        );
    }
}

fn good_system() -> PathBuf {
    root().join("examples/slack.json")
}

fn nested(n: usize) -> Vec<u8> {
    let mut s = vec![b'['; n];
    s.extend(std::iter::repeat_n(b']', n));
    s
}

fn json_edit(src: &[u8], pointer: &str, value: serde_json::Value) -> Vec<u8> {
    let mut v: serde_json::Value = serde_json::from_slice(src).unwrap();
    *v.pointer_mut(pointer)
        .unwrap_or_else(|| panic!("no {pointer}")) = value;
    serde_json::to_vec_pretty(&v).unwrap()
}

/// Malformed system configurations: (name, bytes or None for a special file, expectation).
fn bad_systems(dir: &Path) -> Vec<(String, PathBuf, Expect)> {
    use serde_json::json;
    let good = std::fs::read(good_system()).unwrap();
    let mut v: Vec<(&str, Vec<u8>, Expect)> = vec![
        ("empty", vec![], Expect::NamesFile),
        (
            "truncated",
            good[..good.len() / 2].to_vec(),
            Expect::NamesFile,
        ),
        ("not_json", b"hello, world\n".to_vec(), Expect::NamesFile),
        (
            "not_utf8",
            vec![0xff, 0xfe, b'{', 0x80, b'}'],
            Expect::NamesFile,
        ),
        ("json_null", b"null".to_vec(), Expect::NamesFile),
        (
            "trailing_garbage",
            {
                let mut g = good.clone();
                g.extend(b"\n{\"lines\": []} this is not JSON");
                g
            },
            Expect::NamesFile,
        ),
        ("nested_100000", nested(100_000), Expect::NamesFile),
        (
            "segments_string",
            json_edit(&good, "/lines/0/segments", json!("twenty")),
            Expect::NamesFile,
        ),
        (
            "segments_zero",
            json_edit(&good, "/lines/0/segments", json!(0)),
            Expect::NamesFile,
        ),
        (
            "segments_1e9",
            json_edit(&good, "/lines/0/segments", json!(1_000_000_000u64)),
            Expect::NamesFile,
        ),
        (
            "length_negative",
            json_edit(&good, "/lines/0/length", json!(-1200.0)),
            Expect::NamesFile,
        ),
        (
            "length_1e300",
            json_edit(&good, "/lines/0/length", json!(1e300)),
            Expect::NamesFile,
        ),
        (
            "depth_1e300",
            json_edit(&good, "/environment/water_depth", json!(1e300)),
            Expect::NamesFile,
        ),
        (
            "depth_zero",
            json_edit(&good, "/environment/water_depth", json!(0.0)),
            Expect::NamesFile,
        ),
        (
            "number_1e999",
            String::from_utf8(good.clone())
                .unwrap()
                .replacen("400.0", "1e999", 1)
                .into_bytes(),
            Expect::NamesFile,
        ),
        (
            "no_lines",
            json_edit(&good, "/lines", json!([])),
            Expect::NamesFile,
        ),
        (
            "unknown_line_type",
            json_edit(&good, "/lines/0/line_type", json!("rope_from_nowhere")),
            Expect::NamesFile,
        ),
        (
            "unknown_field",
            {
                let mut x: serde_json::Value = serde_json::from_slice(&good).unwrap();
                x["colour"] = json!("red");
                serde_json::to_vec(&x).unwrap()
            },
            Expect::NamesFile,
        ),
    ];
    let mut out: Vec<(String, PathBuf, Expect)> = v
        .drain(..)
        .map(|(n, b, e)| {
            let p = dir.join(format!("system_{n}.json"));
            std::fs::write(&p, b).unwrap();
            (n.to_string(), p, e)
        })
        .collect();
    out.push((
        "missing".into(),
        dir.join("system_missing.json"),
        Expect::NamesFile,
    ));
    let d = dir.join("system_directory.json");
    std::fs::create_dir_all(&d).unwrap();
    out.push(("directory".into(), d, Expect::NamesFile));
    out.push(dev_zero(dir, "system_dev_zero.json"));
    out
}

/// A file name that is a symbolic link to `/dev/zero` (endless zeros: must be refused, not
/// read until the memory is full).
fn dev_zero(dir: &Path, name: &str) -> (String, PathBuf, Expect) {
    let z = dir.join(name);
    let _ = std::fs::remove_file(&z);
    std::os::unix::fs::symlink("/dev/zero", &z).unwrap();
    ("dev_zero".into(), z, Expect::NamesFile)
}

/// A good motion file: 2 s of a gentle surge at 0.1 s.
fn good_motion(dir: &Path) -> PathBuf {
    let mut s = String::from("t,x,v,a\n");
    for k in 0..=20 {
        let t = k as f64 * 0.1;
        let w: f64 = 0.6;
        s += &format!(
            "{t},{},{},{}\n",
            (w * t).sin(),
            w * (w * t).cos(),
            -w * w * (w * t).sin()
        );
    }
    let p = dir.join("motion_good.csv");
    std::fs::write(&p, s).unwrap();
    p
}

fn bad_motions(dir: &Path) -> Vec<(String, PathBuf, Expect)> {
    let cases: Vec<(&str, String, Expect)> = vec![
        ("empty", String::new(), Expect::NamesFile),
        ("header_only", "t,x,v,a\n".into(), Expect::NamesFile),
        (
            "wrong_header",
            "a,b,c\n0,0,0\n0.1,0,0\n".into(),
            Expect::NamesFile,
        ),
        (
            "missing_column_v",
            "t,x\n0,0\n0.1,0\n".into(),
            Expect::NamesFile,
        ),
        (
            "repeated_column",
            "t,x,x,v\n0,0,0,0\n0.1,0,0,0\n".into(),
            Expect::NamesFile,
        ),
        (
            "not_a_number",
            "t,x,v\n0,0,0\n0.1,zero,0\n".into(),
            Expect::NamesFile,
        ),
        ("nan", "t,x,v\n0,0,0\n0.1,NaN,0\n".into(), Expect::NamesFile),
        ("inf", "t,x,v\n0,0,0\n0.1,inf,0\n".into(), Expect::NamesFile),
        (
            "time_decreasing",
            "t,x,v\n0,0,0\n0.2,0,0\n0.1,0,0\n".into(),
            Expect::NamesFile,
        ),
        (
            "time_repeated",
            "t,x,v\n0,0,0\n0,0,0\n".into(),
            Expect::NamesFile,
        ),
        (
            "short_row",
            "t,x,v\n0,0,0\n0.1,0\n".into(),
            Expect::NamesFile,
        ),
        (
            "long_row",
            "t,x,v\n0,0,0\n0.1,0,0,7\n".into(),
            Expect::NamesFile,
        ),
        (
            "binary",
            "\u{0}\u{1}\u{2}garbage\u{7f}".into(),
            Expect::NamesFile,
        ),
        // The model cannot follow: a message (it need not name the motion file).
        (
            "offset_500m",
            "t,x,v\n0,500,0\n0.1,500,0\n".into(),
            Expect::Message,
        ),
        (
            "velocity_1e6",
            "t,x,v\n0,0,0\n0.1,0,1e6\n0.2,0,1e6\n".into(),
            Expect::Message,
        ),
        (
            "huge_values",
            "t,x,v,a\n0,1e300,1e300,1e300\n0.1,1e300,1e300,1e300\n".into(),
            Expect::Message,
        ),
    ];
    let mut out: Vec<(String, PathBuf, Expect)> = cases
        .into_iter()
        .map(|(n, s, e)| {
            let p = dir.join(format!("motion_{n}.csv"));
            std::fs::write(&p, s).unwrap();
            (n.to_string(), p, e)
        })
        .collect();
    let nb = dir.join("motion_not_utf8.csv");
    std::fs::write(&nb, [b't', b',', b'x', 0xff, b'\n']).unwrap();
    out.push(("not_utf8".into(), nb, Expect::NamesFile));
    out.push((
        "missing".into(),
        dir.join("motion_missing.csv"),
        Expect::NamesFile,
    ));
    out.push(dev_zero(dir, "motion_dev_zero.csv"));
    out
}

/// A `t,x,v,a,R` record of a known polynomial (for identify --data and good coefficients).
fn data_csv(n: usize) -> String {
    let mut s = String::from("t,x,v,a,R\n");
    for k in 0..n {
        let t = k as f64 * 0.1;
        let x = 3.0 * (0.31 * t).sin() + 1.0 * (1.7 * t).sin();
        let v = 0.93 * (0.31 * t).cos() + 1.7 * (1.7 * t).cos();
        let a = -0.2883 * (0.31 * t).sin() - 2.89 * (1.7 * t).sin();
        let r = 1.2e5 * x + 300.0 * x * x * x + 2e4 * v + 5e3 * a;
        s += &format!("{t},{x},{v},{a},{r}\n");
    }
    s
}

/// `csv` with field `col` of line `line` (0 is the header) replaced, or removed (`None`).
fn edit_field(csv: &str, line: usize, col: usize, value: Option<&str>) -> String {
    let mut lines: Vec<String> = csv.lines().map(str::to_string).collect();
    let mut f: Vec<String> = lines[line].split(',').map(str::to_string).collect();
    match value {
        Some(v) => f[col] = v.to_string(),
        None => {
            f.remove(col);
        }
    }
    lines[line] = f.join(",");
    lines.join("\n") + "\n"
}

fn bad_data(dir: &Path) -> Vec<(String, PathBuf, Expect)> {
    let mut constant = String::from("t,x,v,a,R\n");
    for k in 0..200 {
        constant += &format!("{},0,0,0,0\n", k as f64 * 0.1);
    }
    let good = data_csv(400);
    let cases: Vec<(&str, String, Expect)> = vec![
        ("empty", String::new(), Expect::NamesFile),
        ("header_only", "t,x,v,a,R\n".into(), Expect::NamesFile),
        (
            "missing_r",
            "t,x,v,a\n0,0,0,0\n0.1,0,0,0\n".into(),
            Expect::NamesFile,
        ),
        (
            "not_a_number",
            edit_field(&good, 2, 1, Some("zero")),
            Expect::NamesFile,
        ),
        (
            "nan",
            edit_field(&good, 2, 1, Some("NaN")),
            Expect::NamesFile,
        ),
        (
            "inf_r",
            edit_field(&good, 3, 4, Some("inf")),
            Expect::NamesFile,
        ),
        (
            "short_row",
            edit_field(&good, 2, 4, None),
            Expect::NamesFile,
        ),
        (
            "three_rows",
            "t,x,v,a,R\n0,0,0,0,0\n0.1,1,1,1,1\n0.2,2,1,0,3\n".into(),
            Expect::Message,
        ),
        ("all_zero", constant, Expect::Message),
    ];
    let mut out: Vec<(String, PathBuf, Expect)> = cases
        .into_iter()
        .map(|(n, s, e)| {
            let p = dir.join(format!("data_{n}.csv"));
            std::fs::write(&p, s).unwrap();
            (n.to_string(), p, e)
        })
        .collect();
    out.push((
        "missing".into(),
        dir.join("data_missing.csv"),
        Expect::NamesFile,
    ));
    out.push(dev_zero(dir, "data_dev_zero.csv"));
    out
}

/// Every input file of the CLI given as a named pipe is refused at once with the reason: opening
/// one for reading would block until a writer comes (`mooring static --system fifo.json` hung).
/// Each run is killed after 5 s, so a regression fails instead of hanging.
#[test]
fn a_named_pipe_is_refused_at_once() {
    let tmp = tempfile::tempdir().unwrap();
    let fifo = tmp.path().join("fifo.json");
    let c = std::ffi::CString::new(fifo.as_os_str().as_encoded_bytes()).unwrap();
    // SAFETY: `c` is a valid NUL-terminated path that outlives the call.
    assert_eq!(
        unsafe { libc::mkfifo(c.as_ptr(), 0o600) },
        0,
        "mkfifo failed"
    );
    let (system, motion) = (good_system(), good_motion(tmp.path()));
    let out = tmp.path().join("out.csv");
    let cases: [&[&OsStr]; 5] = [
        &[os("static"), os("--system"), os(&fifo)],
        &[
            os("simulate"),
            os("--system"),
            os(&system),
            os("--motion"),
            os(&fifo),
        ],
        &[
            os("identify"),
            os("--system"),
            os(&system),
            os("--data"),
            os(&fifo),
            os("-o"),
            os(&out),
        ],
        &[
            os("predict"),
            os("--coefficients"),
            os(&fifo),
            os("--motion"),
            os(&motion),
        ],
        &[os("import-moordyn"), os(&fifo)],
    ];
    for args in cases {
        let r = mooring_within(args, Duration::from_secs(5));
        let label = args[0].to_string_lossy();
        assert!(!r.timed_out, "{label}: blocked on the named pipe");
        assert_ne!(r.code, Some(0), "{label}: exit 0");
        assert!(
            r.stderr.contains("fifo.json")
                && r.stderr.contains("is a named pipe, not a regular file"),
            "{label}: {}",
            r.stderr
        );
    }
    assert!(!out.exists(), "an output was written");
}

/// Good coefficients: `identify --data` of the polynomial record, else the FMU's.
fn good_coefficients(dir: &Path) -> Option<PathBuf> {
    let data = dir.join("data_good.csv");
    std::fs::write(&data, data_csv(600)).unwrap();
    let out = dir.join("coefficients_good.json");
    if has_subcommand("identify") {
        let r = mooring(&[
            os("identify"),
            os("--system"),
            os(&good_system()),
            os("--data"),
            os(&data),
            os("-o"),
            os(&out),
        ]);
        if r.code == Some(0) && out.exists() {
            return Some(out);
        }
        eprintln!("identify --data of a good record failed: {}", r.stderr);
    }
    None
}

fn bad_coefficients(dir: &Path, good: &Path) -> Vec<(String, PathBuf, Expect)> {
    use serde_json::json;
    let g = std::fs::read(good).unwrap();
    let map = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v: serde_json::Value = serde_json::from_slice(&g).unwrap();
        f(&mut v);
        serde_json::to_vec_pretty(&v).unwrap()
    };
    let cases: Vec<(&str, Vec<u8>)> = vec![
        ("empty", vec![]),
        ("truncated", g[..g.len() / 2].to_vec()),
        ("not_utf8", vec![0xff, 0xfe, b'{', 0x80, b'}']),
        ("nested_100000", nested(100_000)),
        ("wrong_version", json_edit(&g, "/version", json!(99))),
        (
            "wrong_format",
            json_edit(&g, "/format", json!("someone-else/v1")),
        ),
        (
            "length_mismatch",
            map(&|v| {
                v["coefficients"].as_array_mut().unwrap().pop();
            }),
        ),
        ("even_term", map(&|v| v["terms"][0] = json!([2, 0, 0]))),
        (
            "huge_exponent",
            map(&|v| v["terms"][0] = json!([4_000_000_001u64, 0, 0])),
        ),
        ("coefficient_1e999", {
            let s = String::from_utf8(map(&|v| v["coefficients"][0] = json!(1.0))).unwrap();
            let i = s.find("\"coefficients\"").unwrap();
            let j = i + s[i..].find("1.0").unwrap();
            format!("{}1e999{}", &s[..j], &s[j + 3..]).into_bytes()
        }),
        (
            "coefficient_string",
            map(&|v| v["coefficients"][0] = json!("big")),
        ),
        ("unknown_field", map(&|v| v["colour"] = json!("red"))),
        (
            "no_system",
            map(&|v| {
                v.as_object_mut().unwrap().remove("system");
            }),
        ),
    ];
    let mut out: Vec<(String, PathBuf, Expect)> = cases
        .into_iter()
        .map(|(n, b)| {
            let p = dir.join(format!("coefficients_{n}.json"));
            std::fs::write(&p, b).unwrap();
            (n.to_string(), p, Expect::NamesFile)
        })
        .collect();
    out.push((
        "missing".into(),
        dir.join("coefficients_missing.json"),
        Expect::NamesFile,
    ));
    out.push(dev_zero(dir, "coefficients_dev_zero.json"));
    out
}

#[test]
fn static_malformed_system() {
    let tmp = tempfile::tempdir().unwrap();
    let mut c = Checker::new();
    let out = tmp.path().join("out.csv");
    c.each(
        bad_systems(tmp.path()),
        &[os("static"), os("--points"), os("5"), os("-o"), os(&out)],
        "--system",
    );
    c.finish("static");
}

#[test]
fn simulate_malformed_inputs() {
    if !has_subcommand("simulate") {
        eprintln!("no `simulate` subcommand in this build: skipped");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let mut c = Checker::new();
    let out = tmp.path().join("out.csv");
    let motion = good_motion(tmp.path());
    let ok = mooring(&[
        os("simulate"),
        os("--system"),
        os(&good_system()),
        os("--motion"),
        os(&motion),
        os("-o"),
        os(&out),
    ]);
    assert_eq!(
        ok.code,
        Some(0),
        "simulate of good files fails: {}",
        ok.stderr
    );
    c.each(
        bad_systems(tmp.path()),
        &[
            os("simulate"),
            os("--motion"),
            os(&motion),
            os("-o"),
            os(&out),
        ],
        "--system",
    );
    c.each(
        bad_motions(tmp.path()),
        &[
            os("simulate"),
            os("--system"),
            os(&good_system()),
            os("-o"),
            os(&out),
        ],
        "--motion",
    );
    c.finish("simulate");
}

#[test]
fn identify_malformed_data() {
    if !has_subcommand("identify") {
        eprintln!("no `identify` subcommand in this build: skipped");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let mut c = Checker::new();
    let out = tmp.path().join("coef.json");
    for (name, file, expect) in bad_data(tmp.path()) {
        let _ = std::fs::remove_file(&out);
        let r = mooring(&[
            os("identify"),
            os("--system"),
            os(&good_system()),
            os("--data"),
            os(&file),
            os("-o"),
            os(&out),
        ]);
        if r.code == Some(0) && expect == Expect::Message {
            // A degenerate record may be fitted, if the coefficients are finite.
            let text = std::fs::read_to_string(&out).unwrap_or_default();
            let v: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
            let finite = v["coefficients"]
                .as_array()
                .is_some_and(|a| a.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)));
            eprintln!("identify --data {name}: accepted (coefficients finite: {finite})");
            c.cases += 1;
            if !finite {
                c.failures.push(format!(
                    "identify --data {name}: exit 0 with non-finite coefficients"
                ));
            }
            continue;
        }
        c.check(&format!("identify --data {name}"), &file, expect, &r);
    }
    let data = tmp.path().join("data_good.csv");
    std::fs::write(&data, data_csv(600)).unwrap();
    c.each(
        bad_systems(tmp.path()),
        &[os("identify"), os("--data"), os(&data), os("-o"), os(&out)],
        "--system",
    );
    c.finish("identify");
}

#[test]
fn predict_malformed_inputs() {
    if !has_subcommand("predict") {
        eprintln!("no `predict` subcommand in this build: skipped");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let good =
        good_coefficients(tmp.path()).expect("no good coefficient file (identify --data failed)");
    let motion = good_motion(tmp.path());
    let out = tmp.path().join("out.csv");
    let ok = mooring(&[
        os("predict"),
        os("--coefficients"),
        os(&good),
        os("--motion"),
        os(&motion),
        os("-o"),
        os(&out),
    ]);
    assert_eq!(
        ok.code,
        Some(0),
        "predict of good files fails: {}",
        ok.stderr
    );
    let mut c = Checker::new();
    c.each(
        bad_coefficients(tmp.path(), &good),
        &[
            os("predict"),
            os("--motion"),
            os(&motion),
            os("-o"),
            os(&out),
        ],
        "--coefficients",
    );
    c.each(
        bad_motions(tmp.path()),
        &[
            os("predict"),
            os("--coefficients"),
            os(&good),
            os("-o"),
            os(&out),
        ],
        "--motion",
    );
    c.each(
        bad_systems(tmp.path()),
        &[
            os("predict"),
            os("--coefficients"),
            os(&good),
            os("--motion"),
            os(&motion),
            os("-o"),
            os(&out),
        ],
        "--system",
    );
    c.finish("predict");
}

/// `static --range` beyond the lines' reach is refused with the bound, not computed into a
/// catenary whose span is NaN (`--range 1e308`) or a line stretched past any model's limit.
#[test]
fn a_range_beyond_the_lines_reach_is_refused_with_the_largest_range() {
    let system = good_system();
    for range in ["1e308", "2000"] {
        let r = mooring(&[
            os("static"),
            os("--system"),
            os(&system),
            os("--range"),
            os(range),
        ]);
        assert_ne!(r.code, Some(0), "--range {range}: exit 0");
        assert!(!r.stderr.contains("NaN"), "--range {range}: {}", r.stderr);
        assert!(
            r.stderr.contains(&format!("--range {range} m"))
                && r.stderr.contains("beyond the")
                && r.stderr
                    .contains("the largest --range keeping every line within reach is"),
            "--range {range}: {}",
            r.stderr
        );
    }
    let r = mooring(&[
        os("static"),
        os("--system"),
        os(&system),
        os("--sweep"),
        os("yaw"),
        os("--range"),
        os("1e308"),
    ]);
    assert_ne!(r.code, Some(0), "yaw --range 1e308: exit 0");
    assert!(r.stderr.contains("at most half a turn"), "{}", r.stderr);
}

/// A time step below the smallest accepted (1 ns) is refused at its row with its value, for a
/// motion file and a data file; so is a rate that its estimate by differences makes infinite.
/// Before, `simulate` failed deep in the model with a Rust `Debug` dump of the motion.
#[test]
fn a_tiny_time_step_is_refused_at_its_row() {
    let tmp = tempfile::tempdir().unwrap();
    let motion = tmp.path().join("tiny_step.csv");
    std::fs::write(&motion, "t,x,y,psi\n0,0,0,0\n1e-300,1e10,0,0\n1,0,0,0\n").unwrap();
    let r = mooring(&[
        os("simulate"),
        os("--system"),
        os(&good_system()),
        os("--motion"),
        os(&motion),
    ]);
    assert_ne!(r.code, Some(0));
    assert!(
        r.stderr
            .contains("tiny_step.csv: line 3: time step 1e-300 s")
            && r.stderr.contains("below the smallest accepted, 1e-9 s"),
        "{}",
        r.stderr
    );
    assert!(!r.stderr.contains("VesselMotion {"), "{}", r.stderr);
    let data = tmp.path().join("tiny_data.csv");
    std::fs::write(
        &data,
        "t,x,v,a,R\n0,0,0,0,0\n1,0,0,0,0\n1.0000000000000002,0,0,0,0\n",
    )
    .unwrap();
    let r = mooring(&[
        os("identify"),
        os("--system"),
        os(&good_system()),
        os("--data"),
        os(&data),
        os("-o"),
        os(&tmp.path().join("c.json")),
    ]);
    assert_ne!(r.code, Some(0));
    assert!(
        r.stderr
            .contains("tiny_data.csv: line 4: time step 2.220446049250313e-16 s"),
        "{}",
        r.stderr
    );
    // A step that is accepted, but an estimated rate that overflows.
    let jump = tmp.path().join("jump.csv");
    std::fs::write(&jump, "t,x,y,psi\n0,0,0,0\n1e-9,1e300,0,0\n1,0,0,0\n").unwrap();
    let r = mooring(&[
        os("simulate"),
        os("--system"),
        os(&good_system()),
        os("--motion"),
        os(&jump),
    ]);
    assert_ne!(r.code, Some(0));
    assert!(
        r.stderr
            .contains("jump.csv: line 2: `vx` estimated from `x` by differences is not finite"),
        "{}",
        r.stderr
    );
}

/// A version-2 coefficient file whose identified range of `x`, `v` or `a` is zero is refused
/// when read, naming the field: it used to be accepted and silently turned the FMU's range
/// warning off for that input.
#[test]
fn a_zero_identified_range_is_refused_with_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data.csv");
    std::fs::write(&data, data_csv(600)).unwrap();
    let good = tmp.path().join("memory.json");
    let r = mooring(&[
        os("identify"),
        os("--model"),
        os("memory"),
        os("--data"),
        os(&data),
        os("-o"),
        os(&good),
    ]);
    assert_eq!(r.code, Some(0), "identify --model memory: {}", r.stderr);
    let motion = good_motion(tmp.path());
    // The file as written is accepted.
    let ok = mooring(&[
        os("predict"),
        os("--coefficients"),
        os(&good),
        os("--motion"),
        os(&motion),
        os("--system"),
        os(&good_system()),
    ]);
    assert_eq!(
        ok.code,
        Some(0),
        "predict of the memory file: {}",
        ok.stderr
    );
    let text = std::fs::read(&good).unwrap();
    for (k, name) in ["x", "v", "a"].iter().enumerate() {
        let mut v: serde_json::Value = serde_json::from_slice(&text).unwrap();
        v["identified_range"]["minimum"][k] = 0.0.into();
        v["identified_range"]["maximum"][k] = 0.0.into();
        let bad = tmp.path().join(format!("zero_{name}.json"));
        std::fs::write(&bad, v.to_string()).unwrap();
        let r = mooring(&[
            os("predict"),
            os("--coefficients"),
            os(&bad),
            os("--motion"),
            os(&motion),
            os("--system"),
            os(&good_system()),
        ]);
        assert_ne!(r.code, Some(0), "zero range of {name}: exit 0");
        assert!(
            r.stderr.contains(&format!("zero_{name}.json"))
                && r.stderr.contains(&format!(
                    "`{name}` has minimum 0 and maximum 0 (fields identified_range.minimum[{k}]"
                )),
            "{name}: {}",
            r.stderr
        );
    }
}

/// A line name that would break the CSV header (`static --sweep`, `simulate`) is refused when
/// the system file is read: the header's column count matched no row before.
#[test]
fn a_line_name_that_breaks_the_header_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let good = std::fs::read(good_system()).unwrap();
    let p = tmp.path().join("comma.json");
    std::fs::write(&p, json_edit(&good, "/lines/0/name", "we,st".into())).unwrap();
    let out = tmp.path().join("sweep.csv");
    let r = mooring(&[
        os("static"),
        os("--system"),
        os(&p),
        os("--sweep"),
        os("surge"),
        os("-o"),
        os(&out),
    ]);
    assert_ne!(r.code, Some(0), "exit 0: {}", r.stdout);
    assert!(
        r.stderr.contains("comma.json")
            && r.stderr.contains("lines[0].name")
            && r.stderr.contains("`we,st` is not a valid line name"),
        "{}",
        r.stderr
    );
    assert!(!out.exists());
}
