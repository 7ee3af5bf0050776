"""Shared fixtures. Real data lives beside the checkout in ../shared/data (never copied in)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("UNDERGROWTH_DATA", REPO.parent / "shared" / "data"))


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """The shared real-data folder; tests that need it are skipped, saying so, when absent."""
    if not DATA.is_dir():
        pytest.skip(f"real data folder {DATA} is absent (set UNDERGROWTH_DATA to point to it)")
    return DATA
