"""The FMI cross-check files (crosscheck/) as the recorded regression reference.

- ``scripts/crosscheck.py`` assembles the cross-check tree from the packaged
  FMUs, and fmpy's own cross-check validation finds nothing wrong with it:
  ``validate_test_fmu`` on every test FMU directory (both FMI versions, every
  platform), ``validate_repo`` on the tree, ``validate_cross_check_result``
  on fmpy's results, and ``python -m fmpy.cross_check --simulate`` passes
  every FMI 2.0 FMU it runs;
- each FMU, simulated by fmpy with its ``_in.csv``, reproduces its
  ``_ref.csv`` within the tolerances below; a reference moved by more than
  a tolerance, or a model fed 1 Pa more, fails the comparison;
- the FMI 2.0 and 3.0 packages give bit-identical outputs on those inputs;
- the files are what they claim: Mechanoreception's inputs are the plant's
  recorded gauge sensors made absolute (its default), the grasp makes and
  loses contact, and the files obey the cross-check's CSV rules.

Tolerances. The reference was recorded on one machine and is checked on
another (CI's fresh one). The one legitimate source of difference between
them is the platform's libm, within about 1 ulp of the true value, whose
last bit may differ between builds and platforms; tests/cross measures what
that does to each FMU across linux64, win64 and aarch64-linux:
- Mechanoreception: stable filters damp it; the worst measured is 6.5 ulp
  of an output's full scale. The tolerance is 64 ulp of each output's full
  scale over the run (1.4e-14 relative), ten times that.
- GripperPlant integrates an ODE whose trajectories drift apart from a
  last-bit difference; over 2 s the worst measured is 8e-12 of full scale.
  The tolerance is 1e-9 of each output's full scale, a hundred times that
  and far below one sensor quantisation step (98 Pa on P1, P2).
- Booleans and time must agree exactly.
Everything else that moves an output is a change of behaviour, and must
fail: ``test_a_tiny_change_of_input_fails`` shows that 1 Pa on P2 (a
hundredth of a quantisation step) or 1 um of object width does. fmpy's own
comparison (``validate_result``: a band of 10 % of a signal's range, 21
samples wide) is far looser; it judges the cross-check results, not
regressions.
"""
from __future__ import annotations

import importlib.util
import pathlib
import re
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.cross_check import validate_result
from fmpy.cross_check.validate_vendor_repo import (validate_cross_check_result, validate_repo,
                                                    validate_test_fmu)
from fmpy.util import read_ref_opt_file

ROOT = pathlib.Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("crosscheck", ROOT / "scripts" / "crosscheck.py")
xc = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(xc)

#: fmpy's cross-check module imports from scipy.ndimage.filters, which
#: scipy deprecates; not this project's to fix.
pytestmark = pytest.mark.filterwarnings("ignore:Please import:DeprecationWarning")

ULPS = 64
PLANT_REL = 1e-9
#: The platforms fmpy's validate_repo knows (it skips the others).
FMPY_PLATFORMS = {"c-code", "darwin64", "linux32", "linux64", "win32", "win64"}


def tolerance(model: str, ref: np.ndarray) -> float:
    """The largest deviation allowed on one output (see the module's docstring)."""
    scale = float(np.max(np.abs(ref)))
    return ULPS * float(np.spacing(scale)) if model == "Mechanoreception" else PLANT_REL * scale


def regressions(model: str, result: np.ndarray, reference: np.ndarray) -> list[str]:
    """Where ``result`` leaves ``reference`` by more than the tolerances; empty if nowhere."""
    problems = []
    if result.shape != reference.shape:
        return [f"{len(result)} samples, the reference {len(reference)}"]
    if not np.array_equal(result["time"], reference["time"]):
        return ["the sample times differ"]
    for name in reference.dtype.names[1:]:
        got, ref = result[name].astype(float), reference[name]
        if name in xc.BOOLEAN:
            bad = np.nonzero(got != ref)[0]
            if len(bad):
                problems.append(f"{name} differs at {len(bad)} samples, first t = {reference['time'][bad[0]]:g} s")
            continue
        tol = tolerance(model, ref)
        err = np.abs(got - ref)
        if not np.all(err <= tol):  # NaN fails too
            k = int(np.nanargmax(np.where(np.isnan(err), np.inf, err)))
            problems.append(f"{name} is off by {err[k]:.3g} at t = {reference['time'][k]:g} s "
                            f"(tolerance {tol:.3g}, {int(np.sum(~(err <= tol)))} samples out)")
    return problems


