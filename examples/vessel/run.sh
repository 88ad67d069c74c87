#!/usr/bin/env bash
# The moored-vessel co-simulation example (examples/vessel/README.md).
#   examples/vessel/run.sh [--duration S] [--dt H] [--fmu PATH] [--out DIR] [--repeat N]
# Needs target/fmu/Mooring.fmu (make fmu), or MOORING_FMU=..., or --fmu PATH.
# Uses the project's .venv (tools/setup.sh); installs this example's pinned packages if missing.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
py=${PYTHON:-$root/.venv/bin/python}
if [ ! -x "$py" ]; then
    echo "vessel: creating Python venv .venv"
    python3 -m venv "$root/.venv"
    py=$root/.venv/bin/python
fi
if ! "$py" -c "import fmpy, libcosimpy, numpy, matplotlib" >/dev/null 2>&1; then
    echo "vessel: installing the pinned packages of examples/vessel/requirements.txt"
    "$py" -m pip install -q --disable-pip-version-check -r examples/vessel/requirements.txt
fi
exec "$py" examples/vessel/run.py "$@"
