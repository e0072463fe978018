"""Where the FMU is, and its unzipped folder (one per archive content, shared by every
process on the machine)."""
from __future__ import annotations

import hashlib
import io
import os
import shutil
import tempfile
import zipfile
from functools import lru_cache
from pathlib import Path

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
        # Absolute, so that it still names the FMU from another working directory
        # (a spawned worker's).
        return found.resolve()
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
    return unzipped_bytes(Path(resolved).read_bytes())


def unzipped(fmu: str | os.PathLike) -> str:
    """The folder the archive is unzipped into (see `unzipped_bytes`), looked up once
    per archive and version of it in this process."""
    path = Path(fmu).resolve()
    return _unzipped(str(path), path.stat().st_mtime_ns)


def unzipped_bytes(archive: bytes) -> str:
    """The folder an archive's bytes are unzipped into: one per content on the
    machine, `eelswimmer-fmu-<sha256>` in the temporary directory, shared by every
    process (Dask workers, vector environments), so that many processes do not each
    leave a copy of the FMU behind. Made once: each process that finds none unzips
    into a folder of its own and renames it into place, and the first rename wins."""
    key = hashlib.sha256(archive).hexdigest()[:24]
    target = Path(tempfile.gettempdir()) / f"eelswimmer-fmu-{key}"
    if not (target / "modelDescription.xml").is_file():
        staging = Path(tempfile.mkdtemp(prefix=f"{target.name}-", dir=target.parent))
        with zipfile.ZipFile(io.BytesIO(archive)) as z:
            z.extractall(staging)
        try:
            os.rename(staging, target)
        except OSError:  # another process renamed its copy first
            shutil.rmtree(staging, ignore_errors=True)
    return str(target)
