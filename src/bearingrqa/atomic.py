"""Atomic text and JSON writes (temp file + rename): a failed job leaves no partial file behind."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` to ``path`` atomically as UTF-8, with the permissions a plain ``open`` would give
    (0666 less the umask, not mkstemp's 0600); returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".part")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_json(data: dict[str, Any], path: str | os.PathLike) -> Path:
    """Write a JSON document atomically (NaN written as JSON's ``NaN``)."""
    return write_text(path, json.dumps(data, indent=1, default=str))
