"""target/cross-check (made by fmu-build, docs/evidence.md) checked by fmpy's own
cross-check validation, fmpy.cross_check.validate_vendor_repo:

- validate_test_fmu: the folder layout fmus/2.0/cs/linux64/<tool>/<version>/<model>/,
  file sizes (FMU <= 10 MB, others <= 1 MB), modelDescription.xml against the schema,
  FMI version and type from the path, <model>_ref.opt (StartTime, StopTime, StepSize,
  RelTol), <model>_in.csv and <model>_ref.csv (time increasing, every column a variable
  of the FMU);
- validate_cross_check_result: an importer's result (here fmpy's own cross-check run,
  which simulates the FMU with the folder's options and inputs) against
  <model>_ref.csv, with fmpy's band criterion (at most 10 % of the samples outside a
  band of 10 % of the signal's range);
- validate_repo: both, over the whole tree.

The FMI 3.0 archive has its folder too, fmus/3.0/cs/x86_64-linux/...: fmpy validates it
with validate_test_fmu; its cross-check run and validate_repo take FMI 1.0 and 2.0 only,
so the FMI 3 result is simulated here with the folder's options and inputs and judged
by fmpy's own band criterion (fmpy.cross_check.validate_result), each element of an
array variable as a signal.
"""
import os
import shutil
import zipfile
from pathlib import Path

import fmpy
import fmpy.cross_check.cross_check
import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.cross_check.validate_vendor_repo import (validate_cross_check_result, validate_repo,
                                                   validate_test_fmu)
from fmpy.cross_check import validate_result
from fmpy.cross_check.cross_check import cross_check
from fmpy.util import read_csv, read_ref_opt_file, write_csv

ROOT = Path(__file__).resolve().parents[2]
MODEL = "EelSwimmer"
FMU_DIR = Path("fmus", "2.0", "cs", "linux64", "EelSwimmer-fmu-build", "0.1.0", MODEL)
FMU3_DIR = Path("fmus", "3.0", "cs", "x86_64-linux", "EelSwimmer-fmu-build", "0.1.0", MODEL)
LS_REF = "extra/org.fmi-standard.fmi-ls-ref"


@pytest.fixture(scope="module")
def cross_check_root():
    root = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "cross-check"
    for folder in (FMU_DIR, FMU3_DIR):
        if not (root / folder / f"{MODEL}.fmu").is_file():
            pytest.fail(f"{root / folder} not found: run `cargo run --release -p fmu-build` first")
    return root


@pytest.mark.parametrize("folder", [FMU_DIR, FMU3_DIR], ids=["fmi2", "fmi3"])
def test_fmpy_validates_the_exported_fmu_folder(cross_check_root, folder):
    model_dir = cross_check_root / folder
    assert validate_test_fmu(str(model_dir)) == []
    assert sorted(os.listdir(model_dir)) == sorted(
        [f"{MODEL}.fmu", f"{MODEL}_in.csv", f"{MODEL}_ref.csv", f"{MODEL}_ref.opt", "ReadMe.txt"])


@pytest.mark.parametrize("folder", [FMU_DIR, FMU3_DIR], ids=["fmi2", "fmi3"])
def test_fmpy_refuses_a_folder_whose_reference_names_an_unknown_variable(cross_check_root, folder,
                                                                      tmp_path):
    model_dir = tmp_path / folder
    shutil.copytree(cross_check_root / folder, model_dir)
    ref = model_dir / f"{MODEL}_ref.csv"
    ref.write_text(ref.read_text().replace('"head.x"', '"head.q"', 1))
    problems = validate_test_fmu(str(model_dir))
    assert len(problems) == 1 and "head.q" in problems[0]


def _simulate(options):
    """The simulation fmpy's cross-check command runs (fmpy.cross_check.__main__.simulate,
    which parses the command line when imported, hence repeated here)."""
    input = read_csv(options["input_filename"]) if "input_filename" in options else None
    return simulate_fmu(filename=options["fmu_filename"], validate=False,
                        step_size=options["step_size"], stop_time=options["stop_time"],
                        input=input, output=options["output_variable_names"])


def _import_as_fmpy(root: Path, monkeypatch) -> Path:
    """What an importing tool contributes, made by fmpy's own cross-check run
    (fmpy.cross_check.cross_check.cross_check): it simulates the FMU with the folder's
    options and inputs, compares with the reference and writes
    results/2.0/cs/linux64/FMPy/<version>/<exporter path>/ with <model>_out.csv and
    `passed` (or `failed`). Its plot of the result (plotly, and kaleido for the PNG,
    which fetches a browser) is left out: it checks nothing."""
    monkeypatch.setattr(fmpy.cross_check.cross_check, "plot_result", lambda *a, **k: None)
    cross_check(fmus_dir=str(root / "fmus"), report=str(root / "report.html"),
                result_dir=str(root / "results"), simulate=_simulate, tool_name="FMPy",
                tool_version=fmpy.__version__, skip=lambda options: False, readme=None)
    return root.joinpath("results", "2.0", "cs", "linux64", "FMPy", fmpy.__version__,
                         *FMU_DIR.parts[4:])