def ref_files(model: str):
    d = xc.REF_DIR / model
    return (xc.read_csv(d / f"{model}_in.csv"), xc.read_csv(d / f"{model}_ref.csv"),
            read_ref_opt_file(str(d / f"{model}_ref.opt")))


def packaged(version: str, model: str) -> pathlib.Path:
    try:
        return xc.fmu_file(xc.FMU_DIR, version, model)
    except SystemExit as e:
        pytest.fail(str(e), pytrace=False)


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    """The assembled tree (fmus/ and this platform's results/), as demo.sh writes it."""
    out = tmp_path_factory.mktemp("xc") / "crosscheck"
    for version in xc.VERSIONS:
        for model in xc.MODELS:
            packaged(version, model)
    dirs = xc.assemble(xc.FMU_DIR, out)
    return out, dirs


def model_dirs(tree, version=None, model=None):
    out, dirs = tree
    return [d for d in dirs if (version is None or d.parts[-6] == version) and (model is None or d.name == model)]


# --- the tree and fmpy's cross-check validation --------------------------------------------


def test_tree_has_one_directory_per_platform_binary(tree):
    out, _ = tree
    for version, (_, folders) in xc.VERSIONS.items():
        for model in xc.MODELS:
            with zipfile.ZipFile(packaged(version, model)) as z:
                binaries = {n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") >= 2}
            got = {d.parts[-4] for d in model_dirs(tree, version, model)}
            assert got == {folders[b] for b in binaries}, (version, model)
            assert xc.HOST[version] in got
            for d in model_dirs(tree, version, model):
                assert d.relative_to(out).parts == ("fmus", version, "cs", d.parts[-4], xc.TOOL, xc.tool_version(), model)
                assert sorted(p.name for p in d.iterdir()) == sorted(
                    [f"{model}.fmu", f"{model}_in.csv", f"{model}_ref.csv", f"{model}_ref.opt", "README.md"])
                # no notCompliantWithLatestRules marker: the files comply
                assert (d / f"{model}.fmu").read_bytes() == packaged(version, model).read_bytes()


def test_validate_test_fmu_is_clean_everywhere(tree):
    """fmpy's check of an exporter's submission: sizes, the model
    description, FMI version and type against the path, the _ref.opt and the
    CSV variable names. Run on every directory (validate_repo below only
    reaches FMI 2.0 on the platforms it knows)."""
    for d in model_dirs(tree):
        problems = validate_test_fmu(str(d))
        print(f"validate_test_fmu({d.relative_to(tree[0])}) = {problems}")
        assert problems == [], d


def test_validate_repo_is_clean(tree, capsys):
    out, dirs = tree
    fmu_count, result_count, problems = validate_repo(str(out))
    print(f"validate_repo: {fmu_count} FMUs, {result_count} results, problems {problems}")
    assert problems == []
    assert fmu_count == len(dirs)
    assert result_count == len(xc.VERSIONS) * len(xc.MODELS)


def test_results_passed_and_validate(tree):
    out, _ = tree
    results = sorted(p.parent for p in (out / "results").rglob("passed"))
    assert len(results) == len(xc.VERSIONS) * len(xc.MODELS)
    assert not list((out / "results").rglob("failed"))
    for r in results:
        assert validate_cross_check_result(str(r)) == [], r


def test_fmpy_cross_check_module_passes_every_fmi2_fmu(tree, tmp_path):
    """``python -m fmpy.cross_check --simulate`` as an importing vendor runs
    it: it simulates FMI 1.0/2.0 only, with its own step choice (the FMU's
    default step, doubled to at most 1000 steps: 1 ms here), and writes an
    HTML table, one row per FMU. (Without --result_dir: its result plots
    need plotly, which the project does not install.)"""
    out, _ = tree
    report = tmp_path / "report.html"
    p = subprocess.run([sys.executable, "-m", "fmpy.cross_check", "--fmus_dir", str(out / "fmus"),
                        "--report", str(report), "--simulate"], capture_output=True, text=True, timeout=900)
    print(p.stdout[-3000:], p.stderr[-3000:])
    assert p.returncode == 0 and p.stdout.rstrip().endswith("Done.")
    rows = re.findall(r"<tr><td>([^<]*)</td>(.*?)</tr>", report.read_text(), re.S)
    assert sorted(pathlib.Path(r).name for r, _ in rows) == sorted(d.name for d in model_dirs(tree, "2.0"))
    for root, cells in rows:
        labels = re.findall(r'<span class="label label-(\w+)"(?: title="([^"]*)")?>([^<]*)</span>', cells)
        print(pathlib.Path(root).relative_to(out), labels)
        model = pathlib.Path(root).name
        # model description, _ref.opt, _in.csv, _ref.csv, documentation, simulation, result
        assert [(kind, text) for kind, _, text in labels][:3] == [("success", "valid"), ("success", "valid"),
                                                                   ("success", f"{len(xc.ESTIMATOR_INPUTS if model == 'Mechanoreception' else xc.PLANT_INPUTS) + 1} &times; 1000")]
        assert [kind for kind, _, _ in labels[4:]] == ["success"] * 3 and labels[6][2] == "100 %", labels
        # The _ref.csv is read, but marked: this fmpy reads a reference with
        # every output of the FMU, and names the first one missing; the rules
        # recommend at most ten, the important ones.
        md = read_model_description(str(packaged("2.0", model)))
        missing = next(v.name for v in md.modelVariables if v.causality == "output" and v.name not in xc.REF_OUTPUTS[model])
        assert labels[3] == ("warning", f"'{missing}'", f"{len(xc.REF_OUTPUTS[model]) + 1} &times; 1000"), labels


# --- the regression reference ------------------------------------------------------------


@pytest.mark.parametrize("version", xc.VERSIONS)
@pytest.mark.parametrize("model", xc.MODELS)
def test_reproduces_the_reference(model, version):
    inputs, reference, opt = ref_files(model)
    res = xc.simulate(packaged(version, model), inputs, reference.dtype.names[1:], opt)
    assert regressions(model, res, reference) == []
    # fmpy's own, looser judgement agrees
    assert validate_result(result=res, reference=reference, t_start=opt["StartTime"], t_stop=opt["StopTime"]) is None


@pytest.mark.parametrize("model", xc.MODELS)
def test_fmi2_and_fmi3_are_bit_identical(model):
    inputs, _, opt = ref_files(model)
    md = read_model_description(str(packaged("2.0", model)))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    r2 = xc.simulate(packaged("2.0", model), inputs, outputs, opt)
    r3 = xc.simulate(packaged("3.0", model), inputs, outputs, opt)
    assert len(r2) == len(r3) == round(opt["StopTime"] / opt["StepSize"]) + 1
    for name in ["time"] + outputs:
        a, b = r2[name], r3[name]
        assert a.dtype == b.dtype and a.tobytes() == b.tobytes(), f"{model}.{name}: FMI 2.0 and 3.0 differ"


@pytest.mark.parametrize("model", xc.MODELS)
def test_a_perturbed_reference_fails(model):
    """The comparison can fail: the reference moved by twice the tolerance at
    one sample, or one Boolean flipped, is caught; moved by half of it, not."""
    inputs, reference, opt = ref_files(model)
    res = xc.simulate(packaged("2.0", model), inputs, reference.dtype.names[1:], opt)
    reals = [n for n in reference.dtype.names[1:] if n not in xc.BOOLEAN]
    bools = [n for n in reference.dtype.names[1:] if n in xc.BOOLEAN]
    k = len(reference) // 2
    for name in reals:
        tol = tolerance(model, reference[name])
        assert tol > 0, name
        for factor, fails in ((2.0, True), (0.5, False)):
            moved = reference.copy()
            moved[name][k] += factor * tol
            found = regressions(model, res, moved)
            assert bool(found) == fails, (name, factor, found)
            if fails:
                assert len(found) == 1 and found[0].startswith(f"{name} is off by")
    for name in bools:
        flipped = reference.copy()
        flipped[name][k] = 1.0 - flipped[name][k]
        assert regressions(model, res, flipped) == [f"{name} differs at 1 samples, first t = {reference['time'][k]:g} s"]
    # fmpy's band test catches a gross change: the first output offset by 30 % of its range
    moved = reference.copy()
    first = reals[0]
    moved[first] += 0.3 * (np.max(reference[first]) - np.min(reference[first]))
    assert validate_result(result=res, reference=moved, t_start=opt["StartTime"], t_stop=opt["StopTime"]) == \
        f'More than 10% of the samples outside epsilon band for variable "{first}"'


@pytest.mark.parametrize("model, column, delta", [("Mechanoreception", "P2", 1.0),
                                                  ("GripperPlant", "object_half_width", 1e-6)])
def test_a_tiny_change_of_input_fails(model, column, delta):
    """A change of behaviour far below what the sensors resolve (1 Pa on P2
    from 0.3 s on; 1 um of object width) moves the outputs beyond the
    tolerances."""
    inputs, reference, opt = ref_files(model)
    changed = inputs.copy()
    changed[column][changed["time"] >= 0.3] += delta
    res = xc.simulate(packaged("2.0", model), changed, reference.dtype.names[1:], opt)
    found = regressions(model, res, reference)
    print("\n".join(found))
    assert found


# --- what the files are ----------------------------------------------------------------


@pytest.mark.parametrize("model", xc.MODELS)
def test_files_follow_the_cross_check_rules(model):
    d = xc.REF_DIR / model
    md = read_model_description(str(packaged("2.0", model)))
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    inp, ref, opt = ref_files(model)
    assert opt == {"StartTime": 0.0, "StopTime": 0.999, "StepSize": 1e-3, "RelTol": 1e-9}
    for name in (f"{model}_in.csv", f"{model}_ref.csv", f"{model}_ref.opt", "README.md"):
        assert (d / name).stat().st_size < 1e6, name  # Appendix B: at most 1 MB
    for table, names in ((inp, inputs), (ref, outputs)):
        header = (d / f"{model}_{'in' if table is inp else 'ref'}.csv").read_text().splitlines()[0]
        assert header == ",".join(f'"{n}"' for n in table.dtype.names)  # quoted names
        assert table.dtype.names[0] == "time" and set(table.dtype.names[1:]) <= set(names)
        assert np.all(np.diff(table["time"]) > 0)
        assert table["time"][0] == opt["StartTime"] and table["time"][-1] == opt["StopTime"]
        for n in table.dtype.names[1:]:
            assert np.all(np.isfinite(table[n])), n
            if n in xc.BOOLEAN:
                assert set(np.unique(table[n])) <= {0.0, 1.0}, n
    assert list(inp.dtype.names[1:]) == inputs  # every input, in the model description's order
    assert len(ref.dtype.names) - 1 <= 10  # at most ten variables, as recommended


def test_estimator_inputs_are_the_plants_sensors_made_absolute():
    """The pair is consistent with both FMUs' defaults: the plant's sensors
    read gauge, the estimator takes absolute pressure at the same
    atmosphere, so its P1, P2 are the plant's plus p_atm, sample for sample,
    and its valve states are the plant's."""
    plant = {v.name: v for v in read_model_description(str(packaged("2.0", "GripperPlant"))).modelVariables}
    est = {v.name: v for v in read_model_description(str(packaged("2.0", "Mechanoreception"))).modelVariables}
    assert plant["sensor.gauge"].start in ("true", True) and est["gauge_inputs"].start in ("false", False)
    p_atm = float(est["p_atm"].start)
    assert p_atm == float(plant["gas.p_atm"].start) == xc.P_ATM
    plant_in, plant_ref, _ = ref_files("GripperPlant")
    est_in, _, _ = ref_files("Mechanoreception")
    assert np.array_equal(est_in["time"], plant_ref["time"])
    assert np.array_equal(est_in["P1"], plant_ref["P1"] + p_atm)
    assert np.array_equal(est_in["P2"], plant_ref["P2"] + p_atm)
    for name in ("valve_inflate", "valve_exhaust", "gravity_dir"):
        assert np.array_equal(est_in[name], plant_in[name]), name


def test_the_grasp_touches_holds_and_loses_the_object():
    """The reference shows the behaviour: the plant's fingers close on the
    spring and lose it when it is pulled out; the estimator sees the contact
    within the README's 15 ms onset target and reads a force near the
    plant's while the grasp is sealed (uncalibrated package: the paper's
    constants)."""
    plant_in, plant, _ = ref_files("GripperPlant")
    _, est, _ = ref_files("Mechanoreception")
    t = plant["time"]
    touch = np.nonzero(np.diff(plant["true_contact"]) > 0)[0] + 1
    loss = np.nonzero(np.diff(plant["true_contact"]) < 0)[0] + 1
    assert len(touch) == 1 and len(loss) == 1
    pulled = t[np.nonzero(np.diff(plant_in["object_present"]) < 0)[0][0] + 1]
    assert t[loss[0]] - pulled < 3e-3, "contact ends when the object is pulled out"
    onset = t[np.nonzero(est["contact"] > 0)[0][0]]
    assert 0 <= onset - t[touch[0]] <= 15e-3
    held = (t > xc.T_HOLD - 0.2) & (t < pulled)
    assert np.min(plant["true_F_e"][held]) > 2.5
    assert abs(np.mean(est["F_e"][held] - plant["true_F_e"][held])) < 0.5
    assert est["at_stop"][t > pulled].any(), "the fingers close onto the stop once the object is gone"
    assert plant["P1"].max() > xc.P_TARGET - xc.P_BAND and plant["P1"][-1] < 0.2 * plant["P1"].max()


def test_the_readmes_figures_are_the_references():
    """The model READMEs quote times from the references; a regenerated
    reference must bring them along."""
    _, plant, _ = ref_files("GripperPlant")
    _, est, _ = ref_files("Mechanoreception")
    t = plant["time"]
    edge = lambda x, sign: t[np.nonzero(np.diff(x) * sign > 0)[0][0] + 1]
    text = (xc.REF_DIR / "GripperPlant" / "README.md").read_text()
    m = re.search(r"touch the spring at ([\d.]+) s and lose it at ([\d.]+) s", " ".join(text.split()))
    assert m and (float(m[1]), float(m[2])) == (edge(plant["true_contact"], 1), edge(plant["true_contact"], -1))
    text = " ".join((xc.REF_DIR / "Mechanoreception" / "README.md").read_text().split())
    m = re.search(r"reports contact (\d+) ms after .* a contact loss at ([\d.]+) s", text)
    onset = est["time"][np.nonzero(est["contact"] > 0)[0][0]]
    assert m and int(m[1]) == round((onset - edge(plant["true_contact"], 1)) * 1e3)
    assert float(m[2]) == edge(est["contact_lost"], 1)


def test_script_help_names_update():
    p = subprocess.run([sys.executable, str(ROOT / "scripts" / "crosscheck.py"), "--help"],
                       capture_output=True, text=True, check=True)
    assert "--update" in p.stdout and "target/crosscheck" in p.stdout


def test_assembly_refuses_to_replace_another_directory(tmp_path):
    """The tree's directory is replaced on every run; a directory that is no
    tree (given by mistake) is left alone, with an error naming it."""
    keep = tmp_path / "notes"
    keep.mkdir()
    (keep / "mine.txt").write_text("not a cross-check tree")
    with pytest.raises(SystemExit, match=f"{keep} exists and is no cross-check tree"):
        xc.assemble(xc.FMU_DIR, keep)
    assert (keep / "mine.txt").read_text() == "not a cross-check tree"
