"""Shared test setup for the fmpy tests: after every test, fmpy's default logger is installed
again (a test's capturing logger, `fmu_logging.capturing_callbacks`, is freed with the test,
and fmpy's native proxy would otherwise keep pointing at it)."""

import pytest

from fmu_logging import restore_default_logger


@pytest.fixture(autouse=True)
def _restore_fmpy_default_logger():
    yield
    restore_default_logger()
