//! `Mooring_OspModelDescription.xml`: the OSP-IS variable groups of the FMU, written beside
//! it (libcosim looks for `<modelName>_OspModelDescription.xml` next to the FMU, then next to
//! the `OspSystemStructure.xml`).
//!
//! The groups are generated from the packaged `modelDescription.xml`'s variable table, not
//! written by hand: every input of a kinematic unit and every output of a force unit joins
//! the group of its quantity, in the description's variable order ([`GROUPS`]):
//!
//! | causality | unit | OSP-IS group type | group name |
//! |-----------|------|-------------------|------------|
//! | input | m | LinearDisplacement | `linear_displacement` |
//! | input | m/s | LinearVelocity | `linear_velocity` |
//! | input | m/s2 | LinearAcceleration | `linear_acceleration` |
//! | input | rad | AngularDisplacement | `angular_displacement` |
//! | input | rad/s | AngularVelocity | `angular_velocity` |
//! | input | rad/s2 | AngularAcceleration | `angular_acceleration` |
//! | output | N | Force | `force` |
//! | output | N.m | Torque | `torque` |
//!
//! A variable of another direction than the group's first joins a group of its own, the name
//! with the direction's suffix ([`direction_suffix`]): the sway variables `y`, `vy`, `ay`,
//! `Fy` form `linear_displacement_y`, `linear_velocity_y`, `linear_acceleration_y`,
//! `force_y`, and `Fz` forms `force_z`; the yaw variables `psi`, `r`, `r_dot`, `Mz` are the
//! angular groups and `torque`. So a surge vessel's groups of one variable connect to the
//! surge groups unchanged, and a 3-DOF vessel connects the sway and yaw groups too. The
//! lines' tensions `T_<line>` are no vessel load: in no group.
//!
//! Today's FMU: `x` -> linear_displacement, `v` -> linear_velocity, `a` ->
//! linear_acceleration, `Fx` -> force. A vessel FMU with groups of the same names and sizes
//! connects to it by `<VariableGroupConnection>`s (libcosim connects a group's variables
//! pairwise, in order, output to input).

use anyhow::{bail, Result};
use mooring_fmu::fmu::MODEL_IDENTIFIER;
use std::path::{Path, PathBuf};

/// The group-name suffix of a variable's direction (module docs): `_y` for the sway
/// variables, `_z` for `Fz`, none otherwise.
pub fn direction_suffix(name: &str) -> &'static str {
    match name {
        "y" | "vy" | "ay" | "Fy" => "_y",
        "Fz" => "_z",
        _ => "",
    }
}

/// (causality, unit, OSP-IS group type, group name).
pub const GROUPS: [(&str, &str, &str, &str); 8] = [
    ("input", "m", "LinearDisplacement", "linear_displacement"),
    ("input", "m/s", "LinearVelocity", "linear_velocity"),
    ("input", "m/s2", "LinearAcceleration", "linear_acceleration"),
    (
        "input",
        "rad",
        "AngularDisplacement",
        "angular_displacement",
    ),
    ("input", "rad/s", "AngularVelocity", "angular_velocity"),
    (
        "input",
        "rad/s2",
        "AngularAcceleration",
        "angular_acceleration",
    ),
    ("output", "N", "Force", "force"),
    ("output", "N.m", "Torque", "torque"),
];

/// `DIR/Mooring_OspModelDescription.xml` for the FMU `DIR/<any>.fmu`.
pub fn path_beside(fmu: &Path) -> PathBuf {
    fmu.with_file_name(format!("{MODEL_IDENTIFIER}_OspModelDescription.xml"))
}

/// The value of `name="..."` in the attribute text `s`.
fn attribute<'a>(s: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let at = s.find(&key)? + key.len();
    let len = s[at..].find('"')?;
    Some(&s[at..at + len])
}

/// One `<ScalarVariable>` of the description: (name, causality, unit).
#[derive(Debug, PartialEq, Eq)]
struct Variable<'a> {
    name: &'a str,
    causality: &'a str,
    unit: Option<&'a str>,
}

