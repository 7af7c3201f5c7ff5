// cohort.Simulation: the library's Simulation stepped from Python, with what a run writes
// (metrics rows, trajectory frames) kept in memory as it goes, and the library's own summary.
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "cohort/io/output_dir.hpp"
#include "cohort/io/run_writer.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/simulation.hpp"
#include "scenario.hpp"

namespace cohort::python {
namespace {

using Clock = std::chrono::steady_clock;

class PySimulation {
 public:
  PySimulation(const PyScenario& scenario, int threads, bool record_trajectory)
      : scenario_(scenario), record_trajectory_(record_trajectory) {
    const auto start = Clock::now();
    options_.threads = threads;
    sim_ = std::make_unique<Simulation>(*scenario_.model, options_);
    record();
    wall_ += std::chrono::duration<double>(Clock::now() - start).count();
  }

  // Up to n steps, as `cohort run` takes them: stops early when the run is finished or failed.
  void step(std::int64_t n) {
    if (n < 0) throw py::value_error("step(n) needs n >= 0");
    py::gil_scoped_release release;
    const auto start = Clock::now();
    for (std::int64_t k = 0; k < n && !sim_->finished() && !sim_->failed(); ++k) {
      sim_->step();
      if (sim_->failed()) break;
      record();
      // Ctrl-C in a notebook: look for it every so often.
      if (k % 4096 == 4095) {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) {
          wall_ += std::chrono::duration<double>(Clock::now() - start).count();
          interrupted_by_ = "KeyboardInterrupt";
          throw py::error_already_set();
        }
      }
    }
    wall_ += std::chrono::duration<double>(Clock::now() - start).count();
  }

  py::object run() {
    step(std::numeric_limits<std::int64_t>::max());
    return summary();
  }

  // summary.json: the library's summary with the scenario's expectations checked.
  py::object summary() const {
    Json s = summarize(*sim_, wall_, interrupted_by_);
    check_expectations(scenario_.model->spec, s);
    return to_python(s);
  }

  // The run folder of `cohort run`, written by the library's RunWriter: the run is replayed from
  // t = 0 to this simulation's step (deterministic: the same bits), so every row is there.
  void write(const std::string& out_dir, const std::string& format_name, int compression) const {
    const std::optional<OutputFormat> format = parse_output_format(format_name);
    if (!format) {
      throw py::value_error("write(format=" + format_name + "): expected 'csv', 'hdf5' or 'both'");
    }
    if (*format != OutputFormat::kCsv && !hdf5_available()) {
      throw py::value_error("write(format=" + format_name +
                            "): this cohort was built without HDF5; use format='csv'");
    }
    const Model& model = *scenario_.model;
    if (compression < 0 || compression > 9)
      throw py::value_error("write(compression=" + std::to_string(compression) +
                            "): expected a deflate level in [0, 9]");
    py::gil_scoped_release release;
    RunWriter writer(out_dir, model, "python", *format, compression);
    Simulation replay(model, options_);
    writer.record(replay);
    while (!replay.finished() && replay.state().step < sim_->state().step) {
      replay.step();
      if (replay.failed()) break;
      writer.record(replay);
    }
    Json s = summarize(replay, wall_, interrupted_by_);
    check_expectations(model.spec, s);
    writer.commit(s, to_resolved_yaml(model.spec));
  }

  py::dict metrics() const {
    const auto rows = static_cast<py::ssize_t>(metrics_.size());
    py::array_t<double> t(rows), formation(rows), containment(rows), obstacle(rows), agent(rows),
        xi(rows), zeta(rows), scale(rows);
    py::array_t<std::int64_t> inside(rows), clamped(rows), filtered(rows);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (py::ssize_t k = 0; k < rows; ++k) {
      const StepMetrics& r = metrics_[static_cast<std::size_t>(k)];
      t.mutable_at(k) = r.t;
      formation.mutable_at(k) = r.formation_error;
      containment.mutable_at(k) = r.containment_error;
      obstacle.mutable_at(k) = r.min_obstacle_margin.value_or(nan);
      agent.mutable_at(k) = r.min_agent_margin.value_or(nan);
      xi.mutable_at(k) = r.xi_norm;
      zeta.mutable_at(k) = r.zeta_norm;
      inside.mutable_at(k) = r.followers_inside;
      clamped.mutable_at(k) = r.apf_clamped;
      scale.mutable_at(k) = r.scale;
      filtered.mutable_at(k) = r.filter_active;
    }
    // In the column order of metrics.csv.
    py::dict out;
    out["t"] = t;
    out["formation_error"] = formation;
    out["containment_error"] = containment;
    out["min_obstacle_margin"] = obstacle;
    out["min_agent_margin"] = agent;
    out["xi_norm"] = xi;
    out["zeta_norm"] = zeta;
    out["followers_inside"] = inside;
    out["apf_clamped"] = clamped;
    out["scale"] = scale;
    out["filter_active"] = filtered;
    return out;
  }

