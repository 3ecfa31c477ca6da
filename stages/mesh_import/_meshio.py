"""meshio behind one call that turns any of its failures into an InputError naming the file."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

from models.runtime.errors import InputError


def read(path: Path, file_format: str, what: str):
    import meshio

    said = io.StringIO()
    try:
        # meshio prints warnings on stdout and errors on stderr, and calls sys.exit on some
        # failures (a file it cannot parse): its words become the one line of the error
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(said):
            return meshio.read(path, file_format=file_format)
    except (Exception, SystemExit) as exc:
        text = str(exc).strip() if not isinstance(exc, SystemExit) else ""
        text = text or " ".join(said.getvalue().split()) or type(exc).__name__
        detail = text.splitlines()[0].replace(str(path), path.name)
        raise InputError(path, None, f"a readable {what} file", detail) from None
