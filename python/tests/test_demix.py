"""The Python module against the command line's own behaviour: scenarios,
a zone run stepped from Python, NumPy views, checkpoints, lab tests and
the elastic calibration stage. Run by ctest (python.pytest)."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import demix

ZONES = """
[geometry]
shape = "box"
size = [0.04, 0.04, 0.08]
tets_per_edge = 2
[material]
density = 2400
young_modulus = 30e9
poisson_ratio = 0.2
alpha = 4
beta = 3
gamma = 3
tensile_strength = 3e6
cohesion = 6e6
friction_angle = 15
contact_friction_angle = 15
softening = 3
[loading]
test = "zones"
duration = 1e-4
[[loading.zone]]
name = "bottom"
face = "zmin"
thickness = 0.006
[[loading.zone]]
name = "top"
face = "zmax"
thickness = 0.006
velocity = [0, 0, 0.5]
ramp = 2e-5
"""

LAB = """
[geometry]
shape = "box"
size = [0.04, 0.04, 0.08]
tets_per_edge = 2
[material]
density = 2400
young_modulus = 30e9
poisson_ratio = 0.2
alpha = 3.2
beta = 2.5
gamma = 2.5
[loading]
test = "compression"
transits = 10
[calibration]
tolerance = 0.05
"""


@pytest.fixture
def zones(tmp_path):
    path = tmp_path / "zones.toml"
    path.write_text(ZONES)
    return demix.load_scenario(str(path))


def test_overrides_and_errors_name_the_key(tmp_path, zones):
    assert zones.test == "zones"
    path = tmp_path / "zones.toml"
    s = demix.load_scenario(str(path), {"loading.duration": 2e-4, "material.softening": 4})
    assert s.overrides == ["loading.duration=0.0002", "material.softening=4"]
    with pytest.raises(demix.InputError, match="key 'geometry.colour'"):
        demix.load_scenario(str(path), {"geometry.colour": 1})
    with pytest.raises(demix.InputError, match="not a lab test"):
        demix.run_lab_test(zones)


def test_plain_python_overrides(tmp_path, zones):
    # Plain strings, numbers, lists and dicts, without TOML inside Python strings.
    path = tmp_path / "zones.toml"
    zone = [{"name": "bottom", "face": "zmin", "thickness": 0.006},
            {"name": "top", "face": "zmax", "thickness": 0.006, "velocity": [0, 0, 0.5], "ramp": 2e-5}]
    s = demix.load_scenario(str(path), {"loading.test": "zones", "material.young_modulus": 30e9,
                                        "title": 'a "quoted" title', "loading.zone": zone})
    assert s.test == "zones" and s.title == 'a "quoted" title'
    assert demix.load_scenario(str(path), {"loading.test": '"zones"'}).test == "zones"  # TOML still reads
    # Errors speak Python.
    with pytest.raises(demix.InputError, match=r'overrides\["geometry.colour"\]'):
        demix.load_scenario(str(path), {"geometry.colour": 1})
    with pytest.raises(TypeError, match=r'overrides\["material.softening"\]'):
        demix.load_scenario(str(path), {"material.softening": object()})


def test_import_says_what_is_missing_without_numpy():
    blocked = "import sys; sys.modules['numpy'] = None; import demix"
    r = subprocess.run([sys.executable, "-c", blocked], capture_output=True, text=True, env=dict(os.environ))
    assert r.returncode != 0
    assert "demix needs NumPy" in r.stderr and "python3-numpy" in r.stderr, r.stderr


def test_arrays_are_views_of_the_model(zones):
    m = demix.build_model(zones)
    n = m.particles
    assert m.positions.shape == (n, 3) and m.radii.shape == (n,)
    assert np.shares_memory(m.positions, m.positions)  # the same storage each time: no copy
    assert m.link_ends.shape[1] == 2 and m.link_ends.max() < n
    assert m.fe_positions is None
    x0 = m.positions.copy()
    m.step(10)
    assert m.steps == 10 and m.time == pytest.approx(10 * m.time_step)
    assert not np.array_equal(x0, m.positions)
    view = m.velocities
    m.step()
    assert np.array_equal(view, m.velocities)  # a view follows the model


def test_run_with_a_callback_that_stops(zones):
    m = demix.build_model(zones)
    seen = []

    def every(model):
        seen.append(model.steps)
        return model.steps >= 300

    m.run(callback=every, every=100)
    assert seen == [100, 200, 300] and m.steps == 300
    m.run()  # to the end of loading.duration
    assert m.steps == m.total_steps
    e = m.energies()
    assert e["work"] > 0 and e["elastic"] > 0
    r = m.reactions()
    assert set(r) == {"bottom", "top"}
    assert m.damage.shape == (m.particles,) and m.fragment_ids.min() >= 0


def test_the_damping_is_switched_on_by_its_keys_and_counted(tmp_path):
    path = tmp_path / "zones.toml"
    path.write_text(ZONES)
    m = demix.build_model(demix.load_scenario(str(path), {"damping.non_viscous": 0.4}))
    assert "damping" not in demix.build_model(demix.load_scenario(str(path))).energies()
    m.run()
    e = m.energies()
    assert e["damping"] > 0
    summary = m.finish()
    assert summary["result"]["damping_energy"] == e["damping"]


def test_a_checkpoint_restores_bit_for_bit(tmp_path, zones):
    # Gmsh numbers a box's mesh in an order that follows heap addresses, so
    # two paddings of one scenario in one process may differ: both models
    # are built from one packed assembly, as docs/python.md advises.
    subprocess.run([os.environ["DEMIX_BINARY"], "pack", str(tmp_path / "zones.toml"), "-o", str(tmp_path / "packed"),
                    "--quiet"], check=True)
    packed = demix.load_scenario(str(tmp_path / "zones.toml"),
                                 {"packing.assembly": '"' + str(tmp_path / "packed" / "assembly.dea") + '"'})
    a = demix.build_model(packed)
    a.step(200)
    a.save_checkpoint(str(tmp_path / "a.h5"))
    b = demix.build_model(packed)
    b.load_checkpoint(str(tmp_path / "a.h5"))
    assert b.steps == 200
    a.step(300)
    b.step(300)
    assert np.array_equal(a.positions, b.positions)
    assert np.array_equal(a.broken, b.broken)
    other = tmp_path / "other.toml"
    other.write_text(ZONES.replace("softening = 3", "softening = 4"))
    c = demix.build_model(demix.load_scenario(str(other)))
    with pytest.raises(demix.InputError, match="saved `softening = 3`, now `softening = 4`"):
        c.load_checkpoint(str(tmp_path / "a.h5"))
    (tmp_path / "junk.h5").write_text("junk")
    with pytest.raises(demix.InputError, match="not a demix checkpoint"):
        b.load_checkpoint(str(tmp_path / "junk.h5"))


def packed(tmp_path, name, text, overrides=None):
    """The scenario `text` on one packed assembly: two paddings in one process may differ (see below)."""
    path = tmp_path / (name + ".toml")
    path.write_text(text)
    subprocess.run([os.environ["DEMIX_BINARY"], "pack", str(path), "-o", str(tmp_path / (name + "-packed")),
                    "--quiet"], check=True)
    assembly = str(tmp_path / (name + "-packed") / "assembly.dea")
    return path, assembly, demix.load_scenario(str(path), {"packing.assembly": assembly, **(overrides or {})})


def test_a_lab_test_is_a_model_stepped_from_python(tmp_path):
    _, _, s = packed(tmp_path, "lab", LAB)
    m = demix.build_model(s)
    assert m.lab_test and m.folder is None and m.total_steps > 200
    assert m.step(100) == 100 and m.steps == 100
    assert m.positions.shape == (m.particles, 3)
    assert m.reactions()["top"][2] < 0  # the press pushes down on the top slab
    m.run()
    assert m.done and m.steps == m.total_steps
    assert m.step(10) == 0  # nothing past the end
    r = m.finish()
    assert r["status"] == "ok" and r["result"]["steps"] == m.total_steps
    # The same bits as the whole test run at once.
    whole = demix.run_lab_test(s)
    assert r["result"]["young_modulus"] == whole["young_modulus"]
    assert r["result"]["poisson_ratio"] == whole["poisson_ratio"]
    with pytest.raises(demix.InputError, match="finished"):
        m.step()


def test_a_model_with_an_output_folder_writes_what_demix_run_writes(tmp_path):
    path, assembly, s = packed(tmp_path, "zones", ZONES, {"output.plots": False, "output.frames": 4})
    m = demix.build_model(s, output=str(tmp_path / "py"))
    assert m.folder == str(tmp_path / "py")
    m.run(callback=lambda model: False, every=50)
    summary = m.finish()
    assert (tmp_path / "py" / "summary.json").is_file() and summary["files"][0] == "series.csv"
    subprocess.run([os.environ["DEMIX_BINARY"], "run", str(path), "--set", f'packing.assembly="{assembly}"',
                    "--set", "output.plots=false", "--set", "output.frames=4", "-o", str(tmp_path / "cli")],
                   check=True, capture_output=True)
    for name in ["series.csv", "dem.pvd", "frames/spheres_00003.vtu", "frames/links_00003.vtu"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    cli = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert summary["result"] == cli["result"]


def test_lab_test_and_elastic_calibration(tmp_path):
    _, _, s = packed(tmp_path, "lab", LAB)  # one assembly for both calibrations
    r = demix.run_lab_test(s)
    assert 10e9 < r["young_modulus"] < 60e9 and 0 < r["poisson_ratio"] < 0.5
    c = demix.calibrate_elastic(s)
    assert c["converged"]
    whole = demix.calibrate(s, str(tmp_path / "cal"))  # demix calibrate: the same stage, and its files
    assert whole["alpha"] == c["alpha"] and (tmp_path / "cal" / "calibration.toml").is_file()
    assert c["young_modulus"] == pytest.approx(30e9, rel=0.05)
    assert c["poisson_ratio"] == pytest.approx(0.2, rel=0.05)
