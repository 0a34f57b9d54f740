"""Shared fixtures: the repository, the `waveglint` binary (built by `cargo
test --release` or `cargo build --release`), and optional references. With
WAVEGLINT_CI=1 (set by .ci/run) a missing one fails the test instead of
skipping it."""

import os
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


def missing(what: str) -> None:
    """Skips the test, or fails it in CI."""
    if os.environ.get("WAVEGLINT_CI") == "1":
        pytest.fail(f"{what} is missing (WAVEGLINT_CI=1)")
    pytest.skip(f"{what} is missing")


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    return REPO


@pytest.fixture(scope="session")
def waveglint_bin() -> pathlib.Path:
    path = pathlib.Path(os.environ.get("WAVEGLINT_BIN", REPO / "target" / "release" / "waveglint"))
    if not path.exists():
        missing(f"the waveglint binary ({path}; run cargo build --release)")
    return path
