// `import demix`: scenarios, Models, runs, checkpoints and calibration from
// Python. Arrays of a Model are NumPy views onto its own storage (no copy;
// valid while the Model lives, and the Model lives while a view does);
// derived fields (damage, fragment ids) are computed, and so copied.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fstream>
#include <sstream>

#include "demix/analysis/fragments.hpp"
#include "demix/calibration/elastic_calibration.hpp"
#include "demix/calibration/stage_setup.hpp"
#include "demix/calibration/strength_calibration.hpp"
#include "demix/core/error.hpp"
#include "demix/fem/fe_model.hpp"
#include "demix/io/checkpoint.hpp"
#include "demix/io/scenario.hpp"
#include "demix/solver/scenario_setup.hpp"

namespace py = pybind11;
using namespace demix;

namespace {

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream t;
  t << in.rdbuf();
  return t.str();
}

// A Python value as TOML text: numbers, bools, strings, lists and dicts.
// `top`: a string that is itself a TOML value ("3e6", "[1, 2]", "\"text\"")
// is read as one, as demix run --set reads it; any other string is a string.
std::string tomlOf(const std::string& key, const py::handle& v, bool top) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) return py::repr(v).cast<std::string>();
  if (py::isinstance<py::str>(v)) {
    const std::string s = v.cast<std::string>();
    return top && isTomlValue(s) ? s : tomlString(s);
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out = "[";
    for (const py::handle item : v) out += (out.size() > 1 ? ", " : "") + tomlOf(key, item, false);
    return out + "]";
  }
  if (py::isinstance<py::dict>(v)) {
    std::string out = "{";
    for (auto [k, item] : v.cast<py::dict>())
      out += (out.size() > 1 ? ", " : "") + tomlString(py::str(k).cast<std::string>()) + " = " + tomlOf(key, item, false);
    return out + "}";
  }
  throw py::type_error("overrides[\"" + key + "\"]: expected a number, bool, string, list or dict, got " +
                       py::str(py::type::of(v)).cast<std::string>());
}

// Overrides from a dict of plain Python values: {"loading.test": "zones", "material.young_modulus": 30e9}.
std::vector<std::string> overridesOf(const py::dict& d) {
  std::vector<std::string> out;
  for (auto [k, v] : d) {
    const std::string key = py::str(k).cast<std::string>();
    out.push_back(key + "=" + tomlOf(key, v, true));
  }
  return out;
}

// A scenario as loaded, with what --set changed (kept for checkpoints).
struct PyScenario {
  Scenario scenario;
  std::vector<std::string> overrides;
};

PyScenario loadScenarioPy(const std::string& path, const py::dict& overrides) {
  const std::vector<std::string> o = overridesOf(overrides);
  PyScenario s{loadScenario(path, o, OverrideStyle::Python), o};
  for (const auto& w : s.scenario.warnings) PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1);
  return s;
}

// A Model with what its run needs: the zone run's set-up.
struct PyModel {
  ZoneModel zone;
  std::string scenarioText, overrides;
  Model& m() { return zone.model; }
};

// A view of a vector of fixed-size rows of doubles (Vec3, Mat3) as an (n, cols) array.
template <class T>
py::array_t<double> rows(std::vector<T>& v, std::size_t cols, py::handle owner) {
  return py::array_t<double>({v.size(), cols}, {sizeof(T), sizeof(double)}, reinterpret_cast<double*>(v.data()), owner);
}
template <class T>
py::array_t<T> column(std::vector<T>& v, py::handle owner) {
  return py::array_t<T>({v.size()}, {sizeof(T)}, v.data(), owner);
}

// n steps without the GIL, in blocks between which Python's own signal
// handling runs: Ctrl-C raises KeyboardInterrupt with the state whole.
void advance(Model& m, long n) {
  constexpr long kBlock = 64;
  for (long done = 0; done < n;) {
    const long k = std::min(kBlock, n - done);
    {
      py::gil_scoped_release nogil;
      for (long j = 0; j < k; ++j) m.step();
    }
    done += k;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
}

py::dict energiesOf(const Model& m) {
  const Energies e = m.energies();
  py::dict d;
  d["kinetic"] = e.kinetic;
  d["elastic"] = e.elastic;
  d["work"] = e.work;
  d["fracture"] = e.fracture;
  d["friction"] = e.friction;
  d["fe_friction"] = e.feFriction;
  d["fe_plastic"] = e.fePlastic;
  d["bond"] = e.bond;
  d["fe_kinetic"] = e.feKinetic;
  d["fe_strain"] = e.feStrain;
  return d;
}

py::dict labResult(const LabTestResult& r) {
  py::dict d;
  if (r.moduliAt != LabTestResult::ModuliAt::Nowhere) {  // as summary.json: no moduli without an elastic part
    d["young_modulus"] = r.youngModulus;
    d["poisson_ratio"] = r.poissonRatio;
  }
  d["shear_modulus"] = r.shearModulus;
  d["peak_stress"] = r.peakStress;
  d["strain_at_peak"] = r.strainAtPeak;
  d["broken_links"] = r.brokenLinks;
  d["broken_in_shear"] = r.brokenInShear;
  d["links"] = r.links;
  d["particles"] = r.particles;
  d["steps"] = r.steps;
  d["time_step"] = r.timeStep;
  d["fragments"] = r.fragments.seed.n_fragments();
  return d;
}

}  // namespace