/// The description's variables in order.
fn variables(xml: &str) -> Result<Vec<Variable<'_>>> {
    let mut out = Vec::new();
    let mut rest = xml;
    while let Some(at) = rest.find("<ScalarVariable ") {
        let body = &rest[at..];
        let Some(end) = body.find("</ScalarVariable>") else {
            bail!("unterminated ScalarVariable in the model description");
        };
        let element = &body[..end];
        let head_end = element.find('>').unwrap_or(element.len());
        let head = &element[..head_end];
        let Some(name) = attribute(head, "name") else {
            bail!("a ScalarVariable without a name in the model description");
        };
        out.push(Variable {
            name,
            causality: attribute(head, "causality").unwrap_or("local"),
            unit: attribute(&element[head_end..], "unit"),
        });
        rest = &body[end..];
    }
    Ok(out)
}

/// The `<Unit>` element of `unit` in the description's UnitDefinitions.
fn unit_definition<'a>(xml: &'a str, unit: &str) -> Option<&'a str> {
    let key = format!("<Unit name=\"{unit}\">");
    let at = xml.find(&key)?;
    let len = xml[at..].find("</Unit>")? + "</Unit>".len();
    Some(&xml[at..at + len])
}

/// The OSP model description of the FMU whose `modelDescription.xml` is `xml`.
pub fn describe(xml: &str) -> Result<String> {
    let vars = variables(xml)?;
    let mut groups = String::new();
    let mut units: Vec<&str> = Vec::new();
    for (causality, unit, kind, name) in GROUPS {
        let members: Vec<&Variable> = vars
            .iter()
            .filter(|v| v.causality == causality && v.unit == Some(unit))
            .filter(|v| !v.name.starts_with("T_"))
            .collect();
        if members.is_empty() {
            continue;
        }
        for suffix in ["", "_y", "_z"] {
            let of: Vec<&&Variable> = members
                .iter()
                .filter(|v| direction_suffix(v.name) == suffix)
                .collect();
            if of.is_empty() {
                continue;
            }
            groups.push_str(&format!("    <{kind} name=\"{name}{suffix}\">\n"));
            for v in of {
                groups.push_str(&format!(
                    "      <Variable ref=\"{}\" unit=\"{unit}\"/>\n",
                    v.name
                ));
            }
            groups.push_str(&format!("    </{kind}>\n"));
        }
        units.push(unit);
    }
    if groups.is_empty() {
        bail!("the model description has no variable of an OSP-IS group");
    }
    let mut unit_xml = String::new();
    for u in units {
        let Some(def) = unit_definition(xml, u) else {
            bail!("unit `{u}` is used but not declared in the model description");
        };
        unit_xml.push_str(&format!("    {def}\n"));
    }
    Ok(format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <OspModelDescription xmlns=\"https://open-simulation-platform.com/OspModelDescription/1.0.0\" \
         version=\"1.0\">\n  <UnitDefinitions>\n{unit_xml}  </UnitDefinitions>\n  \
         <VariableGroups>\n{groups}  </VariableGroups>\n</OspModelDescription>\n"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    const MD: &str = r#"<fmiModelDescription>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
  </UnitDefinitions>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="input">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="Fx" valueReference="3" causality="output">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="a1" valueReference="100" causality="parameter">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="5" causality="input">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="psi" valueReference="6" causality="input">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="model" valueReference="10" causality="parameter">
      <Integer start="1"/>
    </ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn groups_from_the_variable_table() {
        let osp = describe(MD).unwrap();
        let x = osp.find("<Variable ref=\"x\" unit=\"m\"/>").unwrap();
        let y = osp.find("<Variable ref=\"y\" unit=\"m\"/>").unwrap();
        assert!(x < y, "{osp}");
        assert!(osp.contains("<LinearDisplacement name=\"linear_displacement\">"));
        assert!(osp.contains(
            "<AngularDisplacement name=\"angular_displacement\">\n      <Variable ref=\"psi\""
        ));
        assert!(osp.contains(
            "<Force name=\"force\">\n      <Variable ref=\"Fx\" unit=\"N\"/>\n    </Force>"
        ));
        assert!(!osp.contains("a1"), "parameters are not in a group: {osp}");
        assert!(!osp.contains("LinearVelocity"), "{osp}");
        assert!(osp.contains("<Unit name=\"N\"><BaseUnit kg=\"1\" m=\"1\" s=\"-2\"/></Unit>"));
    }

    #[test]
    fn undeclared_unit_refused() {
        let md = MD.replace("<Unit name=\"rad\"><BaseUnit rad=\"1\"/></Unit>", "");
        assert!(describe(&md).is_err());
    }

    #[test]
    fn beside_the_fmu() {
        assert_eq!(
            path_beside(Path::new("out/moderate.fmu")),
            PathBuf::from("out/Mooring_OspModelDescription.xml")
        );
    }
}
