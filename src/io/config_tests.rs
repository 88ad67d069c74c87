//! Unit tests of the system configuration (module `tests` of `src/io/config.rs`).
use super::*;

fn example(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/examples/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn examples_load() {
    for n in ["slack", "moderate", "taut"] {
        let c = SystemConfig::from_json_str(&example(n), None).unwrap();
        assert_eq!(c.lines.len(), 2);
        let ea = c.line_type(0).ea();
        assert!((ea - 4.0e10 * std::f64::consts::PI * 0.103f64.powi(2) / 4.0).abs() < 1.0);
    }
}

fn mutate(f: impl FnOnce(&mut serde_json::Value)) -> ConfigError {
    let mut v: serde_json::Value = serde_json::from_str(&example("slack")).unwrap();
    f(&mut v);
    SystemConfig::from_json_str(&v.to_string(), Some(Path::new("bad.json"))).unwrap_err()
}

#[test]
fn wrong_type_names_field_and_file() {
    let e = mutate(|v| v["lines"][1]["length"] = "long".into());
    assert_eq!(e.field, "lines[1].length");
    let s = e.to_string();
    assert!(
        s.contains("bad.json") && s.contains("lines[1].length"),
        "{s}"
    );
}

#[test]
fn missing_field_is_named() {
    let e = mutate(|v| {
        v["environment"].as_object_mut().unwrap().remove("gravity");
    });
    assert!(e.message.contains("gravity"), "{e}");
}

#[test]
fn negative_length_refused() {
    let e = mutate(|v| v["lines"][0]["length"] = (-5.0).into());
    assert_eq!(e.field, "lines[0].length");
}

#[test]
fn too_short_refused() {
    let e = mutate(|v| v["lines"][0]["length"] = 900.0.into());
    assert_eq!(e.field, "lines[0].length");
    assert!(e.message.contains("too short"), "{e}");
}

#[test]
fn anchor_above_seabed_refused() {
    let e = mutate(|v| v["lines"][1]["anchor"][2] = (-350.0).into());
    assert_eq!(e.field, "lines[1].anchor");
    assert!(e.message.contains("above"), "{e}");
}

#[test]
fn unknown_line_type_and_field_refused() {
    let e = mutate(|v| v["lines"][0]["line_type"] = "rope".into());
    assert_eq!(e.field, "lines[0].line_type");
    let e = mutate(|v| v["seabed"]["friction"] = 0.5.into());
    assert!(e.message.contains("friction"), "{e}");
}

#[test]
fn duplicate_line_names_refused() {
    let e = mutate(|v| v["lines"][1]["name"] = v["lines"][0]["name"].clone());
    assert_eq!(e.field, "lines[1].name");
    assert!(e.message.contains("lines[0]"), "{e}");
}

#[test]
fn absurd_segments_refused() {
    let e = mutate(|v| v["lines"][0]["segments"] = 1_000_000_000u64.into());
    assert_eq!(e.field, "lines[0].segments");
}

#[test]
fn sections_and_vessel() {
    let sections = serde_json::json!([
        {"line_type": "paper_line", "length": 700.0, "segments": 14},
        {"line_type": "paper_line", "length": 500.0, "segments": 6}
    ]);
    let sectioned = |v: &mut serde_json::Value| {
        let l = v["lines"][0].as_object_mut().unwrap();
        for k in ["line_type", "length", "segments"] {
            l.remove(k);
        }
        l.insert("sections".into(), sections.clone());
    };
    let mut v: serde_json::Value = serde_json::from_str(&example("slack")).unwrap();
    sectioned(&mut v);
    v["vessel"] = serde_json::json!({"reference_point": [5.0, -2.0, 0.0]});
    v["lines"][0]["fairlead"] = serde_json::json!([-5.0, 2.0, -10.0]);
    let c = SystemConfig::from_json_str(&v.to_string(), None).unwrap();
    assert_eq!(c.lines[0].total_length(), 1200.0);
    assert_eq!(c.lines[0].total_segments(), 20);
    assert_eq!(c.fairlead_earth(0), [0.0, 0.0, -10.0]);
    assert_eq!(c.fairlead_earth(1), [5.0, -2.0, 0.0]);
    // --segments shares among the sections by length.
    let s40 = c.with_segments(40);
    let n: Vec<usize> = s40.lines[0].sections().iter().map(|s| s.segments).collect();
    assert_eq!(n, vec![23, 17]);
    assert_eq!(s40.lines[1].segments, Some(40));
    // Serialisation round trip keeps the forms.
    let back = SystemConfig::from_json_str(&serde_json::to_string(&c).unwrap(), None).unwrap();
    assert_eq!(back, c);
    // A file without `vessel` serialises as it did (no new fields).
    let plain = SystemConfig::from_json_str(&example("slack"), None).unwrap();
    let text = serde_json::to_string(&plain).unwrap();
    assert!(
        !text.contains("vessel") && !text.contains("sections"),
        "{text}"
    );

    let e = mutate(|v| {
        sectioned(v);
        v["lines"][0]["length"] = 3.0.into();
    });
    assert_eq!(e.field, "lines[0].length");
    assert!(e.message.contains("remove length"), "{e}");
    let e = mutate(|v| {
        v["lines"][0].as_object_mut().unwrap().remove("segments");
    });
    assert_eq!(e.field, "lines[0].segments");
    assert!(e.message.contains("sections"), "{e}");
    let e = mutate(|v| {
        sectioned(v);
        v["lines"][0]["sections"][1]["line_type"] = "wire".into();
    });
    assert_eq!(e.field, "lines[0].sections[1].line_type");
    let e = mutate(|v| {
        sectioned(v);
        v["lines"][0]["sections"][0]["length"] = 100.0.into();
    });
    assert_eq!(e.field, "lines[0].sections");
    assert!(e.message.contains("too short"), "{e}");
    let e = mutate(|v| v["vessel"] = serde_json::json!({"reference_point": [0.0, 0.0, 1.0]}));
    assert_eq!(e.field, "lines[0].fairlead");
}

#[test]
fn huge_values_refused() {
    let e = mutate(|v| v["environment"]["water_density"] = 1e300.into());
    assert_eq!(e.field, "environment.water_density");
}

/// `n` copies of the slack system's first line, each with `segments` segments (names made
/// unique).
fn many_lines(n: usize, segments: usize) -> ConfigError {
    mutate(|v| {
        let mut line = v["lines"][0].clone();
        line["segments"] = segments.into();
        let lines: Vec<serde_json::Value> = (0..n)
            .map(|i| {
                let mut l = line.clone();
                l["name"] = format!("l{i}").into();
                l
            })
            .collect();
        v["lines"] = lines.into();
    })
}

#[test]
fn more_lines_or_segments_than_the_bounds_are_refused_at_load() {
    let e = many_lines(MAX_LINES + 1, 10);
    assert_eq!(e.field, "lines");
    assert!(
        e.to_string()
            .contains(&format!("more than the {MAX_LINES}")),
        "{e}"
    );
    // 50 lines of 2 000 segments: each line within MAX_SEGMENTS, all of them not.
    let e = many_lines(50, MAX_SEGMENTS);
    assert_eq!(e.field, "lines");
    assert!(
        e.to_string().contains("100000 segments in all")
            && e.to_string().contains(&format!("{MAX_TOTAL_SEGMENTS}")),
        "{e}"
    );
}

/// A name that would split or shift a CSV header (`T_<name>` columns) or is no usable FMU
/// variable name is refused when the file is read, with the name (escaped) and the rule.
#[test]
fn line_names_that_break_outputs_are_refused_with_the_name_and_the_rule() {
    let long = "a".repeat(65);
    let cases: [(&str, &str); 9] = [
        ("we,st", "`we,st`"),
        ("we\nst", "`we\\nst`"),
        ("we\"st", "`we\\\"st`"),
        ("west ", "`west `"),
        ("", "``"),
        ("_west", "`_west`"),
        ("wëst", "`wëst`"),
        (&long, &long),
        ("we\rst", "`we\\rst`"),
    ];
    for (name, shown) in cases {
        let e = mutate(|v| v["lines"][1]["name"] = name.into());
        assert_eq!(e.field, "lines[1].name", "{name:?}: {e}");
        assert!(e.message.contains(shown), "{name:?}: {e}");
        assert!(e.message.contains(&line_name_rule()), "{name:?}: {e}");
    }
    let e = mutate(|v| v["lines"][1]["name"] = "west".into());
    assert!(
        e.message.contains("`west` is already the name of lines[0]"),
        "{e}"
    );
}

/// The rule's edges: 64 characters, every punctuation allowed, a digit first; and the
/// schema's pattern is built from the same constants.
#[test]
fn line_names_within_the_rule_are_accepted() {
    for name in ["a", "7", "bow_port_40", "chain-0.5", &"x".repeat(64)] {
        assert_eq!(line_name_problem(name), None, "{name}");
    }
    assert_eq!(line_name_pattern(), "^[A-Za-z0-9][A-Za-z0-9_\\-.]{0,63}$");
    let schema = crate::io::schema::system_schema_text();
    let v: serde_json::Value = serde_json::from_str(&schema).unwrap();
    assert_eq!(
        v["$defs"]["Line"]["properties"]["name"]["pattern"],
        line_name_pattern()
    );
}

/// The two mixed-form errors of a line read as one sentence each (no run of spaces from a
/// continued string literal).
#[test]
fn mixed_form_errors_read_as_sentences() {
    let missing = mutate(|v| {
        v["lines"][0].as_object_mut().unwrap().remove("length");
    });
    let both = mutate(|v| {
        let l = v["lines"][0].clone();
        v["lines"][0]["sections"] = serde_json::json!([{
            "line_type": l["line_type"], "length": l["length"], "segments": l["segments"]
        }]);
    });
    for e in [missing, both] {
        let m = e.to_string();
        assert!(!m.contains("  "), "{m}");
        assert!(m.contains("`sections`"), "{m}");
    }
}
