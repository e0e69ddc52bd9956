"""Shared fixtures of the Python suite: the paper car and a way to run the ridespec CLI.

The CLI is the independent door to the same engine that the study and error tests compare
against. `.ci/run` sets RIDESPEC_CLI to the binary that `cargo test` built; without it the tests
run `cargo run -q -p ridespec-cli --` from the repository.
"""

import os
import shlex
import subprocess
from pathlib import Path

import pytest

import ridespec

REPO = Path(__file__).resolve().parents[3]


def cli_command():
    exe = os.environ.get("RIDESPEC_CLI")
    if exe:
        return shlex.split(exe)
    return ["cargo", "run", "-q", "--manifest-path", str(REPO / "Cargo.toml"), "-p", "ridespec-cli", "--"]


@pytest.fixture(scope="session")
def cli():
    """Runs `ridespec ARGS...` and returns the CompletedProcess (stdout, stderr as text)."""
    base = cli_command()

    def run(*args, cwd=None):
        return subprocess.run(
            base + [str(a) for a in args], capture_output=True, text=True, cwd=cwd, timeout=900
        )

    return run


@pytest.fixture()
def car():
    return ridespec.FullCar.paper_ev(battery=(0.3, -0.2))
