"""Shared test setup for the fmpy tests.

fmpy's native logger proxy (`fmpy.logging.addLoggerProxy`) keeps one global pointer to the
Python logger it wraps. A test that installs its own capturing logger through it leaves that
pointer at the test's callback, which is freed after the test; an FMU that later logs through
fmpy's default callbacks (e.g. the range warning of the memory model, or any warning) would
then call freed memory. After every test, fmpy's default logger is installed again.
"""

from ctypes import byref

import pytest
from fmpy import fmi2
from fmpy.logging import addLoggerProxy


@pytest.fixture(autouse=True)
def _restore_fmpy_default_logger():
    yield
    fmi2.defaultCallbacks.logger = fmi2.fmi2CallbackLoggerTYPE(fmi2.printLogMessage)
    addLoggerProxy(byref(fmi2.defaultCallbacks))
