"""What every command shares: the common options, JSON output and the output folder."""

from __future__ import annotations

import contextlib
import math
import os
import re
import sys

from ..errors import InputError
from ..io.guard import (  # check_output_folder: for the commands
    OutputConflict,
    check_output_folder,  # noqa: F401
    output_folder,
)
from ..io.tables import to_json, write_csv  # noqa: F401 (write_csv: for the commands)
from ..models.cabinet_file import load_cabinet, load_plan_cabinet

#: The library's parameters that commands set by a flag: errors name a parameter as
#: ``name=`` (``units=``), and :func:`flag_text` says the flag instead.
PARAMETER_FLAGS = {"dt": "--dt", "units": "--units", "slide_mass_kg": "--slide-mass",
                   "slide_friction": "--friction", "slide_btus": "--slide-btus",
                   "time_column": "--time-column",
                   "displacement_column": "--displacement-column",
                   "force_column": "--force-column", "velocity_column": "--velocity-column",
                   "normal_load_column": "--normal-load-column",
                   "normal_load_n": "--normal-load",
                   "reversal_threshold_m": "--reversal-threshold",
                   "friction_fit": "--friction-fit", "drift": "--remove-drift",
                   "offset": "--remove-offset"}
_PARAMETER = re.compile(rf"(?<![\w.])({'|'.join(PARAMETER_FLAGS)})=(?!\w)")


def flag_text(message: str) -> str:
    """``message`` with the parameters it names (``units=``) as the flags that set them
    (``--units``)."""
    return _PARAMETER.sub(lambda m: PARAMETER_FLAGS[m[1]], message)


def add_common(parser, out_help="folder for CSV and PNG files", *, cabinet=True):
    """Add ``--config`` (unless the command uses no ``cabinet``), ``--json``, ``--out``
    and ``--force`` to a sub-command parser."""
    if cabinet:
        parser.add_argument("--config", metavar="FILE",
                            help="cabinet file (TOML); default: the paper's cabinet")
    add_json(parser)
    parser.add_argument("--out", metavar="DIR", help=out_help)
    add_force(parser)


def add_json(parser):
    """Add ``--json``: one JSON object on stdout instead of the human summary."""
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object on stdout (messages go to stderr)")


def add_record_options(parser, what="the file"):
    """Add ``--dt`` and ``--units``, for records that do not say their step or units."""
    parser.add_argument("--dt", type=RECORD_STEP_S, metavar="S",
                        help=f"time step [s] of {what} (needed for a one-column text file)")
    parser.add_argument("--units", type=record_units, metavar="UNITS",
                        help=f"units of the values in {what}: {', '.join(_UNITS_TEXT)} "
                             "(needed where it does not say)")


def record_from_args(path, args):
    """Read the record at ``path`` with the ``--dt`` and ``--units`` of ``args``."""
    from ..motions.formats import read_record
    return read_record(path, dt=args.dt, units=args.units)


def cabinet_from_args(args):
    """The cabinet of ``--config`` (the paper's when absent)."""
    return load_cabinet(args.config)


def plan_cabinet_from_args(args):
    """The cabinet in plan of ``--config``'s ``[geometry]``, or None without one."""
    return load_plan_cabinet(args.config)


def add_azimuth_option(parser, what: str, *aliases: str):
    """Add ``--azimuth`` (and ``aliases``): the direction of a one-direction input, for a
    cabinet file with a ``[geometry]`` section (``simulate`` and ``sweep``)."""
    parser.add_argument("--azimuth", *aliases, type=ANGLE_DEG, metavar="DEG",
                        help=f"azimuth of {what} from the cabinet's x axis [deg] (needs a "
                             "cabinet file with a [geometry] section; default 0)")


def refuse_plan_options(args, **given):
    """InputError if a plan-only option was given without a ``[geometry]`` section."""
    for flag, value in given.items():
        if value is not None:
            raise InputError(f"--{flag.replace('_', '-')} needs a cabinet file (--config) "
                             "with a [geometry] section")


def _arg_error(message):
    import argparse
    return argparse.ArgumentTypeError(message)


def emit(args, data: dict, human: str) -> None:
    """Print ``data`` as one JSON object with ``--json``, else the ``human`` summary."""
    if args.json:
        sys.stdout.write(to_json(data) + "\n")
    else:
        sys.stdout.write(human.rstrip("\n") + "\n")


