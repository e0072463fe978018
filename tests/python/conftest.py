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


# Ending the process. Once every test has run and the summary is printed, the
# pytest process leaves with os._exit(status): its exit status is pytest's own
# (every failure still fails), but the native libraries the tests loaded into it
# (libcosim and FMI Library through libcosimpy, the pythonfmu controller FMU
# whose C++ wrapper embeds CPython, fmpy's loaded FMUs) are not finalised at
# interpreter shutdown. One fresh CI run out of about fifteen aborted there with
# "corrupted double-linked list" after all 30 tests had passed; it was not
# reproduced since and its root cause is not known. EelSwimmer's own library is
# freed inside the tests (fmi2FreeInstance) and checked leak- and error-free by
# tests/valgrind/run.sh, which this shortcut does not affect.
def pytest_sessionfinish(session, exitstatus):
    session.config._eelswimmer_exitstatus = int(exitstatus)


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    status = getattr(config, "_eelswimmer_exitstatus", None)
    if status is not None and os.environ.get("EELSWIMMER_FINALISE") != "1":
        import sys

        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
