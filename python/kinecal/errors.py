"""kinecal's exceptions: one class per exit-code class of the `kinecal` command line.

=====================  =========  ==========================================================
exception              CLI exit   raised for
=====================  =========  ==========================================================
BadInputError          2          a file, argument or array kinecal cannot use; the message
                                  is the CLI's (``file:line: field: what``)
OutputError            1          output that cannot be written (path and reason)
DegenerateError        3          data that do not determine the result (too few poses,
                                  rotation about one axis); ``.result`` holds the result
NotConvergedError      3          the solver stopped away from a minimum (a DegenerateError)
DivergedError          4          the simulation diverged; ``.result`` holds what was simulated
=====================  =========  ==========================================================

All derive from :class:`Error`; BadInputError is also a ValueError and OutputError an OSError, so
code that catches the built-in classes keeps working.
"""


class Error(Exception):
    """Base class of kinecal's exceptions."""

    exit_code = 1


class BadInputError(Error, ValueError):
    """Bad input. ``file``, ``line`` (0: none), ``field`` and ``what`` are the parts of the
    message, which is ``str(error)`` exactly as the CLI prints it."""

    exit_code = 2

    def __init__(self, message, file="", line=0, field="", what=""):
        super().__init__(message)
        self.file = file
        self.line = line
        self.field = field
        self.what = what


class OutputError(Error, OSError):
    """Output that cannot be written; ``path`` names it."""

    exit_code = 1

    def __init__(self, message, path=""):
        Error.__init__(self, message)
        self.path = path

    def __str__(self):
        return self.args[0] if self.args else ""


class DegenerateError(Error):
    """The data do not determine the result; ``result`` is the result object (status, message,
    counts), so nothing computed is lost."""

    exit_code = 3

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result


class NotConvergedError(DegenerateError):
    """The solver did not converge (``result.summary`` says why)."""


class DivergedError(Error):
    """The simulation diverged; ``result`` holds the simulation up to that point."""

    exit_code = 4

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result
