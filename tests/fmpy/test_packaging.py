"""Packaging from the crates' own metadata: a new FMU crate needs no change
to ``build/``. The example crate ``examples/toy-fmu`` (an integrator,
x' = gain*u) is wired only by its ``[package.metadata.fmu]`` table and its
export macros; ``fmu-build --package toy-fmu`` must find it, build it and
package both standards, fmpy must validate the result, and the simulated
integral must match the closed form. A plain ``fmu-build`` must leave the
example out (``ship = false``)."""
from __future__ import annotations

import pathlib
import subprocess
import zipfile

import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave, fmi2Terminated
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from rig import tool


@pytest.fixture(scope="module")
def toy_dir(tmp_path_factory) -> pathlib.Path:
    out = tmp_path_factory.mktemp("toy")
    p = subprocess.run([tool("fmu-build"), "--host-only", "--package", "toy-fmu", "--out", str(out)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return out


def test_the_example_crate_is_packaged_for_both_standards_and_nothing_else(toy_dir):
    assert sorted(f.name for f in toy_dir.iterdir()) == ["Toy-fmi3.fmu", "Toy.fmu"]
    for name, folder in [("Toy.fmu", "linux64"), ("Toy-fmi3.fmu", "x86_64-linux")]:
        with zipfile.ZipFile(toy_dir / name) as z:
            # The toy declares no resources, so the package has none.
            assert z.namelist() == ["modelDescription.xml", f"binaries/{folder}/Toy.so",
                                    "documentation/index.html"], z.namelist()


@pytest.mark.parametrize("name,version", [("Toy.fmu", "2.0"), ("Toy-fmi3.fmu", "3.0")])
def test_fmpy_validates_the_example_and_reads_its_identifier(toy_dir, name, version):
    path = str(toy_dir / name)
    assert validate_fmu(path) == []
    md = read_model_description(path)
    assert md.fmiVersion == version
    assert md.coSimulation.modelIdentifier == "Toy"
    assert [v.name for v in md.modelVariables if v.name != "time"] == ["u", "gain", "x0", "x", "x_max"]
    # Declared by the model (Model::CAPABILITIES), not by the layer.
    assert md.coSimulation.canGetAndSetFMUstate is True
    assert md.coSimulation.canSerializeFMUstate is False


@pytest.mark.parametrize("name", ["Toy.fmu", "Toy-fmi3.fmu"])
def test_the_example_integrates_as_its_closed_form_says(toy_dir, name):
    # x(t) = x0 + gain*u*t for a constant input: 0.25 + 3 * 0.5 * 1 = 1.75 m.
    r = simulate_fmu(str(toy_dir / name), fmi_type="CoSimulation", stop_time=1.0, output_interval=0.125,
                     start_values={"u": 0.5, "gain": 3.0, "x0": 0.25}, output=["x"])
    for t, x in zip(r["time"], r["x"]):
        assert x == pytest.approx(0.25 + 1.5 * t, rel=0, abs=1e-12), (t, x)
    assert r["time"][-1] == pytest.approx(1.0)


def test_a_plain_build_ships_the_products_without_the_example(tmp_path):
    """Needs the shipped FMUs' host libraries (built by fmu-build before the fmpy tests)."""
    p = subprocess.run([tool("fmu-build"), "--host-only", "--no-cargo", "--out", str(tmp_path)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    # The products: both models in both standards, and the gripper cell of
    # the two as an SSP system; no toy.
    assert sorted(f.name for f in tmp_path.iterdir()) == [
        "GraspCell.ssp", "GripperPlant-fmi3.fmu", "GripperPlant.fmu", "Mechanoreception-fmi3.fmu",
        "Mechanoreception.fmu"]


def test_a_calibration_for_a_model_without_one_is_refused_naming_the_file(tmp_path, toy_dir):
    cal = tmp_path / "calibration.toml"
    cal.write_text("[calib]\n")
    out = tmp_path / "out"
    p = subprocess.run([tool("fmu-build"), "--host-only", "--no-cargo", "--package", "toy-fmu",
                        "--calibration", str(cal), "--out", str(out)], capture_output=True, text=True)
    assert p.returncode == 1
    assert f"{cal}: none of the models packaged (Toy) ships resources/calibration.toml" in p.stderr, p.stderr
    assert not out.exists()


def test_a_bad_calibration_is_refused_by_the_models_own_parser(tmp_path):
    cal = tmp_path / "calibration.toml"
    cal.write_text("[calib]\nS_mm = 58.0\n[wrong]\n")
    out = tmp_path / "out"
    p = subprocess.run([tool("fmu-build"), "--host-only", "--no-cargo", "--calibration", str(cal),
                        "--out", str(out)], capture_output=True, text=True)
    assert p.returncode == 1
    # The message is calibration_file::parse's, through the metadata symbol.
    assert f"{cal}: unknown key or table 'wrong'" in p.stderr, p.stderr
    assert not out.exists()


def _slave(toy_dir, name, cls, tmp_path):
    path = toy_dir / name
    md = read_model_description(str(path))
    unzip = extract(str(path), unzipdir=str(tmp_path / name))
    slave = cls(guid=md.guid, unzipDirectory=unzip, modelIdentifier="Toy", instanceName="toy")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return md, slave, vr


def test_the_models_terminate_request_reaches_an_fmi2_importer(toy_dir, tmp_path, capsys):
    # u = 1 m/s, x_max = 0.5 m: x = 0.25 m after one step of 0.25 s (no
    # request yet), 0.5 m after two (x >= x_max: the model asks to stop).
    md, s, vr = _slave(toy_dir, "Toy.fmu", FMU2Slave, tmp_path)
    s.instantiate()
    try:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([vr["u"], vr["x_max"]], [1.0, 0.5])
        s.exitInitializationMode()
        s.doStep(0.0, 0.25)
        assert s.getBooleanStatus(fmi2Terminated) is False
        s.doStep(0.25, 0.25)
        assert s.getReal([vr["x"]]) == [0.5]
        assert s.getBooleanStatus(fmi2Terminated) is True
        # Copying a state is declared, serializing it is not: refused (an
        # error, so the instance is in Error afterwards and is only freed).
        state = s.getFMUstate()
        s.setFMUstate(state)
        with pytest.raises(Exception):
            s.serializeFMUstate(state)
        assert 'fmi2SerializedFMUstateSize: Toy declares canSerializeFMUstate="false"' in capsys.readouterr().out
    finally:
        s.freeInstance()


def test_the_models_terminate_request_reaches_an_fmi3_importer(toy_dir, tmp_path, capsys):
    md, s, vr = _slave(toy_dir, "Toy-fmi3.fmu", FMU3Slave, tmp_path)
    s.instantiate()
    try:
        s.enterInitializationMode(startTime=0.0)
        s.setFloat64([vr["u"], vr["x_max"]], [1.0, 0.5])
        s.exitInitializationMode()
        _, terminate, _, _ = s.doStep(0.0, 0.25)
        assert terminate is False
        _, terminate, _, last = s.doStep(0.25, 0.25)
        assert (terminate, last) == (True, 0.5)
        state = s.getFMUState()
        s.setFMUState(state)
        with pytest.raises(Exception):
            s.serializeFMUState(state)
        assert 'fmi3SerializedFMUStateSize: Toy declares canSerializeFMUState="false"' in capsys.readouterr().out
    finally:
        s.freeInstance()
