"""What every planner with a trained checkpoint shares: the fingerprint that names a checkpoint's content in the
result stores (a copy of the file has the same one, any change to it another)."""

from __future__ import annotations

import hashlib
from pathlib import Path


def file_fingerprint(path: Path, length: int = 16) -> str:
    """The first ``length`` hex digits of the SHA-256 of a file (the checkpoint's identity in result stores)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()[:length]