def counted(count: int, noun: str) -> str:
    """``count`` and ``noun``, the noun plural (an added s) unless the count is one:
    "1 case", "3 cases", "0 records"."""
    return f"{count} {noun}" + ("" if count == 1 else "s")


def message(text: str) -> None:
    """A progress or status line on stderr."""
    print(text, file=sys.stderr, flush=True)


def add_force(parser):
    """Add ``--force``: overwrite output names that exist and that cabiso did not write."""
    parser.add_argument("--force", action="store_true",
                        help="overwrite files of the same names that cabiso did not write "
                             "(only the names it writes; nothing else is removed)")


@contextlib.contextmanager
def force_advice():
    """Turn an :class:`~cabiso.io.guard.OutputConflict` into a message that names ``--force``."""
    try:
        yield
    except OutputConflict as exc:
        raise InputError(f"{exc} (--force overwrites it; or choose another name)") from None


@contextlib.contextmanager
def output_dir(path: str | os.PathLike | None, *, force: bool = False):
    """Yield a staging folder whose files are installed in ``path`` if the block succeeds.

    :func:`cabiso.io.guard.output_folder`: cabiso replaces or removes only the files it
    wrote there itself (the folder's manifest lists them); an existing name that is not
    cabiso's is refused with one line unless ``force`` (``--force``). ``None`` yields
    ``None``.
    """
    with force_advice(), output_folder(path, force=force) as staging:
        yield staging


# ---- numeric options: each has a physically sane range, stated in its --help ----

class Number:
    """argparse type: a number in ``[low, high]`` (``[low, high)`` with ``high_open``).

    The help formatter of :mod:`cabiso.cli` adds the range and the unit to the option's
    help, so the text a user reads is the check that is made.
    """

    def __init__(self, low, high, unit: str = "", *, whole: bool = False,
                 high_open: bool = False):
        self.low, self.high, self.unit = low, high, unit
        self.whole, self.high_open = whole, high_open

    def __call__(self, text: str):
        try:
            value = int(text) if self.whole else float(text)
        except ValueError:
            kind = "a whole number" if self.whole else "a number"
            raise _arg_error(f"not {kind}: {text!r}") from None
        if not math.isfinite(value) or value < self.low or value > self.high \
                or (self.high_open and value == self.high):
            raise _arg_error(f"must be in {self}, got {text}")
        return value

    def __str__(self) -> str:
        def show(v):
            return str(v) if self.whole else f"{v:g}"
        end = ")" if self.high_open else "]"
        return f"[{show(self.low)}, {show(self.high)}{end}" + (f" {self.unit}" if self.unit else "")


#: Ranges shared by several commands.
AMPLITUDE_M = Number(1e-9, 10.0, "m")
ACCELERATION_MS2 = Number(1e-6, 1e3, "m/s^2")
FREQUENCY_HZ = Number(1e-3, 1e3, "Hz")
DAMPING_RATIO = Number(0.0, 1.0, high_open=True)
SCALE_FACTOR = Number(1e-6, 1e3)
STROKE_M = Number(1e-4, 10.0, "m")
FREE_VIBRATION_S = Number(0.0, 1e5, "s")
RECORD_STEP_S = Number(1e-6, 10.0, "s")
RTOL = Number(1e-12, 0.1)
ATOL = Number(1e-15, 1e-2)
WORKERS = Number(1, 1024, whole=True)
SEED = Number(0, 2**32 - 1, whole=True)
NORMAL_LOAD_N = Number(0.0, 1e6, "N")
SLIDE_MASS_KG = Number(0.0, 1e3, "kg")
FRICTION_COEFFICIENT = Number(0.0, 1.0, high_open=True)
BTU_COUNT = Number(1, 100, whole=True)
ANGLE_DEG = Number(-360.0, 360.0, "deg")
ORBIT_RATIO = Number(0.0, 1.0)


#: The record units a user may name, as written in plain text (``m/s^2``).
_UNITS_TEXT = ("g", "m/s^2", "cm/s^2", "mm/s^2")


def units_text(units: str) -> str:
    """A record's units (``'m/s2'`` as the readers name them) as written in plain text."""
    return units.replace("/s2", "/s^2")


def record_units(text: str) -> str:
    """argparse type: record units, ``m/s^2`` (or ``m/s2``) -> the readers' name."""
    from ..motions.formats import UNITS
    name = text.replace("/s^2", "/s2")
    if name not in UNITS:
        raise _arg_error(f"must be one of {', '.join(_UNITS_TEXT)}, got {text!r}")
    return name
