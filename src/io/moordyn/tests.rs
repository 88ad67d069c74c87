//! Unit tests of the MoorDyn importer ([`super`]).
use super::*;

const GOOD: &str = "\
--------------------- MoorDyn Input File ------------------------------------
a test system
---------------------- LINE TYPES -----------------------
TypeName  Diam  Mass/m  EA  BA/-zeta  EI  Cd  Ca  CdAx  CaAx
(name)  (m)  (kg/m)  (N)  (N-s/-)  (N-m^2)  (-)  (-)  (-)  (-)
rope  0.1  40  3e8  -0.5  0  1.2  1.0  0.01  0.0
---------------------- POINTS ---------------------------
ID  Attachment  X  Y  Z  Mass  Volume  CdA  Ca
(#)  (word/ID)  (m)  (m)  (m)  (kg)  (m^3)  (m^2)  (-)
1  Fixed  -800  0  -300  0  0  0  0
2  Vessel  0  0  -5  0  0  0  0   # the fairlead
3  Fixed  800  0  -300  0  0  0  0
---------------------- LINES -----------------------------
ID  LineType  AttachA  AttachB  UnstrLen  NumSegs  LineOutputs
(#)  (name)  (ID)  (ID)  (m)  (-)  (-)
1  rope  1  2  900  18  -   # west
2  rope  2  3  900  18  p
---------------------- OPTIONS ---------------------------
0.00001  dtM
RK2  tScheme
1025  WtrDnsty
300  WtrDpth
------------------------- END ----------------------------
";

fn import(text: &str) -> Result<Import, MoorDynError> {
    import_str(text, Path::new("lines.dat"), "test")
}

#[test]
fn converts_the_good_file() {
    let im = import(GOOD).unwrap();
    let s = &im.system;
    assert_eq!(s.environment.water_depth, 300.0);
    assert_eq!(s.environment.gravity, 9.81);
    assert_eq!(s.seabed.stiffness, 3e6);
    assert_eq!(s.simulation.dt, Some(1e-5));
    let big = import(&GOOD.replace("0.00001  dtM", "5  dtM")).unwrap();
    assert_eq!(big.system.simulation.dt, None);
    assert!(
        big.notes.iter().any(|n| n.contains("dtM = 5 s")),
        "{:?}",
        big.notes
    );
    assert_eq!(s.lines[0].name, "west");
    assert_eq!(s.lines[1].name, "line2");
    // Line 2 runs from the fairlead (A) to the anchor (B): swapped.
    assert_eq!(s.lines[1].anchor, [800.0, 0.0, -300.0]);
    assert_eq!(s.lines[1].fairlead, [0.0, 0.0, -5.0]);
    let lt = &s.line_types["rope"];
    assert_eq!(lt.axial_stiffness, Some(3e8));
    let ba = 0.5 * 50.0 * (3e8f64 * 40.0).sqrt();
    assert!(
        (lt.internal_damping - ba).abs() < 1e-6 * ba,
        "{}",
        lt.internal_damping
    );
    assert!(
        im.notes.iter().any(|n| n.contains("tscheme")),
        "{:?}",
        im.notes
    );
}

fn refused(text: &str, line: Option<usize>, words: &str) {
    let e = import(text).unwrap_err();
    assert_eq!(e.line, line, "{e}");
    assert!(e.to_string().contains(words), "{e}");
    if let Some(l) = line {
        assert!(
            e.to_string().starts_with(&format!("lines.dat:{l}: ")),
            "{e}"
        );
    }
}

#[test]
fn unsupported_things_are_refused_with_the_line() {
    refused(
        &GOOD.replace("2  Vessel", "2  Free"),
        Some(11),
        "free connection points",
    );
    refused(
        &GOOD.replace("-0.5  0  1.2", "-0.5  1e4  1.2"),
        Some(6),
        "bending",
    );
    refused(&GOOD.replace("3e8", "3e8|4e8"), Some(6), "viscoelastic");
    refused(
        &GOOD.replace("1  rope  1  2", "1  chain  1  2"),
        Some(16),
        "unknown line type",
    );
    refused(
        &GOOD.replace("1  rope  1  2", "1  rope  1  3"),
        Some(16),
        "from a Fixed point",
    );
    refused(
        &GOOD.replace("1  Fixed  -800  0  -300", "1  Fixed  -800  0  -250"),
        Some(10),
        "not on the seabed",
    );
    refused(
        &GOOD.replace("0  -5  0", "0  5  0"),
        Some(11),
        "above the water",
    );
    refused(
        &GOOD.replace("2  rope  2  3  900  18", "2  rope  2  3  900  20"),
        Some(17),
        "damping ratio",
    );
    refused(
        &GOOD.replace("0.00001  dtM", "0.3  FrictionCoefficient"),
        Some(19),
        "not supported",
    );
    refused(&GOOD.replace("900  18", "500  18"), Some(16), "too short");
    refused(
        &GOOD.replace(
            "rope  0.1  40  3e8  -0.5  0  ",
            "rope  0.1  40  3e8  -0.5  ",
        ),
        Some(6),
        "v1 file",
    );
}

/// A comment word that is no valid line name falls back to `line<ID>`, so every imported name
/// passes the system file's rule; two rows with the same word are refused at the second.
#[test]
fn imported_line_names_follow_the_rule() {
    let long = "w".repeat(65);
    for word in ["_west", "we,st", "we\"st", long.as_str()] {
        let im = import(&GOOD.replace("# west", &format!("# {word}"))).unwrap();
        assert_eq!(im.system.lines[0].name, "line1", "{word}");
    }
    let dotted = import(&GOOD.replace("# west", "# west.1")).unwrap();
    assert_eq!(dotted.system.lines[0].name, "west.1");
    refused(
        &GOOD.replace("18  p", "18  p   # west"),
        Some(17),
        "`west` is already the name of lines[0]",
    );
}
