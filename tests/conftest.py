"""Shared fixtures: the real records of ../shared/records (skipped when absent)."""

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
RECORDS = Path(os.environ.get("CABISO_RECORDS", REPO.parent / "shared" / "records"))


@pytest.fixture(scope="session")
def records_dir() -> Path:
    """The folder of real accelerograms; tests using it skip where it is absent."""
    if not RECORDS.is_dir():
        pytest.skip(f"real records folder {RECORDS} is absent (set CABISO_RECORDS)")
    return RECORDS