PYBIND11_MODULE(demix, mod) {
  // Every array demix returns is a NumPy array: say so at import, not at the first array.
  try {
    py::module_::import("numpy");
  } catch (const py::error_already_set&) {
    throw py::import_error(
        "demix needs NumPy, and this Python has none: the module was built for Python " PY_VERSION
        " (Debian 12: /usr/bin/python3); install python3-numpy (apt-get install python3-numpy), "
        "or run demix with that Python");
  }
  mod.doc() =
      "demix: DEM/FEM simulation of damage in reinforced concrete.\n\n"
      "load_scenario(path, overrides) reads a scenario file (docs/scenario.md) with overrides of plain Python "
      "values; build_model(scenario) builds the Model of a zone run as demix run builds it: step it, run it "
      "with a callback, read its arrays as NumPy views, save and load checkpoints. run_lab_test(scenario) runs "
      "a compression, tension or shear test; calibrate_elastic and calibrate_cohesion identify the link "
      "parameters. Bad input raises demix.InputError naming the file, line and key. docs/python.md has a "
      "tutorial.";
  mod.attr("__version__") = DEMIX_VERSION;
  py::register_exception<InputError>(mod, "InputError", PyExc_ValueError)
      .attr("__doc__") = "Bad input: the message names the file, line and key (or the override), and what was expected";

  py::class_<PyScenario>(mod, "Scenario", "A scenario file with its overrides (docs/scenario.md)")
      .def_property_readonly("path", [](const PyScenario& s) { return s.scenario.path; })
      .def_property_readonly("title", [](const PyScenario& s) { return s.scenario.title; })
      .def_property_readonly("overrides", [](const PyScenario& s) { return s.overrides; })
      .def_property_readonly("test", [](const PyScenario& s) { return std::string(loadingTestName(s.scenario.loading.test)); });

  mod.def("load_scenario", &loadScenarioPy, py::arg("path"), py::arg("overrides") = py::dict(),
          "Read a scenario, with overrides of plain Python values: {\"loading.test\": \"zones\", "
          "\"material.young_modulus\": 30e9, \"loading.zone\": [{\"name\": \"top\", ...}]}; a string that is "
          "itself a TOML value (\"3e6\", \"[1, 2]\") is read as one, as demix run --set reads it. "
          "Raises demix.InputError naming the file, line and key.");

  py::class_<PyModel>(mod, "Model", "The whole state of a zone run, stepped in place")
      .def_property_readonly("time", [](PyModel& m) { return m.m().time(); }, "simulated time so far [s]")
      .def_property_readonly("time_step", [](PyModel& m) { return m.m().timeStep(); },
                             "the explicit time step, as demix run decides it [s]")
      .def_property_readonly("steps", [](PyModel& m) { return m.m().steps(); }, "steps taken so far")
      .def_property_readonly("total_steps", [](PyModel& m) { return m.zone.result.steps; },
                             "steps of loading.duration")
      .def("step", [](PyModel& m, long n) { advance(m.m(), n); }, py::arg("n") = 1,
           "Advance n steps (Ctrl-C: KeyboardInterrupt between steps)")
      .def("run", [](PyModel& m, long steps, const std::function<bool(PyModel&)>& callback, long every) {
            if (steps < 0) steps = m.zone.result.steps - m.m().steps();
            for (long done = 0; done < steps;) {
              const long n = callback && every > 0 ? std::min(every, steps - done) : steps - done;
              advance(m.m(), n);
              done += n;
              if (callback && callback(m)) break;  // True: stop
            }
          }, py::arg("steps") = -1, py::arg("callback") = nullptr, py::arg("every") = 100,
          "Run `steps` steps (default: to the end of loading.duration); callback(model) every `every` steps, "
          "returning True stops the run")
      .def("energies", [](PyModel& m) { return energiesOf(m.m()); },
           "the energy balance now [J]: kinetic, elastic, work (of the zones, platens, drives and gravity), "
           "and what was dissipated: fracture (the links' softening and rupture), friction (DE-DE), "
           "fe_friction (DE-FE, FE-FE), fe_plastic (the bars), bond; fe_kinetic and fe_strain are the FE "
           "model's shares of kinetic and elastic (docs/summary.md)")
      .def_property_readonly("particles", [](PyModel& m) { return m.m().particles().size(); }, "number of DEs")
      .def_property_readonly("positions", [](py::object self) {
            return rows(self.cast<PyModel&>().m().particles().position, 3, self);
          }, "(n, 3) view [m]")
      .def_property_readonly("initial_positions", [](py::object self) {
            return rows(self.cast<PyModel&>().m().particles().initialPosition, 3, self);
          }, "(n, 3) view [m]")
      .def_property_readonly("velocities", [](py::object self) {
            return rows(self.cast<PyModel&>().m().particles().velocity, 3, self);
          }, "(n, 3) view, at t - dt/2 [m/s]")
      .def_property_readonly("angular_velocities", [](py::object self) {
            return rows(self.cast<PyModel&>().m().particles().angularVelocity, 3, self);
          }, "(n, 3) view [rad/s]")
      .def_property_readonly("forces", [](py::object self) {
            return rows(self.cast<PyModel&>().m().particles().force, 3, self);
          }, "(n, 3) view: the sum on each DE at the last step [N]")
      .def_property_readonly("radii", [](py::object self) {
            return column(self.cast<PyModel&>().m().particles().radius, self);
          }, "(n,) view [m]")
      .def_property_readonly("masses", [](py::object self) {
            return column(self.cast<PyModel&>().m().particles().mass, self);
          }, "(n,) view [kg]")
      .def_property_readonly("link_ends", [](py::object self) {
            auto& l = const_cast<CohesiveLinks&>(self.cast<PyModel&>().m().links());
            return py::array_t<int>({l.ends.size(), std::size_t(2)}, {sizeof(l.ends[0]), sizeof(int)},
                                    l.ends.data()->data(), self);
          }, "(k, 2) view: the DEs of each cohesive link")
      .def_property_readonly("broken", [](py::object self) -> py::object {
            auto& l = const_cast<CohesiveLinks&>(self.cast<PyModel&>().m().links());
            if (!l.canBreak()) return py::none();
            return column(l.fracture.broken, self);
          }, "(k,) view: 0 intact, 1 broken in tension, 2 in shear; None for elastic links")
      .def_property_readonly("damage", [](PyModel& m) {
            const auto& l = m.m().links();
            return py::array_t<double>(py::cast(damagePerParticle(l, m.m().particles().size())));
          }, "(n,) copy: share of each DE's links that broke")
      .def_property_readonly("fragment_ids", [](PyModel& m) {
            return py::array_t<int>(py::cast(findFragments(m.m().links(), m.m().particles()).id));
          }, "(n,) copy: fragment of each DE, 0 the largest")
      .def_property_readonly("fe_positions", [](py::object self) -> py::object {
            FeModel* fe = self.cast<PyModel&>().m().fem();
            if (!fe) return py::none();
            return rows(fe->nodes.position, 3, self);
          }, "(nodes, 3) view of the FE nodes [m]; None without FE parts")
      .def_property_readonly("fe_velocities", [](py::object self) -> py::object {
            FeModel* fe = self.cast<PyModel&>().m().fem();
            if (!fe) return py::none();
            return rows(fe->nodes.velocity, 3, self);
          }, "(nodes, 3) view [m/s]")
      .def_property_readonly("fe_forces", [](py::object self) -> py::object {
            FeModel* fe = self.cast<PyModel&>().m().fem();
            if (!fe) return py::none();
            return rows(fe->nodes.force, 3, self);
          }, "(nodes, 3) view: external minus internal at the last step [N]")
      .def("reactions", [](PyModel& m) {
            py::dict d;
            for (const auto& z : m.m().zones()) d[py::str(z.name)] = std::vector<double>{z.reaction.x(), z.reaction.y(), z.reaction.z()};
            for (const auto& w : m.m().platens()) d[py::str(w.name)] = std::vector<double>{w.reaction.x(), w.reaction.y(), w.reaction.z()};
            if (const FeModel* fe = m.m().fem())
              for (const auto& dr : fe->drives) d[py::str(dr.name)] = std::vector<double>{dr.reaction.x(), dr.reaction.y(), dr.reaction.z()};
            return d;
          }, "force of each zone, platen and FE drive on the sample [N]")
      .def("save_checkpoint", [](PyModel& m, const std::string& path) {
            CheckpointInfo info{DEMIX_VERSION, "python", m.scenarioText, m.overrides, m.m().steps(), m.m().time()};
            writeCheckpoint(path, info, [&](StateArchive& a) {
              ArchiveGroup g(a, "model");
              m.m().archive(a);
            });
          }, py::arg("path"), "Write the whole state to an HDF5 file (through path.tmp, then renamed)")
      .def("load_checkpoint", [](PyModel& m, const std::string& path) {
            const CheckpointInfo info = readCheckpointInfo(path);
            if (std::string why = scenarioDifference(info.scenarioText, m.scenarioText); !why.empty())
              throw InputError(path + ": written for another scenario:\n  " + why);
            if (info.overrides != m.overrides)
              throw InputError(path + ": written with other overrides: [" + info.overrides + "]");
            readCheckpoint(path, [&](StateArchive& a) {
              ArchiveGroup g(a, "model");
              m.m().archive(a);
            });
          }, py::arg("path"), "Restore the state saved by save_checkpoint into this model (built from the same scenario)");

  mod.def("build_model", [](const PyScenario& s, double maxMemoryGiB, bool verbose) {
        Note note;
        if (verbose) note = [](const std::string& line) { py::print("demix:", line); };
        auto m = std::make_unique<PyModel>(PyModel{buildModel(s.scenario, maxMemoryGiB, note), fileText(s.scenario.path), ""});
        for (const auto& o : s.overrides) m->overrides += o + "\n";
        return m;
      }, py::arg("scenario"), py::arg("max_memory_gib") = 8.0, py::arg("verbose") = false,
      "The Model of a zone-run scenario (loading.test = \"zones\"), as demix run builds it");

  mod.def("run_lab_test", [](const PyScenario& s, double maxMemoryGiB) {
        TetMesh mesh;
        nlohmann::json info;
        const MicroMacroParams material = materialParams(s.scenario);
        DemControls controls = demControls(s.scenario);
        controls.frames = 0;
        const LabTestSpec spec = labTestSpec(s.scenario);
        const Assembly a = obtainAssembly(s.scenario, maxMemoryGiB, mesh, info);
        py::gil_scoped_release nogil;
        const LabTestResult r = runLabTest(a, material, spec, controls);
        py::gil_scoped_acquire gil;
        return labResult(r);
      }, py::arg("scenario"), py::arg("max_memory_gib") = 8.0,
      "Run the scenario's lab test (compression, tension, shear) and return its figures, as demix run's summary.json");

  mod.def("calibrate_elastic", [](const PyScenario& ps, double maxMemoryGiB) {
        const Scenario& s = ps.scenario;
        const ElasticStage stage = elasticStage(s);
        DemControls controls = demControls(s);
        controls.frames = 0;
        controls.fracture.reset();  // the elastic stage stays elastic
        TetMesh mesh;
        nlohmann::json info;
        const Assembly a = obtainAssembly(s, maxMemoryGiB, mesh, info);
        py::gil_scoped_release nogil;
        const ElasticCalibration c = calibrateElastic(a, stage.targets, stage.test, controls);
        py::gil_scoped_acquire gil;
        py::dict d;
        d["alpha"] = c.params.alpha;
        d["beta"] = c.params.beta;
        d["gamma"] = c.params.gamma;
        d["young_modulus"] = c.youngModulus;
        d["poisson_ratio"] = c.poissonRatio;
        d["converged"] = c.converged;
        d["tests"] = c.history.size();
        return d;
      }, py::arg("scenario"), py::arg("max_memory_gib") = 8.0,
      "The elastic stage of demix calibrate: alpha, beta, gamma for the scenario's E and nu");

  mod.def("calibrate_cohesion", [](const PyScenario& ps, double target, double tolerance, double maxMemoryGiB) {
        const Scenario& s = ps.scenario;
        const MicroMacroParams material = materialParams(s);
        DemControls controls = demControls(s);
        controls.frames = 0;
        if (!controls.fracture) throw InputError(s.path + ": the strength stage needs material.tensile_strength and the concrete law");
        const LabTestSpec spec = strengthStageTest(s, elasticStage(s).test);
        TetMesh mesh;
        nlohmann::json info;
        const Assembly a = obtainAssembly(s, maxMemoryGiB, mesh, info);
        py::gil_scoped_release nogil;
        const StrengthCalibration c =
            calibrateCohesion(a, material, spec, controls, target, tolerance, s.calibration.maxIterations);
        py::gil_scoped_acquire gil;
        py::dict d;
        d["cohesion"] = c.cohesion;
        d["compressive_strength"] = c.compressiveStrength;
        d["converged"] = c.converged;
        d["saturated"] = c.saturated;
        return d;
      }, py::arg("scenario"), py::arg("compressive_strength"), py::arg("tolerance") = 0.02,
      py::arg("max_memory_gib") = 8.0,
      "The strength stage of demix calibrate: C0 for a target sigma_c [Pa] (T, xi from the scenario)");
}
