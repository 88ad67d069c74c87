"""The standalone installation, as a new user would use it.

`make install PREFIX=<tmp>` (the libraries of fmu-build/build-libs.sh, linux64 for glibc 2.28
and win64), then, with PATH holding only PREFIX/bin:/usr/bin:/bin and the working directory
another empty temporary directory, `fmu-build` packages an FMU for examples/moderate.json
(no cargo, no source tree) and fmpy simulates it in both modes. The packaged linux64 library
needs no GLIBC symbol version above 2.28, is stripped and under 3 MB; the FMU holds
binaries/win64/Mooring.dll. A host-build fallback of build-libs.sh (no zig) fails the glibc
check here, loudly, rather than skipping.

Run by `make test` (after the Rust tests; `make test` sets INSTALL_BUILD=true, so `make install`
installs the binaries of the test build and only copies: another cargo package set would compile
the library crate again).
"""

import os
import re
import shutil
import subprocess
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
GLIBC_MAX = (2, 28)
MAX_BYTES = 3 * 1024 * 1024


@pytest.fixture(scope="module")
def prefix(tmp_path_factory):
    p = tmp_path_factory.mktemp("prefix")
    env = dict(os.environ)
    env.pop("MAKEFLAGS", None)
    env.pop("MFLAGS", None)
    r = subprocess.run(["make", "-C", str(ROOT), "install", f"PREFIX={p}"],
                       env=env, capture_output=True, text=True)
    assert r.returncode == 0, f"make install failed:\n{r.stdout}\n{r.stderr}"
    assert "FALLBACK" not in r.stderr, (
        "build-libs.sh fell back to the host build (no cargo-zigbuild / zig): the installed "
        f"linux64 library is not the glibc {GLIBC_MAX} one\n{r.stderr}")
    return p


def clean_env(prefix: Path, home: Path) -> dict:
    return {"PATH": f"{prefix}/bin:/usr/bin:/bin", "HOME": str(home), "LANG": "C.UTF-8"}


@pytest.fixture(scope="module")
def packaged(prefix, tmp_path_factory):
    work = tmp_path_factory.mktemp("work")
    system = work / "moderate.json"
    shutil.copy(ROOT / "examples" / "moderate.json", system)
    started = time.monotonic()
    # The order-3 fit of moderate is poor (NRMSE 45 %): packaged as before, with the flag.
    r = subprocess.run(["fmu-build", "--system", "moderate.json", "-o", "moderate.fmu"],
                       cwd=work, env=clean_env(prefix, work), capture_output=True, text=True)
    took = time.monotonic() - started
    print(f"installed fmu-build packaged moderate.json in {took:.2f} s")
    assert r.returncode == 0, r.stderr
    assert "cargo" not in r.stderr, r.stderr
    return work / "moderate.fmu", took


def test_version_on_every_binary(prefix, tmp_path):
    for b in ("mooring", "fmu-build"):
        r = subprocess.run([b, "--version"], env=clean_env(prefix, tmp_path), capture_output=True,
                           text=True, cwd=tmp_path)
        assert r.returncode == 0, r.stderr
        assert re.fullmatch(rf"{b} \d+\.\d+\.\d+\n", r.stdout), r.stdout


def test_installed_packaging_works_alone(packaged):
    # How long it took is printed by the fixture (a measurement, not an assertion: speed is
    # for the benches); what must hold is that it needed nothing but the installation.
    fmu, _ = packaged
    assert fmu.is_file()
    assert (fmu.parent / "Mooring_OspModelDescription.xml").is_file()
    assert validate_fmu(str(fmu)) == []


def test_fmpy_simulates_the_installed_fmu(packaged):
    fmu, _ = packaged
    t = np.arange(0.0, 30.0 + 1e-9, 0.1)
    w = 2 * np.pi / 10.0
    u = np.zeros(len(t), dtype=[("time", float), ("x", float), ("v", float), ("a", float)])
    u["time"], u["x"], u["v"], u["a"] = t, 2 * np.sin(w * t), 2 * w * np.cos(w * t), -2 * w * w * np.sin(w * t)
    fx = {}
    for model in (1, 2):
        r = simulate_fmu(str(fmu), stop_time=30.0, output_interval=0.1, input=u,
                         start_values={"model": model}, output=["Fx"])
        fx[model] = r["Fx"]
        assert np.all(np.isfinite(fx[model])), model
        assert np.max(np.abs(fx[model])) > 1e3, (model, np.max(np.abs(fx[model])))
    # The two models of the same system under the same motion: the same sign and size.
    peak = np.max(np.abs(fx[2]))
    corr = np.corrcoef(fx[1], fx[2])[0, 1]
    print(f"moderate: peak |Fx| {np.max(np.abs(fx[1])):.4g} / {peak:.4g} N, correlation {corr:.4f}")
    assert corr > 0.9, corr


def _glibc_versions(lib: Path) -> list:
    out = subprocess.run(["objdump", "-T", str(lib)], capture_output=True, text=True, check=True).stdout
    return sorted({tuple(int(p) for p in m.split(".")) for m in re.findall(r"GLIBC_(\d+(?:\.\d+)*)", out)})


def test_portable_libraries_in_the_fmu(packaged, tmp_path):
    fmu, _ = packaged
    with zipfile.ZipFile(fmu) as z:
        names = z.namelist()
        assert "binaries/win64/Mooring.dll" in names, names
        assert z.read("binaries/win64/Mooring.dll")[:2] == b"MZ"
        so = tmp_path / "Mooring.so"
        so.write_bytes(z.read("binaries/linux64/Mooring.so"))
    versions = _glibc_versions(so)
    assert versions, "no GLIBC symbol versions at all: not a glibc shared library?"
    print(f"linux64: {so.stat().st_size} bytes, newest GLIBC_{'.'.join(map(str, versions[-1]))}")
    assert versions[-1] <= GLIBC_MAX, f"needs GLIBC_{versions[-1]}, above {GLIBC_MAX}"
    sections = subprocess.run(["readelf", "-S", str(so)], capture_output=True, text=True, check=True).stdout
    assert ".symtab" not in sections and ".debug_info" not in sections, "not stripped"
    assert so.stat().st_size < MAX_BYTES, so.stat().st_size


def test_missing_libraries_named(prefix, packaged, tmp_path):
    """An fmu-build without its lib/ folder says where it looked and runs no cargo."""
    bare = tmp_path / "bare"
    (bare / "bin").mkdir(parents=True)
    shutil.copy(prefix / "bin" / "fmu-build", bare / "bin" / "fmu-build")
    shutil.copy(ROOT / "examples" / "moderate.json", tmp_path / "m.json")
    with zipfile.ZipFile(packaged[0]) as z:  # coefficients identified for moderate.json
        (tmp_path / "c.json").write_bytes(z.read("resources/coefficients.json"))
    r = subprocess.run(["fmu-build", "--system", "m.json", "--coefficients", "c.json", "-o", "m.fmu"],
                       cwd=tmp_path, env=clean_env(bare, tmp_path), capture_output=True, text=True)
    assert r.returncode != 0
    bare_lib = bare / "lib" / "mooring-fmu"
    assert f"looked for {bare_lib}/binaries/<platform>/Mooring" in r.stderr, r.stderr
    assert "--library" in r.stderr and "cannot run cargo" not in r.stderr, r.stderr
    assert not (tmp_path / "m.fmu").exists()
