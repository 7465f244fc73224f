"""wire's errors as Python exceptions. Each carries wire's one-line message;
a ScenarioError also the place it names."""


class Error(Exception):
    """Base of every error wire raises."""


class ScenarioError(Error, ValueError):
    """A scenario (or an environment config) that cannot be used.

    str(e) is wire's located message, "file:line:col: key: message";
    e.file, e.line, e.column (1-based, 0 when unknown), e.key and
    e.message hold its parts.
    """

    def __init__(self, text, file="", line=0, column=0, key="", message=""):
        super().__init__(text)
        self.file, self.line, self.column, self.key = file, line, column, key
        self.message = message or text


class ShapeError(Error, ValueError):
    """An array of the wrong shape, or an action index out of range."""


class DTypeError(Error, TypeError):
    """An array of the wrong element type (actions must be integers)."""


class ArgumentError(Error, ValueError):
    """A bad argument: a seed, size, count, camera or policy name wire cannot use."""


class BusyError(Error, RuntimeError):
    """A second thread calling into an environment another thread is inside."""


class ClosedError(Error, RuntimeError):
    """A call on an environment after close()."""


class RenderError(Error, RuntimeError):
    """No off-screen frame could be made (size out of range, Mesa missing)."""


class ScenarioWarning(UserWarning):
    """What a scenario does that is legal but self-defeating (wire validate's warnings)."""
