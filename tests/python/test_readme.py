"""Every command of the README runs as written: each ```sh and ```python block.

The blocks run in order, as a user would paste them, each as one bash script (`set -e`) or one
Python script:
* in a scratch directory W holding `examples` and `target/release` as links to the tree's, so
  the files they write (static.csv, slack-10020.json, ...) stay out of the tree; a block that
  starts with `cargo` runs in the tree's root (cargo needs the workspace), and `make` is
  `make -C <root>`;
* `/tmp/` in a block is W, so two runs do not collide;
* `target/fmu/` is W's own: the FMU the packaging block writes there (with the host library)
  is the one the Python block after it reads, and the tree's target/fmu/Mooring.fmu, which
  the other tests read (in parallel under `make test`) and the wine and leak tests need
  portable, is never rewritten.
Not run here: the blocks of only `make fmu`, `make test`, `make vessel` (`make test` is what
runs this test; `make fmu-package` runs before it, `make vessel`'s run.sh is
tests/python/test_vessel.py's code). About 30 s once built.
"""

import os
import re
import subprocess
import sys
from pathlib import Path


ROOT = Path(__file__).resolve().parents[2]
SKIPPED = {"make fmu", "make test", "make vessel"}


def blocks(text: str):
    """(language, code) of every fenced block, indentation of list items removed."""
    out = []
    for m in re.finditer(r"^( *)```(sh|python)\n(.*?)^\1```", text, re.M | re.S):
        indent = len(m.group(1))
        code = "\n".join(line[indent:] for line in m.group(3).splitlines())
        out.append((m.group(2), code))
    return out


def commands(code: str):
    """The commands of a shell block (continuations joined, comments dropped)."""
    joined = code.replace("\\\n", " ")
    return [re.sub(r"\s+#.*$", "", line).strip() for line in joined.splitlines()
            if line.strip() and not line.strip().startswith("#")]


def test_readme_blocks_run(tmp_path):
    readme = (ROOT / "README.md").read_text()
    found = blocks(readme)
    assert len(found) >= 8, found
    w = tmp_path / "w"
    w.mkdir()
    (w / "examples").symlink_to(ROOT / "examples")
    (w / "target" / "fmu").mkdir(parents=True)
    (w / "target" / "release").symlink_to(ROOT / "target" / "release")
    env = dict(os.environ)
    env.pop("MAKEFLAGS", None)
    env.pop("MFLAGS", None)
    ran, skipped = 0, []
    for lang, code in found:
        if lang == "python":
            r = subprocess.run([sys.executable, "-c", code], cwd=w, env=env, capture_output=True, text=True)
            assert r.returncode == 0, f"README python block failed:\n{code}\n{r.stderr}"
            ran += 1
            continue
        cmds = commands(code)
        if set(cmds) <= SKIPPED:
            skipped.append(cmds)
            continue
        script = "set -euo pipefail\n" + code.replace("/tmp/", f"{w}/")
        script = re.sub(r"^make ", f"make -C {ROOT} ", script, flags=re.M)
        cwd = ROOT if cmds[0].startswith("cargo ") else w
        r = subprocess.run(["bash", "-c", script], cwd=cwd, env=env, capture_output=True, text=True)
        assert r.returncode == 0, f"README block failed (in {cwd}):\n{script}\n{r.stdout}\n{r.stderr}"
        ran += 1
    print(f"README: {ran} blocks run, skipped {skipped}")
    assert skipped == [["make fmu", "make test"], ["make fmu", "make vessel"]], skipped
    # What the blocks wrote, where the README says.
    for f in ("static.csv", "static.png", "slack-10020.json", "sig4.csv", "both.csv",
              "mooring/bin/fmu-build", "my-fmu/Moderate.fmu", "my-fmu/Mooring_OspModelDescription.xml"):
        assert (w / f).is_file(), f
