"""Checks on the files a command will write, made before any work: a result is never lost to a
path that cannot be written, and an input is never written over."""
from __future__ import annotations

import os
from pathlib import Path

from tamp.errors import TampError


def check_output_path(out: Path, inputs: list[Path], option: str, expected: str = "a file path") -> None:
    """Raise TampError if writing ``out`` (given as ``option``) would hurt one of ``inputs``
    (by path, or by another name of the same file: a hard link), or cannot succeed."""
    def same(a: Path, b: Path) -> bool:
        try:
            sa, sb = a.stat(), b.stat()
        except OSError:
            return False
        return (sa.st_dev, sa.st_ino) == (sb.st_dev, sb.st_ino)

    if out in inputs or (out.exists() and any(same(out, i) for i in inputs)):
        raise TampError(f"refusing to write {out}: it is one of the input files")
    if out.is_dir():
        raise TampError(f"{option} {out} is a directory", expected=expected)
    parent = out.parent
    if not parent.is_dir():
        raise TampError(f"{option} {out}: the folder {parent} does not exist")
    if (out.exists() and not os.access(out, os.W_OK)) or (not out.exists() and not os.access(parent, os.W_OK)):
        raise TampError(f"{option} {out}: not writable here", expected="a path you may write")
