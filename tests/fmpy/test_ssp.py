"""GraspCell.ssp, the gripper cell as an SSP 1.0 system (written by
fmu-build beside the FMUs, build/src/ssp.rs).

- The SSD is valid against the SSP 1.0 schema (the XSD files fmpy ships) and
  holds the two FMUs as packaged.
- Its wiring is what the model descriptions imply, derived here again with
  fmpy's reader: each estimator input fed by the plant output of its name,
  the commands both take left open for the master, and the parameters that
  make the pair consistent (gauge readings, the plant's atmosphere).
- libcosim runs the file (``CosimExecution.from_ssp_file``) on a scripted
  grasp, and its outputs are those of the scripted fmpy master
  (:func:`cosim.cosimulate`) given the SSD's parameter values.
- fmpy's own SSP master (``fmpy.ssp.simulation.simulate_ssp``) runs the
  file, with the limits stated in the README.

The bound of the libcosim comparison, derived. Both masters step both FMUs
at the SSD's base step (1 ms) from the same start values, and the FMUs are
deterministic (the plant's sensor noise comes from its seed). They differ
only in when an output reaches an input: libcosim's fixed-step algorithm
steps every slave over [t_k, t_k+1] and then transfers (Jacobi), so the
estimator's step k reads the plant's sensors at t_k; the fmpy master steps
the plant first (Gauss-Seidel) and hands the estimator the readings at
t_k+1. Shifting the libcosim estimator by one step, and giving it the valve
commands of one step earlier, makes both run the same arithmetic on the same
inputs, so the bound is zero: bit-for-bit equality. Its step 0 (the t = 0
sample, which the fmpy master never shows the estimator) is refused by
holding P1 at NaN for that one step, which the estimator rejects without
touching its state. A one-step misalignment would differ by a step of
motion, and the test checks that such a shift is detectable.

One difference remains, in the plant's ground truth only: the two masters'
communication points are not the same floating-point numbers. libcosim's
are integer nanoseconds (k * 10^6 ns), the fmpy master's are running sums
t += 1e-3 s, whose rounding error after n = 3000 steps is at most about
n * eps * t_end = 3000 * 1.1e-16 * 3 s = 1e-12 s. The plant steps to the end
point it is given (plant/src/fmu.rs), so its step sizes differ by at most
about 2e-12 s in 1e-3 s: 2e-9 relative. Its states depend smoothly on the
step size (an integration of smooth dynamics over a fixed interval), so its
continuous outputs may differ by a few 1e-9 of their magnitude; the test
allows PLANT_RTOL = 1e-8 of each signal's largest magnitude. Its sensor
readings P1, P2 are 12-bit samples (about 100 Pa a step) and do not see a
1e-7 Pa change, so they, and everything the estimator computes from them,
must be bit-identical.
"""
from __future__ import annotations

import pathlib
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from lxml import etree

from conftest import FMU_DIR, fmu_path
from cosim import ESTIMATOR_FMU, Scenario, cosimulate
from faults import F_BAR

SSP = FMU_DIR / "GraspCell.ssp"
NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
      "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations"}
NS_PER_S = 1_000_000_000
#: The plant's continuous ground truth, relative to each signal's largest
#: magnitude (derived in the module docstring).
PLANT_RTOL = 1e-8

#: The scripted grasp: rest with the exhaust open, 120 ms of inflation, a
#: sealed hold on a spring object, release. (from, inflate, exhaust)
SCHEDULE = [(0.0, False, True), (0.5, True, False), (0.62, False, False), (2.5, False, True)]
T_END = 3.0
PLANT_PARAMS = {"object.kind": 1, "sensor.seed": 7}
PLANT_INPUTS = {"object_present": True, "object_half_width": 0.025, "F_push": 0.0,
                "rig_enable": False, "rig_y": 0.0, "gravity_dir": 1.0}


def valves(t: float) -> tuple[bool, bool]:
    state = SCHEDULE[0][1:]
    for t0, inflate, exhaust in SCHEDULE:
        if t >= t0 - 1e-12:
            state = (inflate, exhaust)
    return state


def ssp_path() -> pathlib.Path:
    if not SSP.is_file():
        pytest.fail(f"{SSP} is missing: run `cargo run --release -p fmu-build` first", pytrace=False)
    return SSP


def ssd_root():
    with zipfile.ZipFile(ssp_path()) as z:
        return etree.fromstring(z.read("SystemStructure.ssd"))


def component(root, name: str):
    (c,) = root.findall(f"ssd:System/ssd:Elements/ssd:Component[@name='{name}']", NS)
    return c


