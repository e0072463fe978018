"""Shared fixtures: the packaged FMU and the `eel` command line, both from this checkout."""
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _target_dir() -> Path:
    return Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


@pytest.fixture(scope="session")
def fmu_path() -> str:
    """target/fmu/EelSwimmer.fmu (or $EELSWIMMER_FMU), as built by fmu-build."""
    path = Path(os.environ.get("EELSWIMMER_FMU", _target_dir() / "fmu" / "EelSwimmer.fmu"))
    if not path.is_file():
        pytest.fail(f"{path} not found: run `cargo run --release -p fmu-build` first")
    return str(path)


@pytest.fixture(scope="session")
def fmu3_path() -> str:
    """target/fmu/fmi3/EelSwimmer.fmu (or $EELSWIMMER_FMU3), the FMI 3.0 archive."""
    path = Path(os.environ.get("EELSWIMMER_FMU3", _target_dir() / "fmu" / "fmi3" / "EelSwimmer.fmu"))
    if not path.is_file():
        pytest.fail(f"{path} not found: run `cargo run --release -p fmu-build` first")
    return str(path)


@pytest.fixture(scope="session")
def eel_binary() -> Path:
    """The release `eel` binary. Built by the same command scripts/test.sh runs before
    pytest (a no-op then): building `-p eel` alone would resolve features differently
    and rebuild the workspace's release artifacts back and forth."""
    cargo = os.environ.get("CARGO", "cargo")
    subprocess.run([cargo, "test", "--workspace", "--release", "--no-run"], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL)
    return _target_dir() / "release" / "eel"


@pytest.fixture(scope="session")
def output_names(fmu_path):
    from fmpy import read_model_description

    md = read_model_description(fmu_path)
    return [v.name for v in md.modelVariables if v.causality == "output"]

