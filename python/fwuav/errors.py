"""Bad-input errors and the one-line messages of the command-line tools."""

import sys

PROG = "fwuav plot"


class InputError(Exception):
    """Bad input (a missing, unreadable or malformed file): exit status 2, one line on stderr.

    The message names the offending path (and line or column where known).
    """


def warn(msg: str, prog: str = PROG) -> None:
    """Write ``PROG: warning: msg`` to stderr."""
    sys.stderr.write("%s: warning: %s\n" % (prog, msg))


def error_line(exc: BaseException, prog: str = PROG) -> str:
    """The one-line ``PROG: error: ...`` message for an exception (first line only)."""
    text = str(exc).splitlines()
    return "%s: error: %s\n" % (prog, text[0] if text else type(exc).__name__)
