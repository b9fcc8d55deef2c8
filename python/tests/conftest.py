"""Shared fixtures: the peristome CLI that the Python results are compared with."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _find_cli():
    """PERISTOME_BIN, else target/release/peristome, else target/debug/peristome (what
    `cargo test` builds), under the repository's target/ or $CARGO_TARGET_DIR."""
    if os.environ.get("PERISTOME_BIN"):
        return Path(os.environ["PERISTOME_BIN"])
    targets = [ROOT / "target"]
    if os.environ.get("CARGO_TARGET_DIR"):
        targets.insert(0, Path(os.environ["CARGO_TARGET_DIR"]))
    for target in targets:
        for profile in ("release", "debug"):
            path = target / profile / "peristome"
            if path.is_file():
                return path
    return None


class Cli:
    def __init__(self, path):
        self.path = path

    def run(self, *args, check=True):
        """Runs the CLI from the repository root; returns the completed process."""
        done = subprocess.run(
            [str(self.path), *map(str, args)],
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=600,
        )
        if check and done.returncode != 0:
            raise AssertionError(f"peristome {' '.join(map(str, args))} failed: {done.stderr}")
        return done

    def json(self, *args):
        return json.loads(self.run(*args, "--json").stdout)


@pytest.fixture(scope="session")
def cli():
    path = _find_cli()
    if path is None:
        message = (
            "no peristome binary: run `cargo build` (or set PERISTOME_BIN) before the "
            "Python tests"
        )
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)
    return Cli(path)
