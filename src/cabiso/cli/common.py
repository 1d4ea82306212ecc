"""What every command shares: the common options, JSON output and the output folder."""

from __future__ import annotations

import contextlib
import math
import os
import shutil
import sys
import tempfile
from pathlib import Path

from ..config import load_cabinet
from ..errors import InputError
from ..output import to_json, write_csv  # noqa: F401  (re-exported for the commands)


def add_common(parser, out_help="folder for CSV and PNG files"):
    """Add ``--config``, ``--json`` and ``--out`` to a sub-command parser."""
    parser.add_argument("--config", metavar="FILE",
                        help="cabinet file (TOML); default: the paper's cabinet")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object on stdout (messages go to stderr)")
    parser.add_argument("--out", metavar="DIR", help=out_help)


def add_record_options(parser, what="the file"):
    """Add ``--dt`` and ``--units``, for records that do not say their step or units."""
    from ..motions.formats import UNITS
    parser.add_argument("--dt", type=positive, metavar="S",
                        help=f"time step [s] of {what} (needed for a one-column text file)")
    parser.add_argument("--units", choices=UNITS,
                        help=f"units of the values in {what} (needed where it does not say)")


def record_from_args(path, args):
    """Read the record at ``path`` with the ``--dt`` and ``--units`` of ``args``."""
    from ..motions.formats import read_record
    return read_record(path, dt=args.dt, units=args.units)


def cabinet_from_args(args):
    """The cabinet of ``--config`` (the paper's when absent)."""
    return load_cabinet(args.config)


def positive(text: str) -> float:
    """argparse type: a finite number > 0."""
    value = finite(text)
    if value <= 0:
        raise _arg_error(f"must be > 0, got {text}")
    return value


def non_negative(text: str) -> float:
    """argparse type: a finite number >= 0."""
    value = finite(text)
    if value < 0:
        raise _arg_error(f"must be >= 0, got {text}")
    return value


def finite(text: str) -> float:
    """argparse type: a finite number."""
    try:
        value = float(text)
    except ValueError:
        raise _arg_error(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise _arg_error(f"must be finite, got {text}")
    return value


def tolerance(text: str) -> float:
    """argparse type: a relative tolerance, 0 < rtol < 1."""
    value = positive(text)
    if value >= 1:
        raise _arg_error(f"must be < 1, got {text}")
    return value


def positive_int(text: str) -> int:
    """argparse type: a whole number >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise _arg_error(f"not a whole number: {text!r}") from None
    if value < 1:
        raise _arg_error(f"must be >= 1, got {text}")
    return value


def _arg_error(message):
    import argparse
    return argparse.ArgumentTypeError(message)


def emit(args, data: dict, human: str) -> None:
    """Print ``data`` as one JSON object with ``--json``, else the ``human`` summary."""
    if args.json:
        sys.stdout.write(to_json(data) + "\n")
    else:
        sys.stdout.write(human.rstrip("\n") + "\n")


def message(text: str) -> None:
    """A progress or status line on stderr."""
    print(text, file=sys.stderr, flush=True)


#: Marks a folder that cabiso wrote whole, so a re-run may replace it whole.
OUTPUT_MARKER = ".cabiso-output"


def check_out_dir(path: str | os.PathLike) -> Path:
    """Fail early (InputError) unless an output folder can really be made at ``path``.

    The path must not be a file nor lie under one, and the nearest existing folder
    must accept a new entry (tried with a temporary folder: permission bits do not
    stop root, a read-only file system does).
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise InputError(f"{path}: exists and is not a folder")
    parent = path if path.exists() else path.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(f"{path}: {parent} is a file, not a folder")
    try:
        probe = tempfile.mkdtemp(prefix=f".{path.name}.probe.", dir=parent)
    except OSError as exc:
        raise InputError(f"{path}: cannot write there ({exc.strerror or exc})") from None
    os.rmdir(probe)
    return path


@contextlib.contextmanager
def output_dir(path: str | os.PathLike | None):
    """Yield a staging folder that becomes ``path`` only if the block succeeds.

    Everything is written into a temporary folder beside ``path``; at the end it
    replaces ``path`` whole when ``path`` is new, empty or an earlier cabiso output
    (so no stale file of an earlier run survives), and otherwise its files are moved
    into the existing folder one by one. A failure never leaves half-written output.
    ``None`` yields ``None``.
    """
    if path is None:
        yield None
        return
    target = check_out_dir(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    old = None
    try:
        yield staging
        (staging / OUTPUT_MARKER).write_text("written by cabiso; replaced whole on re-run\n")
        ours = target.is_dir() and ((target / OUTPUT_MARKER).exists()
                                    or not any(target.iterdir()))
        if not target.exists() or ours:
            if target.exists():
                old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", dir=target.parent))
                os.replace(target, old / target.name)
            os.replace(staging, target)
        else:
            for item in sorted(staging.rglob("*")):
                dest = target / item.relative_to(staging)
                if item.is_dir():
                    dest.mkdir(exist_ok=True)
                else:
                    os.replace(item, dest)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