  py::dict trajectory() const {
    if (!record_trajectory_) {
      throw py::value_error("this Simulation was made with record_trajectory=False");
    }
    const Model& model = *scenario_.model;
    const auto frames = static_cast<py::ssize_t>(frame_t_.size());
    const auto agents = static_cast<py::ssize_t>(model.agent_count);
    py::array_t<double> t(frames);
    std::copy(frame_t_.begin(), frame_t_.end(), t.mutable_data());
    py::array_t<double> positions = from_vec3s(frame_p_);
    py::array_t<double> velocities = from_vec3s(frame_v_);
    py::dict out;
    out["t"] = t;
    out["positions"] = positions.reshape({frames, agents, py::ssize_t{3}});
    out["velocities"] = velocities.reshape({frames, agents, py::ssize_t{3}});
    py::array_t<double> yaw({frames, agents});
    std::copy(frame_yaw_.begin(), frame_yaw_.end(), yaw.mutable_data());
    out["yaw"] = yaw;
    out["ids"] = model.ids.to_vector();
    out["roles"] = roles();
    out["kinds"] = kinds();
    return out;
  }

  std::vector<std::string> roles() const {
    std::vector<std::string> out;
    out.reserve(scenario_.model->agents.size());
    for (const AgentParams& a : scenario_.model->agents) out.emplace_back(to_string(a.role));
    return out;
  }

  std::vector<std::string> kinds() const {
    const Model& m = *scenario_.model;
    std::vector<std::string> out;
    out.reserve(m.kind.size());
    for (const std::uint16_t k : m.kind) out.push_back(m.kind_names[k]);
    return out;
  }

  const PyScenario& scenario() const { return scenario_; }
  const Simulation& sim() const { return *sim_; }

 private:
  // What RunWriter::record writes, kept in memory: a metrics row every step, a trajectory frame
  // on the steps trajectory.csv has one (every output.trajectory_every-th, and the last).
  void record() {
    metrics_.push_back(sim_->metrics());
    if (!record_trajectory_) return;
    const State& s = sim_->state();
    if (s.step % scenario_.model->spec.output.trajectory_every == 0 || sim_->finished()) {
      frame_t_.push_back(s.t);
      frame_p_.insert(frame_p_.end(), s.position.begin(), s.position.end());
      frame_v_.insert(frame_v_.end(), s.velocity.begin(), s.velocity.end());
      // trajectory.csv's yaw: a unicycle's heading, NaN (an empty cell there) for the others.
      for (int i = 0; i < scenario_.model->agent_count; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const bool unicycle =
            (scenario_.model->agents[ui].dynamics() != nullptr &&
             scenario_.model->agents[ui].dynamics()->type == DynamicsType::kUnicycle);
        frame_yaw_.push_back(unicycle ? s.heading[ui] : std::numeric_limits<double>::quiet_NaN());
      }
    }
  }

  PyScenario scenario_;  // keeps the Model alive while sim_ points into it
  SimulationOptions options_;
  bool record_trajectory_ = true;
  std::unique_ptr<Simulation> sim_;
  double wall_ = 0.0;           // s spent constructing and stepping
  std::string interrupted_by_;  // "KeyboardInterrupt" once Ctrl-C stopped step() or run()
  std::vector<StepMetrics> metrics_;
  std::vector<double> frame_t_;
  std::vector<Vec3> frame_p_, frame_v_;  // [frames * agents]
  std::vector<double> frame_yaw_;        // [frames * agents] rad; NaN: not a unicycle
};

}  // namespace

