// The same answer natively and in wasm (issue 18): the pipelines of tests/pipelines/
// pipelines.json run here, under ctest, and their counts and figures are written to
// pipelines.native.json in the build folder; tests/web/pipelines.test.ts
// runs the same pipelines in wasm and compares. Here each pipeline also runs twice and must give
// bit-identical figures, and every iterative step must say why it stopped.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/mesh/stats.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"

namespace polylab {
namespace {

nlohmann::json read_pipelines() {
  std::ifstream in(std::string(POLYLAB_SOURCE_DIR) + "/tests/pipelines/pipelines.json");
  EXPECT_TRUE(in.good());
  return nlohmann::json::parse(in)["pipelines"];
}

// Figures without the times, which differ from run to run.
nlohmann::ordered_json without_times(const nlohmann::ordered_json& figures) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (auto it = figures.begin(); it != figures.end(); ++it)
    if (it.key().find("seconds") == std::string::npos)
      out[it.key()] = it->is_object() ? without_times(*it) : *it;
  return out;
}

// One pipeline's record: every step's figures, then the result's statistics and a checksum of
// its vertices in order.
nlohmann::ordered_json run_pipeline(const nlohmann::json& pipeline,
                                    const std::map<std::string, Model>& results, Model& model) {
  model = Model{make_sample(pipeline["input"].get<std::string>()), {}};
  std::map<std::string, Model> samples;
  const ModelResolver resolver = [&](const std::string& name) -> const Model& {
    if (name.rfind('@', 0) == 0) return results.at(name.substr(1));  // "@NAME": a pipeline's
    auto it = samples.find(name);                                    // "sample:NAME"
    if (it == samples.end())
      it = samples.emplace(name, Model{make_sample(name.substr(7)), {}}).first;
    return it->second;
  };
  auto stats = [&] {
    return nlohmann::ordered_json::parse(stats_to_json(compute_stats(model.mesh, model.repairs)));
  };
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  steps.push_back({{"operation", "load"}, {"figures", stats()}});
  for (const nlohmann::json& step : pipeline["steps"]) {
    const Operation& op = registry().get(step[0].get<std::string>());
    Progress quiet;
    const OpResult r = run_operation(model, op, op.parse(step[1]), quiet, &resolver);
    steps.push_back({{"operation", op.name}, {"figures", without_times(r.figures)}});
  }
  // The vertices' order: statistics agree whatever it is, but what follows a step (a cut, a
  // pin, a seed) may not. Positions as the renderer's floats, as tests/web/pipelines.test.ts
  // reads them.
  double order = 0;
  for (size_t i = 0; i < model.mesh.positions().size(); ++i) {
    const Vec3& p = model.mesh.positions()[i];
    order += double(i % 97 + 1) *
             (double(float(p.x())) + 2 * double(float(p.y())) + 3 * double(float(p.z())));
  }
  return {{"steps", steps}, {"stats", stats()}, {"vertex_order", order}};
}

nlohmann::ordered_json run_all() {
  std::map<std::string, Model> results;
  nlohmann::ordered_json records = nlohmann::ordered_json::object();
  for (const nlohmann::json& pipeline : read_pipelines()) {
    const std::string name = pipeline["name"];
    Model model;
    records[name] = run_pipeline(pipeline, results, model);
    results[name] = std::move(model);
  }
  return records;
}

TEST(Pipelines, GiveTheSameFiguresEveryRunAndSayWhyTheyStopped) {
  const nlohmann::ordered_json first = run_all();
  std::ofstream(std::string(POLYLAB_BINARY_DIR) + "/pipelines.native.json")
      << first.dump(1) << "\n";
  const nlohmann::ordered_json second = run_all();
  for (auto it = first.begin(); it != first.end(); ++it) {
    SCOPED_TRACE(it.key());
    EXPECT_EQ(it->dump(), second[it.key()].dump());
    for (const auto& step : (*it)["steps"]) {
      const auto& figures = step["figures"];
      if (figures.contains("iterations")) {
        EXPECT_TRUE(figures.contains("stopped")) << step["operation"] << ": " << figures.dump();
        // These pipelines settle well within their caps (ICP used to run to its cap natively on
        // the two scans, flipping between two sets of pairs, where wasm stopped at 12).
        EXPECT_NE(figures.value("stopped", ""), "iteration cap") << step["operation"];
      }
    }
  }
}

}  // namespace
}  // namespace polylab
