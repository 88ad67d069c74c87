//! The JSON Schema of the system file ([`crate::io::config::SystemConfig`]), generated from
//! the serde types by `schemars` (doc comments become descriptions) and shipped as
//! `docs/system.schema.json` (`mooring schema -o docs/system.schema.json`; the test
//! `tests/integration/schema.rs` fails when the committed file is stale).
//!
//! The schema states every rule of [`SystemConfig::validate`] that JSON Schema can: the
//! ranges of the numbers (positive ones as `exclusiveMinimum: 0`), the segment bounds,
//! a non-blank system name, the rule of a line name (its `pattern`, built from the constants
//! of [`crate::io::config::line_name_problem`]), at least one line type and one line, exactly one of `axial_stiffness`
//! and `youngs_modulus`, fairleads at or below the surface, coordinates within 1e6 m. The
//! rules that relate fields to each other stay with the reader only: unique line names,
//! `line_type` naming a key of `line_types`, the anchor on the seabed and the fairlead above
//! it (`z = -water_depth`), the line reaching its anchor, and the line sinking.

use crate::io::config::{line_name_pattern, SystemConfig};
use schemars::{json_schema, Schema};
use serde_json::Value;

/// Largest accepted coordinate magnitude [m] (as [`SystemConfig::validate`]).
const COORDINATE_LIMIT: f64 = 1e6;

/// The schema of the system file.
pub fn system_schema() -> Schema {
    let mut s = schemars::schema_for!(SystemConfig);
    s.insert(
        "title".into(),
        Value::String("mooring-fmu system file".into()),
    );
    s.insert(
        "description".into(),
        Value::String(
            "A mooring system for mooring-fmu (docs/your-system.md, docs/file-formats.md). \
             SI units; global frame right-handed, z up, z = 0 at the still-water surface, \
             seabed at z = -water_depth. Checked by the reader beyond this schema: unique \
             line names, line_type naming a key of line_types, anchors on the seabed, \
             fairleads above it, every line long enough to reach its anchor (at most 5% \
             chord strain) and heavier than the water it displaces."
                .into(),
        ),
    );
    s
}

/// The schema as the text of `docs/system.schema.json` (pretty-printed, final newline).
pub fn system_schema_text() -> String {
    let mut t =
        serde_json::to_string_pretty(system_schema().as_value()).expect("a schema is plain JSON");
    t.push('\n');
    t
}

fn coordinate() -> Value {
    serde_json::json!({
        "type": "number",
        "minimum": -COORDINATE_LIMIT,
        "maximum": COORDINATE_LIMIT,
    })
}

/// `[x, y, z]` [m], each within 1e6 m (a `schemars` transform for `anchor`).
pub fn coordinates(s: &mut Schema) {
    s.insert("items".into(), coordinate());
}

/// A line's name: the `pattern` of [`line_name_pattern`] (a `schemars` transform for
/// `lines[i].name`).
pub fn line_name(s: &mut Schema) {
    s.insert("pattern".into(), Value::String(line_name_pattern()));
}

/// As [`coordinates`], and `z <= 0` (a `schemars` transform for `fairlead`).
pub fn fairlead(s: &mut Schema) {
    s.remove("items");
    let mut z = coordinate();
    z["maximum"] = Value::from(0.0);
    s.insert(
        "prefixItems".into(),
        Value::Array(vec![coordinate(), coordinate(), z]),
    );
    s.insert("items".into(), Value::Bool(false));
}

/// Exactly one of `axial_stiffness` and `youngs_modulus`, given as a number (a `schemars`
/// transform for the line type).
pub fn one_stiffness(s: &mut Schema) {
    let given = |k: &str| -> Value {
        json_schema!({
            "required": [k],
            "properties": { k: { "type": "number" } }
        })
        .to_value()
    };
    s.insert(
        "oneOf".into(),
        Value::Array(vec![given("axial_stiffness"), given("youngs_modulus")]),
    );
}
