"""Where the FMU is, and its unzipped folder (shared by every instance in a process)."""
from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

from fmpy import extract

ARCHIVES = {2: Path("target/fmu/EelSwimmer.fmu"), 3: Path("target/fmu/fmi3/EelSwimmer.fmu")}


class FmuNotFound(FileNotFoundError):
    """No FMU where it was looked for; the message says where that was."""


def find_fmu(path: str | os.PathLike | None = None, version: int = 2) -> Path:
    """The FMU archive: `path` if given, else `$EELSWIMMER_FMU` (FMI 2) or
    `$EELSWIMMER_FMU3` (FMI 3), else the build's archive (`target/fmu/...`) in the
    current directory or the nearest directory above it that has one."""
    if version not in ARCHIVES:
        raise ValueError(f"version = {version!r}: the FMU comes as FMI 2 or FMI 3")
    if path is not None:
        found = Path(path)
        if not found.is_file():
            raise FmuNotFound(f"{found}: no such FMU")
        return found
    variable = "EELSWIMMER_FMU" if version == 2 else "EELSWIMMER_FMU3"
    if os.environ.get(variable):
        return find_fmu(os.environ[variable], version)
    here = Path.cwd().resolve()
    for folder in (here, *here.parents):
        candidate = folder / ARCHIVES[version]
        if candidate.is_file():
            return candidate
    raise FmuNotFound(
        f"no {ARCHIVES[version]} in {here} or above it, and ${variable} is not set: "
        "build the FMU with `cargo run --release -p fmu-build` or pass its path"
    )


@lru_cache(maxsize=None)
def _unzipped(resolved: str, mtime_ns: int) -> str:
    return extract(resolved)


def unzipped(fmu: str | os.PathLike) -> str:
    """The folder the archive is unzipped into, once per archive and version of it
    in this process (a rebuilt archive is unzipped anew)."""
    path = Path(fmu).resolve()
    return str(_unzipped(str(path), path.stat().st_mtime_ns))
