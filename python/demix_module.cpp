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
#include "demix/model/model.hpp"
#include "demix/run/calibration_run.hpp"
#include "demix/run/run.hpp"
#include "demix/solver/scenario_setup.hpp"

namespace py = pybind11;
using namespace demix;

namespace {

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

// A Model with its run: demix run's own loop, outputs and summary (run/run.hpp).
struct PyModel {
  std::unique_ptr<Run> run;
  Model& m() { return run->model(); }
};

// summary.json's figures as Python values.
py::object pythonOf(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// A view of a vector of fixed-size rows of doubles (Vec3, Mat3) as an (n, cols) array.
template <class T>
py::array_t<double> rows(std::vector<T>& v, std::size_t cols, py::handle owner) {
  return py::array_t<double>({v.size(), cols}, {sizeof(T), sizeof(double)}, reinterpret_cast<double*>(v.data()), owner);
}
template <class T>
py::array_t<T> column(std::vector<T>& v, py::handle owner) {
  return py::array_t<T>({v.size()}, {sizeof(T)}, v.data(), owner);
}

// Up to n steps without the GIL, in blocks between which Python's own
// signal handling runs: Ctrl-C raises KeyboardInterrupt with the state whole.
long advance(Run& r, long n) {
  constexpr long kBlock = 64;
  long done = 0;
  do {  // once at least: a finished run says so
    const long k = std::min(kBlock, n - done);
    {
      py::gil_scoped_release nogil;
      done += r.advance(k);
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  } while (done < n && !r.done());
  return done;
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
  const auto table = forceContributors();  // what contributors that count their own dissipated (damping)
  for (std::size_t k = 0; k < table.size(); ++k)
    if (hasOwnLoss(table[k]) && table[k].present(m.stores())) d[table[k].name] = e.byContributor[k];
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
      "values; build_model(scenario, output=None) builds the Model of its run (a zone run or a lab test) as "
      "demix run builds it: step it, run it with a callback, read its arrays as NumPy views, save and load "
      "checkpoints, and finish() it for its summary; with an output folder it writes demix run's files. "
      "run_lab_test(scenario) runs a compression, tension or shear test whole; calibrate_elastic and calibrate_cohesion identify the link "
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

  py::register_exception<UnstableRun>(mod, "UnstableRun", PyExc_RuntimeError)
      .attr("__doc__") = "The run went unstable: the message names the step and the DE; a model that writes keeps "
                         "its series up to the last good step, and summary.json says why";

  py::class_<PyModel>(mod, "Model",
                      "The whole state of a run (a zone run or a lab test), stepped as demix run steps it: samples, "
                      "frames and the run's own stop tests as there; with an output folder, the same files")
      .def_property_readonly("time", [](PyModel& m) { return m.m().time(); }, "simulated time so far [s]")
      .def_property_readonly("time_step", [](PyModel& m) { return m.m().timeStep(); },
                             "the explicit time step, as demix run decides it [s]")
      .def_property_readonly("steps", [](PyModel& m) { return m.run->steps(); }, "steps taken so far")
      .def_property_readonly("total_steps", [](PyModel& m) { return m.run->totalSteps(); },
                             "steps of the run: loading.duration, or the lab test's ramp and hold")
      .def_property_readonly("done", [](PyModel& m) { return m.run->done(); },
                             "the run is at its end, or its own test stopped it (after the peak, settled)")
      .def_property_readonly("lab_test", [](PyModel& m) { return m.run->labTest(); },
                             "a compression, tension or shear test (loading.test), not a zone run")
      .def_property_readonly("folder", [](PyModel& m) -> py::object {
            if (m.run->folder().empty()) return py::none();
            return py::str(m.run->folder().string());
          }, "the result folder it writes (build_model's output), else None")
      .def("step", [](PyModel& m, long n) { return advance(*m.run, n); }, py::arg("n") = 1,
           "Advance up to n steps, fewer at the end of the run; returns the steps taken "
           "(Ctrl-C: KeyboardInterrupt between steps)")
      .def("run", [](PyModel& m, long steps, const std::function<bool(PyModel&)>& callback, long every) {
            if (steps < 0) steps = m.run->totalSteps();
            for (long done = 0; done < steps && !m.run->done();) {
              const long n = callback && every > 0 ? std::min(every, steps - done) : steps - done;
              const long taken = advance(*m.run, n);
              done += taken;
              if (callback && callback(m)) break;  // True: stop
              if (taken == 0) break;
            }
          }, py::arg("steps") = -1, py::arg("callback") = nullptr, py::arg("every") = 100,
          "Run `steps` steps (default: to the end of the run); callback(model) every `every` steps, "
          "returning True stops the run")
      .def("finish", [](PyModel& m) { return pythonOf(m.run->finish()); },
           "The run's summary at this point (the end, or where the steps stopped) as a dict, as demix run's "
           "summary.json; with an output folder, summary.json and the plots are written and the folder is "
           "complete. The model can then be read, not stepped.")
      .def("energies", [](PyModel& m) { return energiesOf(m.m()); },
           "the energy balance now [J]: kinetic, elastic, work (of the zones, platens, drives and gravity), "
           "and what was dissipated: fracture (the links' softening and rupture), friction (DE-DE), "
           "fe_friction (DE-FE, FE-FE), fe_plastic (the bars), bond, and damping when [damping] is on; fe_kinetic and fe_strain are the FE "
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
      .def("save_checkpoint", [](PyModel& m, const std::string& path) { m.run->saveCheckpoint(path); },
           py::arg("path"), "Write the whole state (the Model and its loop) to an HDF5 file, through path.tmp; "
           "zone runs only")
      .def("load_checkpoint", [](PyModel& m, const std::string& path) { m.run->loadCheckpoint(path); },
           py::arg("path"), "Restore the state saved by save_checkpoint (or demix run) into this model, built "
           "from the same scenario and overrides; its own outputs go on from here");

  mod.def("build_model", [](const PyScenario& s, py::object output, double maxMemoryGiB, bool verbose, bool progress) {
        RunOptions o;
        o.write = !output.is_none();
        if (o.write) o.output = py::str(output).cast<std::string>();
        o.overrides = s.overrides;
        o.maxMemoryGiB = maxMemoryGiB;
        o.progress = progress;
        if (verbose) o.note = [](const std::string& line) { py::print("demix:", line); };
        return std::make_unique<PyModel>(PyModel{std::make_unique<Run>(s.scenario, std::move(o))});
      }, py::arg("scenario"), py::arg("output") = py::none(), py::arg("max_memory_gib") = 8.0,
      py::arg("verbose") = false, py::arg("progress") = false,
      "The Model of a scenario's run, zone run or lab test, built as demix run builds it. With `output` (a "
      "folder), it writes what demix run -o writes: series.csv and the ParaView frames as it steps, summary.json "
      "and the plots at finish(). `verbose` prints the set-up's lines, `progress` the progress line.");

  mod.def("run_lab_test", [](const PyScenario& s, double maxMemoryGiB) {
        RunOptions o;
        o.write = false;
        o.overrides = s.overrides;
        o.maxMemoryGiB = maxMemoryGiB;
        o.progress = false;
        Run r(s.scenario, std::move(o));
        if (!r.labTest()) throw InputError(s.scenario.path + ": loading.test = \"zones\" is not a lab test; use build_model");
        {
          py::gil_scoped_release nogil;
          r.advance();
        }
        return pythonOf(r.finish()["result"]);
      }, py::arg("scenario"), py::arg("max_memory_gib") = 8.0,
      "Run the scenario's lab test (compression, tension, shear) to its end and return its figures, as "
      "summary.json's \"result\"; build_model steps one and shows its arrays");

  mod.def("calibrate", [](const PyScenario& s, const std::string& output, double maxMemoryGiB, bool verbose) {
        CalibrationOptions o;
        o.output = output;
        o.maxMemoryGiB = maxMemoryGiB;
        if (verbose) o.note = [](const std::string& line) {
          py::gil_scoped_acquire gil;
          py::print("demix:", line);
        };
        nlohmann::json summary;
        {
          py::gil_scoped_release nogil;
          summary = runCalibration(s.scenario, o);
        }
        return pythonOf(summary);
      }, py::arg("scenario"), py::arg("output"), py::arg("max_memory_gib") = 8.0, py::arg("verbose") = false,
      "demix calibrate: the stage the scenario asks for (alpha, beta, gamma, then xi and C0 when asked; xi on a "
      "notched sample, T in the Brazilian test, lambda_a on a pull-out), with calibration.toml written in "
      "`output`; returns its summary as a dict. Raises demix.InputError, writing nothing, when a target is not "
      "reached.");

  mod.def("calibrate_elastic", [](const PyScenario& ps, double maxMemoryGiB) {
        const Scenario& s = ps.scenario;
        const ElasticStage stage = elasticStage(s);
        const DemControls controls = stageControls(s, true);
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
        const DemControls controls = stageControls(s, false);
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
