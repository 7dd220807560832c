// sand._sand, collisions: collide (the record of `sand collide --json` plus per-monomer arrays) and
// read_record (a record through its one reader and serializer).
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Python.h>

#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "convert.hpp"
#include "sand/aggregate/aggregate.hpp"
#include "sand/collision/collision.hpp"
#include "sand/collision/source_spec.hpp"
#include "sand/core/error.hpp"
#include "sand/core/material.hpp"
#include "sand/physics/contact_model.hpp"
#include "sand/physics/engine_options.hpp"
#include "sand/record/collision_record.hpp"

namespace py = pybind11;
using nlohmann::json;
using sand_py::array_of;
using sand_py::int_array;

namespace {

// A generator spec or file name (str), or (positions, radius, info) of monomers in memory.
sand::collision::AggregateSource source_of(const py::object& obj, const std::string& what) {
  if (py::isinstance<py::str>(obj)) return sand::collision::parse_source(obj.cast<std::string>());
  if (!py::isinstance<py::tuple>(obj) || py::len(obj) != 3)
    throw sand::Error(what + ": expected a file name, a generator spec or (positions, radius, info)");
  const py::tuple t = obj.cast<py::tuple>();
  sand::collision::AggregateSource s;
  s.monomers = sand_py::aggregate_of(t[0], py::float_(t[1]).cast<double>(), t[2], what);
  // The same checks as a file read (overlapping or duplicate monomers), with the same messages.
  (void)sand::aggregate::parse_xyz(sand::aggregate::format_xyz(*s.monomers), what);
  return s;
}

py::dict collide_py(const py::object& a, const py::object& b, double v, double b_frac, std::uint64_t seed,
                    const sand::Material& material, const std::string& model, int threads, double dt,
                    double dt_fraction, double tvis, double max_time, double max_wall, const std::string& frames,
                    std::size_t frame_every, const std::string& pictures, const py::object& progress, bool arrays) {
  sand::collision::CollisionSpec spec;
  spec.projectile = source_of(a, "a");
  spec.target = source_of(b, "b");
  spec.velocity = v;
  spec.b_frac = b_frac;
  spec.seed = seed;
  spec.material = material;
  // The engine's ranges from its option table (physics/engine_options.hpp), named as the arguments.
  using sand::physics::engine_option;
  sand::physics::set_number(spec.engine, engine_option("threads"), threads, "threads");
  sand::physics::set_number(spec.engine, engine_option("dt"), dt, "dt");
  sand::physics::set_number(spec.engine, engine_option("dt_fraction"), dt_fraction, "dt_fraction");
  sand::physics::set_number(spec.engine, engine_option("viscoelastic_tvis"), tvis, "tvis");
  spec.engine.model = sand::physics::resolve_contact_model(model, spec.material, "model");
  spec.max_sim_time = max_time;
  spec.max_wall_seconds = max_wall;
  spec.frames_file = frames;
  spec.frame_every = frame_every;
  spec.pictures_prefix = pictures;

  std::vector<sand::Vec3> x0, x1, v1;
  std::vector<int> frag;
  sand::collision::CollideHooks hooks;
  // Called between blocks of steps on this thread: Ctrl-C stops the run, and the user's callback
  // sees the progress (and may stop it by returning False).
  hooks.progress = [&progress](double t, double t_max) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (progress.is_none()) return true;
    const py::object r = progress(t, t_max);
    return r.is_none() || r.cast<bool>();
  };
  if (arrays) {
    hooks.initial_positions = &x0;
    hooks.final_positions = &x1;
    hooks.final_velocities = &v1;
    hooks.fragment_of = &frag;
  }
  sand::record::CollisionRecord record;
  {
    py::gil_scoped_release release;
    record = sand::collision::collide(spec, hooks);
  }
  // The dict is the record's JSON, from its one serializer (as `sand collide --json`).
  py::dict out = sand_py::to_py(sand::record::to_json(record)).cast<py::dict>();
  if (arrays) {
    out["initial_positions"] = array_of(x0);
    out["positions"] = array_of(x1);
    out["velocities"] = array_of(v1);
    out["fragment"] = int_array(frag);
    const std::size_t n1 = record.N1;
    std::vector<int> origin(frag.size());
    for (std::size_t i = 0; i < origin.size(); ++i) origin[i] = i < n1 ? 0 : 1;
    out["origin"] = int_array(origin);
  }
  return out;
}

// A record (a dict, or the JSON text of a results line) read by the record's one reader and
// written again by its one serializer: checked, and the dict sand.collide gives for it.
py::dict read_record_py(const py::object& record) {
  json j;
  try {
    if (py::isinstance<py::str>(record)) j = json::parse(record.cast<std::string>());
    else if (py::isinstance<py::dict>(record)) j = sand_py::from_py(record);
    else
      throw sand::Error(fmt::format("record: expected a dict or a JSON string, got {}",
                                    std::string(py::str(py::type::of(record).attr("__name__")))));
  } catch (const json::exception& e) {
    throw sand::Error(fmt::format("record: not valid JSON ({})", e.what()));
  }
  return sand_py::to_py(sand::record::to_json(sand::record::record_from_json(j))).cast<py::dict>();
}

}  // namespace

void bind_collision(py::module_& m) {
  m.def("collide", &collide_py, py::arg("a"), py::arg("b"), py::arg("v"), py::arg("b_frac"), py::arg("seed"),
        py::arg("material"), py::arg("model"), py::arg("threads"), py::arg("dt"), py::arg("dt_fraction"),
        py::arg("tvis"), py::arg("max_time"), py::arg("max_wall"), py::arg("frames"), py::arg("frame_every"),
        py::arg("pictures"), py::arg("progress"), py::arg("arrays"),
        "one collision: the record of `sand collide --json`, with the per-monomer arrays if `arrays`");
  m.def("read_record", &read_record_py, py::arg("record"),
        "a collision record (a dict, or one line of a results file) read and written again by the record's "
        "reader and serializer: the same dict sand.collide gives; sand.Error names a missing or malformed key");
}
