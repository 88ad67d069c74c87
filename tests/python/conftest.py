"""Shared test setup for the fmpy tests.

* After every test, fmpy's default logger is installed again (a test's capturing logger,
  `fmu_logging.capturing_callbacks`, is freed with the test, and fmpy's native proxy would
  otherwise keep pointing at it).
* The marker `builds`: a file whose tests run cargo or make. A cargo run may re-create the
  files it puts in target/release (`mooring`, `fmu-build`, `libmooring_fmu_binary.so`, ...):
  seen once in a parallel run, `libmooring_fmu_binary.so` re-linked, its contents unchanged,
  while another test packaged an FMU from it and failed. `make test` runs the other files in
  parallel (pytest-xdist) and these after them, one at a time.
"""

import pytest

from fmu_logging import restore_default_logger


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "builds: the file runs cargo or make (make test runs it alone, after the rest)")


@pytest.fixture(autouse=True)
def _restore_fmpy_default_logger():
    yield
    restore_default_logger()