def bound_parameters(root, name: str) -> dict:
    """The component's inline parameter values, typed as the SSD types them."""
    out = {}
    for p in component(root, name).findall(
            "ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/ssv:ParameterSet/"
            "ssv:Parameters/ssv:Parameter", NS):
        (v,) = list(p)
        kind, value = etree.QName(v).localname, v.get("value")
        out[p.get("name")] = {"Real": float, "Integer": int,
                              "Boolean": lambda s: s in ("true", "1")}[kind](value)
    return out


def base_step(root) -> float:
    (a,) = root.findall("ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation/osp:Algorithm/"
                        "osp:FixedStepAlgorithm", NS)
    return float(a.get("baseStepSize"))


# -- the file ---------------------------------------------------------------

def test_the_ssd_is_valid_ssp_1_0():
    import fmpy.ssp
    schema_dir = pathlib.Path(fmpy.ssp.__file__).parent / "schema"
    schema = etree.XMLSchema(file=str(schema_dir / "SystemStructureDescription.xsd"))
    root = ssd_root()
    assert schema.validate(root), "\n".join(str(e) for e in schema.error_log)
    assert root.get("version") == "1.0"
    # The checker is not a rubber stamp: a connection without its end is refused.
    broken = etree.fromstring(etree.tostring(root))
    c = broken.find("ssd:System/ssd:Connections/ssd:Connection", NS)
    del c.attrib["endConnector"]
    assert not schema.validate(broken)


def test_the_archive_holds_the_packaged_fmus():
    with zipfile.ZipFile(ssp_path()) as z:
        names = sorted(z.namelist())
        assert names == ["SystemStructure.ssd", "resources/GripperPlant.fmu",
                         "resources/Mechanoreception.fmu"]
        for name in ("GripperPlant", "Mechanoreception"):
            assert z.read(f"resources/{name}.fmu") == fmu_path(name).read_bytes(), name
    root = ssd_root()
    sources = {c.get("name"): c.get("source")
               for c in root.findall("ssd:System/ssd:Elements/ssd:Component", NS)}
    assert sources == {"plant": "resources/GripperPlant.fmu",
                       "estimator": "resources/Mechanoreception.fmu"}


def test_the_wiring_is_what_the_model_descriptions_imply():
    plant = {v.name: v for v in read_model_description(str(fmu_path("GripperPlant"))).modelVariables}
    est = {v.name: v for v in read_model_description(str(fmu_path("Mechanoreception"))).modelVariables}
    root = ssd_root()
    connections = sorted((c.get("startElement"), c.get("startConnector"), c.get("endElement"),
                          c.get("endConnector"))
                         for c in root.findall("ssd:System/ssd:Connections/ssd:Connection", NS))
    fed = sorted(n for n, v in est.items() if v.causality == "input"
                 and n in plant and plant[n].causality == "output")
    shared = sorted(n for n, v in est.items() if v.causality == "input"
                    and n in plant and plant[n].causality == "input")
    assert fed == ["P1", "P2"] and shared == ["gravity_dir", "valve_exhaust", "valve_inflate"]
    assert connections == [("plant", n, "estimator", n) for n in fed]
    # Every estimator input is either connected or a command the master gives both.
    assert sorted(fed + shared) == sorted(n for n, v in est.items() if v.causality == "input")
    description = root.find("ssd:System", NS).get("description")
    for n in shared:
        assert n in description, description
    # Each connector has its FMU's causality and type.
    for cname, model in (("plant", plant), ("estimator", est)):
        for conn in component(root, cname).findall("ssd:Connectors/ssd:Connector", NS):
            v = model[conn.get("name")]
            assert conn.get("kind") == v.causality, conn.get("name")
            (t,) = list(conn)
            assert etree.QName(t).localname == v.type, conn.get("name")


def test_the_parameters_make_the_pair_consistent():
    plant = {v.name: v for v in read_model_description(str(fmu_path("GripperPlant"))).modelVariables}
    bound = bound_parameters(ssd_root(), "estimator")
    # The plant's sensors are gauge by default, so the estimator must read gauge,
    # and add the atmosphere the plant's sensors are referenced to.
    assert plant["sensor.gauge"].start in (True, "true")
    assert bound == {"gauge_inputs": True, "p_atm": float(plant["gas.p_atm"].start)}
    assert bound_parameters(ssd_root(), "plant") == {}


# -- libcosim ---------------------------------------------------------------

class Scripted(Scenario):
    t_end = T_END
    plant_params = PLANT_PARAMS

    def inputs(self, t, est, plant):
        inflate, exhaust = valves(t)
        return {**PLANT_INPUTS, "valve_inflate": inflate, "valve_exhaust": exhaust}


