//! Turns `variables.txt` (the one declaration of Vessel.fmu's variables) into
//! `$OUT_DIR/variables.rs`: the table `VARIABLES` and the slot constants `var::<NAME>`
//! (the variable's index in the table and in the run state's values), included by src/lib.rs.
//! build_fmus.py reads the same file for the modelDescription.

use std::collections::HashSet;
use std::fmt::Write;

fn main() {
    let src = "variables.txt";
    println!("cargo:rerun-if-changed={src}");
    let text = std::fs::read_to_string(src).expect("variables.txt");
    let (mut table, mut slots) = (String::new(), String::new());
    let (mut names, mut vrs) = (HashSet::new(), HashSet::new());
    let mut n = 0;
    for (line_no, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = line.split('|').map(str::trim).collect();
        let bad = |why: &str| -> ! { panic!("variables.txt:{}: {why}: `{line}`", line_no + 1) };
        if f.len() != 6 {
            bad("six `|`-separated columns expected");
        }
        let vr: u32 = f[0].parse().unwrap_or_else(|_| bad("value reference"));
        let causality = match f[2] {
            "output" => "Output",
            "input" => "Input",
            "parameter" => "Parameter",
            _ => bad("causality must be output, input or parameter"),
        };
        let start: f64 = f[4].parse().unwrap_or_else(|_| bad("default"));
        if !start.is_finite() {
            bad("default must be finite");
        }
        let slot = f[1].to_uppercase();
        if !names.insert(slot.clone()) || !vrs.insert(vr) {
            bad("name (case-insensitively) or value reference used twice");
        }
        writeln!(
            table,
            "    Variable {{ vr: {vr}, name: {:?}, causality: Causality::{causality}, start: {start:?} }},",
            f[1]
        )
        .unwrap();
        writeln!(slots, "    pub const {slot}: usize = {n};").unwrap();
        n += 1;
    }
    let out = format!(
        "/// The variables of variables.txt, in its order.\n\
         pub static VARIABLES: [Variable; {n}] = [\n{table}];\n\
         /// Each variable's slot in [`VARIABLES`] and in the run state's values.\n\
         #[allow(dead_code)]\npub mod var {{\n{slots}}}\n"
    );
    let dir = std::env::var("OUT_DIR").expect("OUT_DIR");
    std::fs::write(format!("{dir}/variables.rs"), out).expect("write variables.rs");
}
