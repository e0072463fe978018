"""The reference results inside EelSwimmer.fmu (FMI-LS-REF layout, docs/evidence.md),
rerun by fmpy from the FMU alone: the manifest names the experiments file, which names
the stimuli and the references; fmpy simulates the experiment with those stimuli and
its outputs match the references. The same for the FMI 3.0 archive, whose files are
its own (recorded through FMI 3.0, an array variable one column of space-separated
elements, as fmpy reads and writes one).

Tolerance: within REL_TOL of each signal's range (a constant signal: of 1). fmpy's own
communication points differ from fmu-build's in the last bit, which the 20 s
integration carries to about 1e-13 of a range (measured 6.5e-14 on linux64)."""
import xml.etree.ElementTree as ET
import zipfile
from pathlib import PurePosixPath

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.util import read_csv

LS_REF = PurePosixPath("extra/org.fmi-standard.fmi-ls-ref")
LS_NS = "http://fmi-standard.org/fmi-ls-manifest"
EXPERIMENTS_TYPE = "application/x-ma-ls-experiments"
REL_TOL = 1e-9


def _csv(zf, member, tmp_path):
    path = tmp_path / PurePosixPath(member).name
    path.write_bytes(zf.read(str(member)))
    return read_csv(str(path))


@pytest.fixture(scope="module", params=["fmi2", "fmi3"])
def archive(request):
    """The FMI 2.0 archive, then the FMI 3.0 one."""
    return request.getfixturevalue("fmu_path" if request.param == "fmi2" else "fmu3_path")


@pytest.fixture(scope="module")
def archived(archive, tmp_path_factory):
    """Every experiment of the manifest, with its stimuli and references."""
    tmp = tmp_path_factory.mktemp("lsref")
    with zipfile.ZipFile(archive) as zf:
        manifest = ET.fromstring(zf.read(str(LS_REF / "fmi-ls-manifest.xml")))
        found = []
        for related in manifest.iter("Related"):
            if related.get("type") != EXPERIMENTS_TYPE:
                continue
            for e in ET.fromstring(zf.read(str(LS_REF / related.get("source")))).iter("Experiment"):
                found.append({
                    "experiment": e,
                    "role": related.get("role"),
                    "stimuli": _csv(zf, LS_REF / e.find("Stimuli").get("source"), tmp),
                    "references": _csv(zf, LS_REF / e.find("References").get("source"), tmp),
                })
    return manifest, found


def test_manifest_is_the_fmi_ls_ref_one(archived):
    manifest, experiments = archived
    assert manifest.tag == "fmiReferences"
    assert manifest.get(f"{{{LS_NS}}}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
    assert manifest.get(f"{{{LS_NS}}}fmi-ls-version") == "1.0.0-alpha.1"
    assert [x["role"] for x in experiments] == ["experiment/smoke-test"]


def test_references_hold_every_output_and_stimuli_every_input(archived, archive):
    md = read_model_description(archive)
    (x,) = archived[1]
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    assert list(x["references"].dtype.names) == ["time"] + outputs
    assert list(x["stimuli"].dtype.names) == ["time"] + inputs
    e = x["experiment"]
    d = md.defaultExperiment
    assert (float(e.get("startTime")), float(e.get("stopTime")), float(e.get("stepSize"))) == \
        (float(d.startTime), float(d.stopTime), float(d.stepSize))


def _scalar_stimuli(stimuli, fmu_path):
    """The stimuli fmpy can apply: its Input stacks every input signal into one
    table, which an array column (FMI 3's gait.curvature) cannot join. The arrays
    left out are held at their start values, as the FMU starts them."""
    md = read_model_description(fmu_path)
    starts = {v.name: v.start for v in md.modelVariables if v.causality == "input"}
    arrays = [n for n in stimuli.dtype.names[1:] if stimuli[n].ndim > 1]
    for name in arrays:
        start = np.array([float(x) for x in str(starts[name]).split()])
        assert np.all(stimuli[name] == start), name
    return stimuli[[n for n in stimuli.dtype.names if n not in arrays]]


def _rerun(fmu_path, x):
    e = x["experiment"]
    step = float(e.get("stepSize"))
    ref = x["references"]
    result = simulate_fmu(fmu_path, start_time=float(e.get("startTime")),
                          stop_time=float(e.get("stopTime")), step_size=step,
                          output_interval=step, input=_scalar_stimuli(x["stimuli"], fmu_path),
                          output=list(ref.dtype.names[1:]))
    rows = np.searchsorted(result["time"], ref["time"] - step / 2)
    np.testing.assert_allclose(result["time"][rows], ref["time"], rtol=0, atol=1e-9)
    return result[rows]


def _worst_relative_deviation(result, ref):
    worst = {}
    for name in ref.dtype.names[1:]:
        r = ref[name]
        scale = np.ptp(r) if np.ptp(r) > 0 else 1.0
        worst[name] = float(np.max(np.abs(result[name].astype(float) - r)) / scale)
    return worst


def test_fmpy_reruns_the_experiment_and_matches_the_references(archived, archive):
    (x,) = archived[1]
    worst = _worst_relative_deviation(_rerun(archive, x), x["references"])
    bad = {n: w for n, w in worst.items() if w > REL_TOL}
    assert not bad, bad
    print(f"largest deviation {max(worst.values()):.3g} of a range ({max(worst, key=worst.get)})")


def test_the_comparison_fails_on_altered_references(archived, archive):
    (x,) = archived[1]
    altered = x["references"].copy()
    altered["head.y"][100] += 1e-6 * np.ptp(altered["head.y"])
    worst = _worst_relative_deviation(_rerun(archive, x), altered)
    assert worst["head.y"] > REL_TOL
    assert all(w <= REL_TOL for n, w in worst.items() if n != "head.y")