@pytest.fixture(scope="module")
def repo(cross_check_root, tmp_path_factory):
    """The FMI 2.0 tree, which fmpy's cross-check run and validate_repo take."""
    root = tmp_path_factory.mktemp("xc")
    shutil.copytree(cross_check_root / "fmus" / "2.0", root / "fmus" / "2.0")
    with pytest.MonkeyPatch.context() as monkeypatch:
        return root, _import_as_fmpy(root, monkeypatch)


def test_fmpy_result_passes_the_cross_check_validation(repo):
    root, result_dir = repo
    assert sorted(os.listdir(result_dir)) == [f"{MODEL}_out.csv", "passed"]
    assert validate_cross_check_result(str(result_dir)) == []
    fmu_count, result_count, problems = validate_repo(str(root))
    assert (fmu_count, result_count, problems) == (1, 1, [])


def test_cross_check_validation_refuses_a_result_that_swims_elsewhere(repo, tmp_path):
    root, result_dir = repo
    bad_root = tmp_path / "bad"
    shutil.copytree(root, bad_root)
    bad_dir = bad_root / result_dir.relative_to(root)
    out = read_csv(str(bad_dir / f"{MODEL}_out.csv"))
    out["head.x"] = out["head.x"] * 0.8  # 20 % slower: outside fmpy's 10 % band
    write_csv(str(bad_dir / f"{MODEL}_out.csv"), out)
    problems = validate_cross_check_result(str(bad_dir))
    assert len(problems) == 1 and '"head.x"' in problems[0], problems
    assert np.all(np.isfinite(out["head.x"]))


def test_the_fmi3_folder_holds_the_fmi3_archive_and_its_own_files(cross_check_root, fmu3_path):
    model_dir = cross_check_root / FMU3_DIR
    fmu3 = Path(fmu3_path).read_bytes()
    assert (model_dir / f"{MODEL}.fmu").read_bytes() == fmu3
    with zipfile.ZipFile(fmu3_path) as zf:
        assert (model_dir / f"{MODEL}_ref.csv").read_bytes() == zf.read(f"{LS_REF}/default_ref.csv")
        assert (model_dir / f"{MODEL}_in.csv").read_bytes() == zf.read(f"{LS_REF}/default_in.csv")
    assert "FMI 3.0 co-simulation, x86_64-linux" in (model_dir / "ReadMe.txt").read_text()


def _elements(signals):
    """Each array column as its elements' columns, name[1], name[2], ..., so that
    fmpy's band criterion, written for scalar signals, judges every element."""
    columns = {}
    for name in signals.dtype.names:
        values = np.asarray(signals[name], dtype=float)
        if values.ndim == 1:
            columns[name] = values
        else:
            for k in range(values.shape[1]):
                columns[f"{name}[{k + 1}]"] = values[:, k]
    out = np.zeros(len(signals), dtype=[(n, float) for n in columns])
    for n, v in columns.items():
        out[n] = v
    return out


@pytest.fixture(scope="module")
def fmi3_result(cross_check_root):
    """fmpy's simulation of the FMI 3 folder's FMU with the folder's options and
    inputs (those fmpy can apply: the array input, held at its start value, is
    left out, as fmpy's Input cannot stack it with the scalars), and the reference."""
    model_dir = cross_check_root / FMU3_DIR
    opt = read_ref_opt_file(str(model_dir / f"{MODEL}_ref.opt"))
    reference = read_csv(str(model_dir / f"{MODEL}_ref.csv"))
    stimuli = read_csv(str(model_dir / f"{MODEL}_in.csv"))
    scalars = [n for n in stimuli.dtype.names if stimuli[n].ndim == 1]
    assert all(np.all(stimuli[n] == 0) for n in stimuli.dtype.names if n not in scalars)
    result = simulate_fmu(str(model_dir / f"{MODEL}.fmu"), validate=False,
                          step_size=opt["StepSize"], stop_time=opt["StopTime"],
                          input=stimuli[scalars], output=list(reference.dtype.names[1:]))
    return opt, _elements(result), _elements(reference)


def test_fmpy_result_of_the_fmi3_folder_passes_the_cross_check_band(fmi3_result):
    opt, result, reference = fmi3_result
    assert "torque.bending[9]" in reference.dtype.names  # the arrays' elements are judged too
    assert validate_result(result=result, reference=reference, t_start=opt["StartTime"],
                           t_stop=opt["StopTime"]) is None


def test_the_fmi3_band_refuses_a_result_that_swims_elsewhere(fmi3_result):
    opt, result, reference = fmi3_result
    bad = result.copy()
    bad["head.x"] = bad["head.x"] * 0.8
    problem = validate_result(result=bad, reference=reference, t_start=opt["StartTime"],
                              t_stop=opt["StopTime"])
    assert problem is not None and "head.x" in problem, problem
