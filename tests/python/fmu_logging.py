"""The FMI logger of the fmpy tests: one way to capture what an FMU logs, one way to undo it.

fmpy's native logger proxy (`fmpy.logging.addLoggerProxy`) formats the variadic message (the
FMU passes "%s" and the text) and keeps one global pointer to the Python logger it wraps.
`capturing_callbacks` installs a capturing logger through it; `restore_default_logger` (run by
conftest.py after every test) installs fmpy's default one again, so that an FMU logging later
through fmpy's default callbacks never calls a test's freed callback.
"""

from ctypes import byref

from fmpy import fmi2
from fmpy.logging import addLoggerProxy


def capturing_callbacks(on_message):
    """fmi2CallbackFunctions whose logger calls `on_message(status, text)` for every message.

    Pass them to `FMU2Slave.instantiate(callbacks=...)` and keep them alive as long as the
    instance (the FMU holds pointers into them)."""

    def logger(env, instance, status, category, message):
        on_message(status, message.decode())

    cb = fmi2.fmi2CallbackFunctions()
    cb.logger = fmi2.fmi2CallbackLoggerTYPE(logger)
    cb.allocateMemory = fmi2.fmi2CallbackAllocateMemoryTYPE(fmi2.calloc)
    cb.freeMemory = fmi2.fmi2CallbackFreeMemoryTYPE(fmi2.free)
    addLoggerProxy(byref(cb))
    return cb


def restore_default_logger():
    fmi2.defaultCallbacks.logger = fmi2.fmi2CallbackLoggerTYPE(fmi2.printLogMessage)
    addLoggerProxy(byref(fmi2.defaultCallbacks))
