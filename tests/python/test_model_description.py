"""The packaged modelDescription.xml is clean.

No template comment, plain-text descriptions (no Markdown backticks, no unfilled @NAME@),
`generationTool` with the version, every unit used declared in UnitDefinitions with base
units, a DefaultExperiment, `model` an Integer with min/max; fmpy's validate_fmu reports
nothing (also in test_fmu.py). Mooring.fmu: env MOORING_FMU, default target/fmu/Mooring.fmu.
"""

from __future__ import annotations

import os
import re
import tomllib
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def fmu() -> Path:
    p = Path(os.environ.get("MOORING_FMU", ROOT / "target" / "fmu" / "Mooring.fmu"))
    assert p.is_file(), f"{p} missing: make fmu-package"
    return p


@pytest.fixture(scope="module")
def text(fmu) -> str:
    with zipfile.ZipFile(fmu) as z:
        return z.read("modelDescription.xml").decode("utf-8")


def test_no_comment_no_markdown_no_placeholder(text):
    assert "<!--" not in text.split("<ModelVariables>")[0], "a comment before the variables"
    assert "placeholder" not in text.lower()
    assert "`" not in text, "Markdown backticks"
    assert not re.search(r"@[A-Z0-9_]+@", text), "unfilled placeholder"


def test_generation_tool_and_default_experiment(text):
    root = ET.fromstring(text)
    version = tomllib.loads((ROOT / "Cargo.toml").read_text())["package"]["version"]
    assert root.get("version") == version
    assert root.get("generationTool") == f"mooring-fmu fmu-build {version}"
    de = root.find("DefaultExperiment")
    assert de is not None
    assert float(de.get("startTime")) == 0.0 and float(de.get("stopTime")) > 0 and float(de.get("stepSize")) > 0


def test_every_unit_declared_with_base_units(text):
    root = ET.fromstring(text)
    declared = {}
    for u in root.find("UnitDefinitions"):
        base = u.find("BaseUnit")
        assert base is not None and base.attrib, u.get("name")
        declared[u.get("name")] = base.attrib
    used = {e.get("unit") for e in root.iter() if e.get("unit") is not None}
    assert used and used <= set(declared), used - set(declared)


def test_model_is_an_integer_with_its_values(text):
    root = ET.fromstring(text)
    sv = next(v for v in root.iter("ScalarVariable") if v.get("name") == "model")
    i = sv.find("Integer")
    assert i is not None and (i.get("min"), i.get("max"), i.get("start")) == ("1", "3", "1")
    # One "N = name (what)" per ModelKind item, max the last: generated from ModelKind::ALL.
    items = re.findall(r"(\d+) = (\w+) \(", sv.get("description"))
    assert items == [("1", "equivalent"), ("2", "lumped_mass"), ("3", "quasi_static")], sv.get("description")
    assert i.get("max") == items[-1][0]
    assert root.find("TypeDefinitions") is None


def test_fmpy_validates(fmu):
    assert validate_fmu(str(fmu)) == []
