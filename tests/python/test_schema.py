"""docs/system.schema.json against the system files: every examples/*.json system file
validates, and files the reader refuses for a reason JSON Schema can state are refused by the
schema too (the reader's refusal is checked through `mooring static`).

The schema is generated from the Rust types (`mooring schema`); tests/integration/schema.rs checks that
the committed file is current.
"""

import copy
import json
import os
import subprocess
from pathlib import Path

import jsonschema
import pytest

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = json.loads((ROOT / "docs/system.schema.json").read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)


def system_files():
    """Every JSON file under examples/ that is a system file (has `line_types`)."""
    out = []
    for p in sorted(ROOT.glob("examples/**/*.json")):
        try:
            doc = json.loads(p.read_text())
        except json.JSONDecodeError:
            continue
        if isinstance(doc, dict) and "line_types" in doc:
            out.append(p)
    return out


def test_schema_is_a_valid_2020_12_schema():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


def test_there_are_examples():
    names = {p.name for p in system_files()}
    assert {"slack.json", "moderate.json", "taut.json"} <= names, names


@pytest.mark.parametrize("path", system_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_example_validates(path):
    errors = sorted(VALIDATOR.iter_errors(json.loads(path.read_text())), key=str)
    assert not errors, "\n".join(f"{list(e.absolute_path)}: {e.message}" for e in errors)


def _slack():
    return json.loads((ROOT / "examples/slack.json").read_text())


def _both_stiffnesses(c):
    c["line_types"]["paper_line"]["axial_stiffness"] = 3.3e8


def _no_stiffness(c):
    del c["line_types"]["paper_line"]["youngs_modulus"]


MUTATIONS = {
    "negative length": lambda c: c["lines"][0].__setitem__("length", -5.0),
    "zero diameter": lambda c: c["line_types"]["paper_line"].__setitem__("diameter", 0.0),
    "negative drag": lambda c: c["line_types"]["paper_line"].__setitem__("cdn", -1.0),
    "zero segments": lambda c: c["lines"][0].__setitem__("segments", 0),
    "too many segments": lambda c: c["lines"][0].__setitem__("segments", 2001),
    "fractional segments": lambda c: c["lines"][0].__setitem__("segments", 2.5),
    "both EA and E": _both_stiffnesses,
    "neither EA nor E": _no_stiffness,
    "unknown field": lambda c: c["seabed"].__setitem__("friction", 0.5),
    "fairlead above the surface": lambda c: c["lines"][0]["fairlead"].__setitem__(2, 1.0),
    "two coordinates": lambda c: c["lines"][0].__setitem__("anchor", [0.0, -400.0]),
    "huge density": lambda c: c["environment"].__setitem__("water_density", 1e300),
    "blank name": lambda c: c.__setitem__("name", "  "),
    # A line name breaking a CSV header (`T_<name>` columns): one rule, the schema's pattern.
    "comma in a line name": lambda c: c["lines"][0].__setitem__("name", "we,st"),
    "line break in a line name": lambda c: c["lines"][0].__setitem__("name", "we\nst"),
    "space after a line name": lambda c: c["lines"][0].__setitem__("name", "west "),
    "line name of 65 characters": lambda c: c["lines"][0].__setitem__("name", "w" * 65),
    "no lines": lambda c: c.__setitem__("lines", []),
    "zero time step": lambda c: c.__setitem__("simulation", {"dt": 0.0}),
}


@pytest.fixture(scope="module")
def mooring():
    p = Path(os.environ.get("MOORING_BIN", ROOT / "target/release/mooring"))
    assert p.is_file(), f"the CLI {p} does not exist: cargo build --release"
    return p


@pytest.mark.parametrize("what", sorted(MUTATIONS))
def test_schema_and_reader_refuse(what, mooring, tmp_path):
    cfg = _slack()
    assert not list(VALIDATOR.iter_errors(cfg))
    bad = copy.deepcopy(cfg)
    MUTATIONS[what](bad)
    assert list(VALIDATOR.iter_errors(bad)), f"the schema accepts: {what}"
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(bad))
    r = subprocess.run([str(mooring), "static", "--system", str(f), "-o", str(tmp_path / "s.csv")],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode != 0, f"the reader accepts: {what}"
    assert "bad.json" in r.stderr, r.stderr