void bind_simulation(py::module_& m) {
  // The output rules for the figures of cohort.plot (python/cohort/_plot.py).
  py::class_<OutputStaging>(m, "_OutputStaging", "A staging folder beside an output target.")
      .def(py::init(
               [](const std::string& target) { return std::make_unique<OutputStaging>(target); }),
           py::arg("target"))
      .def_property_readonly(
          "dir", [](const OutputStaging& o) { return o.dir().string(); }, "Write here.")
      .def(
          "publish",
          [](OutputStaging& o, const std::string& command, bool carry_listed) {
            OutputManifest manifest;
            manifest.command = command;
            o.publish(manifest, carry_listed);
          },
          py::arg("command"), py::arg("carry_listed") = true,
          "Moves the staging folder's files into the target (OutputStaging::publish).");
  py::class_<PySimulation>(m, "Simulation", R"doc(
A run of a scenario: the library's simulator, stepped from Python.

Simulation(scenario, threads=0, record_trajectory=True). threads: worker threads of the step
(0 = every core; results are the same bits for any count). While it steps it keeps what
`cohort run` writes: a metrics row every step (metrics()) and, with record_trajectory, a
trajectory frame wherever trajectory.csv has one (trajectory()); turn that off for very large
scenarios (it holds frames x agents x 56 bytes).

Arrays returned by its properties and methods are copies: they do not change when the
simulation steps on and may be kept or modified freely.
)doc")
      .def(py::init<const PyScenario&, int, bool>(), py::arg("scenario"), py::arg("threads") = 0,
           py::arg("record_trajectory") = true,
           "Starts a run of `scenario` at t = 0 (the state observed and measured there).")
      .def("step", &PySimulation::step, py::arg("n") = 1, R"doc(
Advances up to n steps of dt (fewer when the run finishes, or stops on a non-finite state:
see failed and error). The GIL is released meanwhile.
)doc")
      .def("run", &PySimulation::run, R"doc(
Steps until the run is finished (duration reached, the stop condition held, or the state turned
non-finite) and returns summary().
)doc")
      .def("summary", &PySimulation::summary, R"doc(
The run's summary as a dict with exactly the keys of summary.json, built by the library's own
summary code and with the scenario's `expect:` block checked into summary["expect"]. Keys that
do not apply are None. wall_time_s is the time spent constructing and stepping this Simulation.
)doc")
      .def("write", &PySimulation::write, py::arg("out_dir"), py::arg("format") = "csv",
           py::arg("compression") = kDefaultCompression, R"doc(
Writes the run folder `cohort run --format FORMAT` writes (summary.json, trajectory.csv,
metrics.csv, scenario.resolved.yaml, .cohort-run.json, ...) into out_dir with the library's
RunWriter. format: "csv" (the default), "hdf5" (run.h5 in place of trajectory.csv, metrics.csv
and agent_metrics.csv; read it back with cohort.trajectory / cohort.metrics, or h5py) or "both";
compression: run.h5's deflate level, 0 (none, the fastest) to 9.
By the rules of `cohort run --out`: out_dir must not exist, be empty, or hold an earlier cohort run
(whose files are replaced; other files stay); anything else raises cohort.OutputError before
anything is written. The run is replayed from t = 0 up to this simulation's current step to do it
(runs are deterministic, so the files are this run's), which costs the time of the run again.
A run that is not finished is written with summary["status"] == "interrupted".
)doc")
      .def("metrics", &PySimulation::metrics, R"doc(
The metrics.csv columns so far as a dict of 1-D numpy arrays, one entry per step from t = 0:
t, formation_error, containment_error, min_obstacle_margin, min_agent_margin, xi_norm,
zeta_norm (float64; NaN where metrics.csv has an empty cell), followers_inside, apf_clamped
(int64), scale (float64), filter_active (int64).
)doc")
      .def("trajectory", &PySimulation::trajectory, R"doc(
The trajectory so far as arrays: {"t": (K,), "positions": (K, N, 3), "velocities": (K, N, 3),
"yaw": (K, N) float64, "ids", "roles", "kinds": lists of N str}, with a frame wherever
trajectory.csv has rows (every output.trajectory_every-th step and the last). yaw is the
heading of a unicycle agent (rad, not wrapped: it counts whole turns), NaN for other dynamics
(trajectory.csv's empty cell). Raises ValueError when the
Simulation was made with record_trajectory=False.
)doc")
      .def_property_readonly(
          "t", [](const PySimulation& s) { return s.sim().state().t; }, "Simulated time, s.")
      .def_property_readonly(
          "steps", [](const PySimulation& s) { return s.sim().state().step; }, "Steps taken.")
      .def_property_readonly(
          "finished", [](const PySimulation& s) { return s.sim().finished(); },
          "True once the run is over (duration, stop condition, or failure).")
      .def_property_readonly(
          "failed", [](const PySimulation& s) { return s.sim().failed(); },
          "True when the run stopped because a state became non-finite (see error).")
      .def_property_readonly(
          "error", [](const PySimulation& s) { return s.sim().error(); },
          "Where the state became non-finite; \"\" unless failed.")
      .def_property_readonly(
          "positions", [](const PySimulation& s) { return from_vec3s(s.sim().state().position); },
          "Agent positions now, (N, 3) float64 in m: a copy (it does not follow later steps).")
      .def_property_readonly(
          "velocities", [](const PySimulation& s) { return from_vec3s(s.sim().state().velocity); },
          "Agent velocities now, (N, 3) float64 in m/s: a copy.")
      .def_property_readonly(
          "ids", [](const PySimulation& s) { return s.scenario().model->ids.to_vector(); },
          "Agent ids (list of str), in the row order of positions.")
      .def_property_readonly("roles", &PySimulation::roles,
                             "Agent roles (\"leader\", \"follower\", \"target\"), in row order.")
      .def_property_readonly("kinds", &PySimulation::kinds,
                             "Agent kinds (\"\" for none), in row order.")
      .def_property_readonly(
          "scenario", [](const PySimulation& s) { return s.scenario(); },
          "The Scenario this simulation runs.")
      .def("__repr__", [](const PySimulation& s) {
        return "<cohort.Simulation " + s.scenario().model->spec.name +
               " t=" + std::to_string(s.sim().state().t) + " s>";
      });
}

}  // namespace cohort::python
