// The standard suite of the browser benchmark (bench/suite.json), run natively and in wasm
// under Node as suite.* cases: the reference figures the app's #bench page divides by. Each
// case runs as the page runs it: a sample, its prepare steps untimed, then the operation
// through run_operation on a fresh copy of the prepared model.
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "bench.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"

namespace polylab::bench {

namespace {

Progress quiet;

nlohmann::json read_suite() {
  std::ifstream in(std::string(POLYLAB_SOURCE_DIR) + "/bench/suite.json");
  if (!in.good()) return nlohmann::json::array();  // the cases are then simply not there
  return nlohmann::json::parse(in)["cases"];
}

const Model& sample(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Model>> made;
  auto& kept = made[name];
  if (!kept) kept = std::make_unique<Model>(Model{make_sample(name), {}});
  return *kept;
}

const ModelResolver resolver = [](const std::string& name) -> const Model& {
  if (name.rfind("sample:", 0) != 0)
    throw InputError("a suite parameter names only samples (sample:NAME), not " + name);
  return sample(name.substr(7));
};

OpResult run_step(Model& model, const nlohmann::json& step) {
  const Operation& op = polylab::registry().get(step[0].get<std::string>());
  return run_operation(model, op, op.parse(step[1]), quiet, &resolver);
}

struct SuiteCases {
  Model prepared, model;
  nlohmann::json last_figures;

  SuiteCases() {
    static const nlohmann::json suite = read_suite();
    for (const nlohmann::json& entry : suite) {
      const nlohmann::json* spec = &entry;
      Case c;
      c.name = "suite." + entry["name"].get<std::string>();
      c.repeats = entry.value("repeats", 3);
      c.prepare = [this, spec] {
        prepared = sample((*spec)["input"].get<std::string>());
        for (const nlohmann::json& step : (*spec)["prepare"]) run_step(prepared, step);
      };
      c.setup = [this] { model = prepared; };
      c.items_unit = "elements";
      c.run = [this, spec] {
        const bool cloud = model.mesh.n_faces() == 0;
        const double items = double(cloud ? model.mesh.n_vertices() : model.mesh.n_faces());
        last_figures = run_step(model, (*spec)["operation"]).figures;
        return items;
      };
      c.check = [this] {
        if (last_figures.contains("iterations") && last_figures["iterations"].is_number())
          report_figure("iterations", last_figures["iterations"].get<double>());
        report_figure("faces", double(model.mesh.n_faces()));
        report_figure("vertices", double(model.mesh.n_vertices()));
      };
      registry().push_back(std::move(c));
    }
  }
};

SuiteCases suite_cases;

}  // namespace
}  // namespace polylab::bench
