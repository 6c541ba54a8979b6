"""Atomic output: write a temporary file beside the target, then rename it into place, so that a
failed or interrupted export never leaves a half-written file under the target's name (as
sc_jam and sc_analyze do)."""

from __future__ import annotations

import os
import stat

from .errors import ScpackError


def unfit_target(path: str) -> str:
    """Why `path` cannot be replaced by an atomic write, or "" when it can: only a new name or a
    regular file is ever replaced (os.replace would as readily put a file in place of a device
    such as /dev/null, a FIFO, a socket or a symbolic link). As tools/sc_jam/atomic_file.hpp."""
    if "\0" in path:
        return "the path contains a NUL character"
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return ""
    except OSError:
        return ""  # the write itself reports it
    if stat.S_ISREG(mode):
        return ""
    what = ("a directory" if stat.S_ISDIR(mode) else "a symbolic link" if stat.S_ISLNK(mode)
            else "a character device" if stat.S_ISCHR(mode) else "a block device" if stat.S_ISBLK(mode)
            else "a FIFO" if stat.S_ISFIFO(mode) else "a socket" if stat.S_ISSOCK(mode) else "not a regular file")
    return f"is {what}: only a new file or a regular file is ever replaced"


def same_file(a: str, b: str) -> bool:
    """Whether `a` and `b` name one existing file (by identity, not by name)."""
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):
        return False


def refuse_input(packing, path: str):
    """ScpackError where `path` is the file `packing` was loaded from: an export never replaces
    its source."""
    src = getattr(packing, "path", None)
    if src is not None and same_file(os.fspath(src), path):
        raise ScpackError(f"{path}: is the packing's own file {src}: it is never overwritten; nothing written")


def temp_beside(path: str, suffix: str = "") -> str:
    """A hidden temporary name in the target's folder (same filesystem: the rename is atomic),
    named by the process; `suffix` for writers that choose the format by the file's suffix."""
    folder, name = os.path.split(os.path.abspath(path))
    return os.path.join(folder, f".{name}.tmp.{os.getpid()}{suffix}")


def publish(tmp: str, path: str):
    """Give `tmp` the permissions of a newly created file (some writers create theirs 0640),
    then rename it to `path` (refused with ScpackError where `path` is not a new name or a
    regular file)."""
    why = unfit_target(path)
    if why:
        raise ScpackError(f"{path}: {why}; nothing written")
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    os.replace(tmp, path)


def discard(tmp: str):
    if os.path.exists(tmp):
        os.remove(tmp)
