//! `docs/system.schema.json` is the schema the code generates (`mooring schema`), so a change
//! of the system-file types that is not regenerated fails here. Regenerate with
//! `cargo run --release -p mooring-cli -- schema -o docs/system.schema.json`.
//! (The examples are validated against it by tests/python/test_schema.py.)
use mooring_fmu::io::schema::system_schema_text;
use std::path::Path;

use crate::common;

fn committed() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/system.schema.json");
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()))
}

#[test]
fn committed_schema_is_current() {
    assert!(
        committed() == system_schema_text(),
        "docs/system.schema.json is stale: regenerate it with \
         `cargo run --release -p mooring-cli -- schema -o docs/system.schema.json`"
    );
}

#[test]
fn cli_writes_the_same_schema() {
    let out = std::process::Command::new(common::mooring_bin())
        .arg("schema")
        .output()
        .expect("cannot run mooring");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8(out.stdout).unwrap(), committed());
}

#[test]
fn schema_states_the_reader_constraints() {
    let s: serde_json::Value = serde_json::from_str(&system_schema_text()).unwrap();
    let lt = &s["$defs"]["LineType"];
    assert_eq!(lt["properties"]["diameter"]["exclusiveMinimum"], 0);
    assert_eq!(lt["oneOf"].as_array().map(Vec::len), Some(2));
    let seg = &s["$defs"]["Line"]["properties"]["segments"];
    assert_eq!(seg["minimum"], 1);
    assert_eq!(seg["maximum"], mooring_fmu::io::config::MAX_SEGMENTS as u64);
    assert_eq!(s["additionalProperties"], false);
}