def run_libcosim(n_steps: int):
    """The scripted grasp on GraspCell.ssp under libcosim: the estimator's and
    the plant's outputs after the estimator's steps 1..n_steps (step 0 is the
    refused t = 0 sample), aligned as the module docstring derives."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_ssp_file(str(ssp_path()))
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    assert sorted(index) == ["estimator", "plant"]
    plant, est = index["plant"], index["estimator"]
    pv = {v.name.decode(): v for v in ex.slave_variables(plant)}
    ev = {v.name.decode(): v for v in ex.slave_variables(est)}
    # The scenario's plant settings, as initial values (the SSD sets none on the plant).
    for name, value in {**PLANT_PARAMS, **PLANT_INPUTS}.items():
        v = pv[name]
        t = CosimVariableType(v.type)
        ok = {CosimVariableType.REAL: lambda: ex.real_initial_value(plant, v.reference, float(value)),
              CosimVariableType.BOOLEAN: lambda: ex.boolean_initial_value(plant, v.reference, bool(value)),
              CosimVariableType.INTEGER: lambda: ex.integer_initial_value(plant, v.reference, int(value))}[t]()
        assert ok, name
    manip = CosimManipulator.create_override()
    assert ex.add_manipulator(manip)
    observer = CosimObserver.create_last_value()
    assert ex.add_observer(observer)

    # The estimator's outputs named as the fmpy master records them.
    md = read_model_description(str(ESTIMATOR_FMU))
    est_out = [v.name for v in md.modelVariables if v.causality == "output"]
    e_real = [(n, ev[n].reference) for n in est_out if ev[n].type == CosimVariableType.REAL.value]
    e_bool = [(n, ev[n].reference) for n in est_out if ev[n].type == CosimVariableType.BOOLEAN.value]
    p_real = [(n, v.reference) for n, v in pv.items() if n.startswith("true_") or n in ("P1", "P2")
              if v.type == CosimVariableType.REAL.value]
    rec = {("est." + n): np.empty(n_steps) for n, _ in e_real + e_bool}
    rec.update({n: np.empty(n_steps) for n, _ in p_real})
    vin = [pv["valve_inflate"].reference, pv["valve_exhaust"].reference]
    ein = [ev["valve_inflate"].reference, ev["valve_exhaust"].reference]
    p1 = ev["P1"].reference
    dt = base_step(ssd_root())
    assert manip.slave_boolean_values(plant, vin, list(valves(0.0)))
    assert manip.slave_boolean_values(est, ein, list(valves(0.0)))
    assert manip.slave_real_values(est, [p1], [float("nan")])
    plant_prev = None
    for k in range(n_steps + 1):
        t = k * dt
        assert manip.slave_boolean_values(plant, vin, list(valves(t)))
        if k >= 1:
            assert manip.slave_boolean_values(est, ein, list(valves(t - dt)))
        if k == 1:
            assert manip.reset_variables(est, CosimVariableType.REAL, [p1])
        assert ex.step(1), f"libcosim step {k} failed: {ex.status()}"
        if k >= 1:
            for (n, _), x in zip(e_real, observer.last_real_values(est, [r for _, r in e_real])):
                rec["est." + n][k - 1] = x
            for (n, _), x in zip(e_bool, observer.last_boolean_values(est, [r for _, r in e_bool])):
                rec["est." + n][k - 1] = x
            # The plant's outputs the estimator just consumed: those after the
            # plant's step k - 1, the fmpy master's record k - 1.
            for n, x in plant_prev.items():
                rec[n][k - 1] = x
        plant_prev = dict(zip([n for n, _ in p_real],
                              observer.last_real_values(plant, [r for _, r in p_real])))
    assert ex.status().current_time == round((n_steps + 1) * dt * NS_PER_S)
    return rec


@pytest.fixture(scope="module")
def runs():
    pytest.importorskip("libcosimpy.CosimExecution")
    root = ssd_root()
    dt = base_step(root)
    assert dt == 1e-3
    n = int(round(T_END / dt))
    # The fmpy master gets exactly the SSD's parameter values, nothing more.
    fm = cosimulate(Scripted(), dt=dt, estimator_params=bound_parameters(root, "estimator"))
    lc = run_libcosim(n)
    return fm, lc


def test_the_scripted_grasp_is_a_grasp(runs):
    fm, _ = runs
    hold = fm.window(1.0, 2.5)
    assert fm["true_contact"][hold].all() and fm["true_F_e"][hold].min() > 1.0
    # With only the SSD's parameters (no calibration, no tuning) the estimator
    # reads the cell correctly: no sensor fault, and the holding force within
    # the suite's force bar (faults.F_BAR).
    assert not fm["est.sensor_fault"].any()
    err = np.abs(fm["est.F_e"][hold] - fm["true_F_e"][hold]).max()
    assert err < F_BAR, err


def test_libcosim_runs_the_ssp_as_the_fmpy_master_runs_the_fmus(runs):
    fm, lc = runs
    worst = {}
    for name, x in lc.items():
        ref = fm[name].astype(float)
        worst[name] = float(np.abs(x - ref).max())
        shifted = float(np.abs(x[1:] - ref[:-1]).max())
        msg = f"{name}: max |libcosim - fmpy| = {worst[name]:.3g} (one step off would be {shifted:.3g})"
        if name.startswith("true_"):
            assert worst[name] <= PLANT_RTOL * np.abs(ref).max(), msg
        else:
            assert np.array_equal(x, ref), msg
        if name in ("est.y", "est.F_e", "true_y", "P2"):
            assert shifted > 1e-6, f"{name}: a one-step shift would go unnoticed ({shifted:.3g})"
    assert len([n for n in lc if n.startswith("est.")]) == 13
    print(f"\nmax |libcosim - fmpy| per output: {worst}")


# -- fmpy's SSP master --------------------------------------------------------

def fmpy_ssp(parameter_set=None, stop_time=0.3):
    from fmpy.ssp.simulation import simulate_ssp
    return simulate_ssp(str(ssp_path()), stop_time=stop_time, step_size=1e-3, parameter_set=parameter_set)


def test_fmpy_ssp_ignores_the_ssds_parameter_bindings_and_the_estimator_says_so(capfd):
    # fmpy 0.3.32 applies only a parameter_set passed by the caller, not the
    # component's own bindings: with the file alone the estimator reads the
    # plant's gauge readings as absolute, and its warning names the fix.
    res = fmpy_ssp()
    out = capfd.readouterr().out
    assert "gauge_inputs = true" in out and "not a plausible absolute pressure" in out, out
    assert res["estimator.sensor_fault"].any() or np.abs(res["estimator.y"]).max() > 1e-3


def test_fmpy_ssp_runs_the_cell_with_the_bindings_passed_by_hand(capfd):
    from fmpy.ssp.ssd import read_ssd
    ssd = read_ssd(str(ssp_path()))
    (est,) = [c for c in ssd.system.elements if c.name == "estimator"]
    (binding,) = est.parameterBindings
    (pset,) = binding.parameterValues
    for p in pset.parameters:  # fmpy matches parameters by "<component>.<name>"
        p.name = f"estimator.{p.name}"
    res = fmpy_ssp(parameter_set=pset)
    out = capfd.readouterr().out
    assert "plausible absolute" not in out, out
    # It cannot drive the open valve inputs (fmpy sets only connected inputs,
    # and the cell leaves the commands to the master), so the cell stays at
    # rest: the estimate is the rest position of the plant, no fault, no force.
    assert not res["estimator.sensor_fault"][1:].any()
    assert np.abs(res["plant.true_y"]).max() < 0.5e-3
    assert np.abs(res["estimator.y"][10:] - res["plant.true_y"][10:]).max() < 0.5e-3
    assert not res["estimator.contact"].any()


def test_fmpy_ssp_fails_on_an_open_input_connector_which_is_why_the_cell_declares_none(tmp_path):
    # The cell as it would be with the plant's valve input declared but left
    # open: fmpy cannot trace the connector to a connection.
    root = ssd_root()
    connectors = component(root, "plant").find("ssd:Connectors", NS)
    extra = etree.SubElement(connectors, f"{{{NS['ssd']}}}Connector", name="valve_inflate", kind="input")
    etree.SubElement(extra, f"{{{NS['ssc']}}}Boolean")
    # First of the component's connectors: after another input, fmpy 0.3.32
    # would reuse that input's source instead of failing (a stale loop
    # variable), which is worse.
    connectors.insert(0, extra)
    variant = tmp_path / "Open.ssp"
    with zipfile.ZipFile(ssp_path()) as src, zipfile.ZipFile(variant, "w") as dst:
        for name in src.namelist():
            data = etree.tostring(root) if name == "SystemStructure.ssd" else src.read(name)
            dst.writestr(name, data)
    from fmpy.ssp.simulation import simulate_ssp
    with pytest.raises(UnboundLocalError, match="cannot access local variable 'start_p' where it is not "
                                                "associated with a value"):
        simulate_ssp(str(variant), stop_time=0.01, step_size=1e-3)
