"""Shared fixtures: the real records of ../shared/records and the real rig data of
../shared/rig-data (skipped when absent)."""

import atexit
import contextlib
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
RECORDS = Path(os.environ.get("CABISO_RECORDS", REPO.parent / "shared" / "records"))
RIG_DATA = Path(os.environ.get("CABISO_RIG_DATA", REPO.parent / "shared" / "rig-data"))


@pytest.fixture(scope="session")
def records_dir() -> Path:
    """The folder of real accelerograms; tests using it skip where it is absent."""
    if not RECORDS.is_dir():
        pytest.skip(f"real records folder {RECORDS} is absent (set CABISO_RECORDS)")
    return RECORDS


@pytest.fixture(scope="session")
def brfd_dir() -> Path:
    """The banded rotary friction device's tests (CC BY-SA 4.0, read where they are,
    never copied); tests using it skip where it is absent."""
    folder = RIG_DATA / "brfd-2022"
    if not folder.is_dir():
        pytest.skip(f"real rig data {folder} is absent (set CABISO_RIG_DATA)")
    return folder


@pytest.fixture(scope="session")
def records_dir_or_none() -> Path | None:
    """The folder of real accelerograms, or None where it is absent."""
    return RECORDS if RECORDS.is_dir() else None


@pytest.fixture(scope="session")
def study_run(tmp_path_factory):
    """``cabiso study --out results --json`` run once from a fresh folder: (the folder,
    the JSON printed, the same as text, stderr). Shared by the study tests and the
    golden-output test, so the suite runs the default study once."""
    from cabiso.cli import main

    folder = tmp_path_factory.mktemp("study")
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.chdir(folder), contextlib.redirect_stdout(stdout), \
            contextlib.redirect_stderr(stderr):
        code = main(["study", "--out", "results", "--json"])
    assert code == 0, stderr.getvalue()
    return folder, json.loads(stdout.getvalue()), stdout.getvalue(), stderr.getvalue()


#: The compiled functions that results pass through: (module, entry function, or a dict
#: of them); ``cabiso.compile_kernels`` compiles them all.
COMPILED = (("integrate.kernel", "INTEGRATE"), ("integrate.kernel3d", "integrate3d"),
            ("integrate.summary", "_summary_pass"), ("motions.oscillator", "_advance_blocks"))


def pytest_sessionstart(session):
    """Compile cabiso's numba functions in a process of their own first when numba's
    on-disk cache of one is missing or older than its source, so that the tests run the
    cached machine code that every installed cabiso runs (``make`` compiles them at
    install). The code numba has just compiled, in the process that compiled it, rounds
    a few results (energy integrals, a transmissibility) differently in the last digit,
    which the golden outputs would report."""
    import importlib

    for name, entry in COMPILED:
        module = importlib.import_module(f"cabiso.{name}")
        source = Path(module.__file__).stat().st_mtime
        found = getattr(module, entry)
        for dispatcher in found.values() if isinstance(found, dict) else (found,):
            index = Path(dispatcher._cache._cache_file._index_path)
            if not index.exists() or index.stat().st_mtime < source:
                subprocess.run([sys.executable, "-c",
                                "import cabiso; cabiso.compile_kernels()"], check=True)
                return


def pytest_unconfigure(config):
    """openseespy's library prints "Process 0 Terminating" on stderr when the process
    exits, after pytest's summary: once Python has finished, send stderr to /dev/null."""
    if "openseespy.opensees" in sys.modules:
        atexit.register(_silence_stderr)


def _silence_stderr():
    sys.stderr.flush()
    os.dup2(os.open(os.devnull, os.O_WRONLY), 2)
