// polylab: the command-line tool over the core. No algorithms here: it parses arguments, loads
// and saves models, and drives the core (OPERATIONS.md fixes the interface).
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cli/fetch_url.h"
#include "cli/run_args.h"
#include "core/error.h"
#include "core/io/io.h"
#include "core/mesh/stats.h"
#include "core/ops/boundary_schema.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"

using namespace polylab;

namespace {

const char* const kUsage =
    "usage:\n"
    "  polylab info FILE [--json]     statistics of a model\n"
    "  polylab convert IN OUT         convert; the format follows OUT's extension\n"
    "  polylab ops [--json]           every operation with its parameters\n"
    "  polylab run OP IN [OUT] [--param NAME=VALUE]... [--json]\n"
    "                                 run an operation; OUT receives the result\n"
    "  polylab run OP1 --param ... --then OP2 --param ... IN OUT\n"
    "                                 a pipeline of operations\n"
    "  polylab samples                list the built-in samples (use them as sample:NAME)\n"
    "  polylab schema                 the JSON schema of stats, operations and results\n"
    "\n"
    "FILE and IN may be a file (.obj .off .ply .stl .gltf .glb .xyz), sample:NAME or an\n"
    "http(s):// address.\n"
    "Options: --ascii writes PLY and STL as text; --quiet hides progress.\n";

struct Loaded {
  HalfedgeMesh mesh;
  BuildReport repairs;
};

Loaded load_input(const std::string& arg) {
  if (arg.rfind("sample:", 0) == 0) return {make_sample(arg.substr(7)), {}};
  if (is_url(arg)) {
    const std::string address = url_address(arg);
    const std::string name = url_file_name(address);
    BuildResult r = read_mesh(fetch_url(address), name);
    for (const std::string& w : r.report.warnings) std::cerr << name << ": warning: " << w << "\n";
    return {std::move(r.mesh), r.report};
  }
  std::string base_dir = ".";
  const size_t slash = arg.find_last_of('/');
  if (slash != std::string::npos) base_dir = arg.substr(0, slash);
  BuildResult r = read_mesh(read_file_bytes(arg), arg, {base_dir});
  for (const std::string& w : r.report.warnings) std::cerr << arg << ": warning: " << w << "\n";
  return {std::move(r.mesh), r.report};
}

int command_info(const std::vector<std::string>& args) {
  std::string input;
  bool json = false;
  for (const std::string& a : args) {
    if (a == "--json")
      json = true;
    else if (!a.empty() && a[0] == '-')
      throw InputError("info: unknown option '" + a + "'");
    else if (input.empty())
      input = a;
    else
      throw InputError("info takes one file");
  }
  if (input.empty()) throw InputError("info needs a file");
  Loaded m = load_input(input);
  const MeshStats stats = compute_stats(m.mesh, m.repairs);
  if (json) {
    std::cout << stats_to_json(stats) << "\n";
  } else {
    std::cout << input << "\n" << stats_to_text(stats);
  }
  return 0;
}

int command_convert(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  WriteOptions options;
  for (const std::string& a : args) {
    if (a == "--ascii")
      options.binary = false;
    else if (!a.empty() && a[0] == '-')
      throw InputError("convert: unknown option '" + a + "'");
    else
      files.push_back(a);
  }
  if (files.size() != 2) throw InputError("convert needs IN and OUT");
  const FileFormat out_format = format_from_path(files[1]);
  Loaded m = load_input(files[0]);
  write_file_bytes(files[1], write_mesh(m.mesh, out_format, options));
  return 0;
}

std::string param_summary(const ParamSpec& p) {
  std::string s = p.name + " (" + param_type_name(p.type);
  if (p.type == ParamType::Choice) {
    std::string list;
    for (const std::string& c : p.choices) list += (list.empty() ? "" : "|") + c;
    s += ": " + list;
  }
  if ((p.type == ParamType::Int || p.type == ParamType::Float) && std::isfinite(p.min))
    s += ", " + param_value_text(p.min) + ".." + param_value_text(p.max);
  s += ", default " +
       (p.type == ParamType::Model ? std::string("none") : param_value_text(p.default_value));
  if (!p.unit.empty()) s += ", " + p.unit;
  return s + ")";
}

int command_ops(const std::vector<std::string>& args) {
  bool json = false;
  for (const std::string& a : args) {
    if (a == "--json")
      json = true;
    else
      throw InputError("ops: unknown argument '" + a + "'");
  }
  if (json) {
    std::cout << operations_json().dump(2) << "\n";
    return 0;
  }
  std::string topic;
  for (const Operation& op : registry().all()) {
    if (op.topic() != topic) {
      topic = op.topic();
      std::cout << "\n" << topic << "\n";
    }
    std::cout << "  " << op.name << "  " << op.description << " [" << input_kind_name(op.input)
              << "]\n      after " << op.reference << "\n";
    for (const ParamSpec& p : op.params)
      std::cout << "      " << param_summary(p) << "\n        " << p.help << "\n";
  }
  return 0;
}

int command_run(const std::vector<std::string>& args) {
  // Validate everything before doing any work.
  const RunArgs run = parse_run_args(args);
  Loaded loaded = load_input(run.input);
  Model model{std::move(loaded.mesh), loaded.repairs};
  // Other models named by parameters (reference, target): "original" is the input as loaded,
  // "previous" the model before the current step; anything else is loaded on demand and kept.
  const Model original = model;
  Model previous = model;
  std::map<std::string, std::unique_ptr<Model>> others;
  ModelResolver resolver = [&](const std::string& name) -> const Model& {
    if (name == "original") return original;
    if (name == "previous") return previous;
    auto& slot = others[name];
    if (!slot) {
      Loaded other = load_input(name);
      slot = std::make_unique<Model>(Model{std::move(other.mesh), other.repairs});
    }
    return *slot;
  };
  const bool show = !run.quiet && isatty(STDERR_FILENO);
  nlohmann::ordered_json report = nlohmann::ordered_json::object();
  for (const RunStep& step : run.steps) {
    const std::string name = step.op->name;
    Progress progress(
        [&](double f, const std::string& stage) {
          if (show)
            std::fprintf(stderr, "\r%s: %-40s %3d%%", name.c_str(), stage.c_str(), int(f * 100));
        },
        nullptr, std::chrono::milliseconds(100));
    previous = model;
    const OpResult r = run_operation(model, *step.op, step.values, progress, &resolver);
    if (show) std::fprintf(stderr, "\r%s: done in %.2f s%40s\n", name.c_str(), r.seconds, "");
    std::string key = name;
    for (int n = 2; report.contains(key); ++n) key = name + "#" + std::to_string(n);
    nlohmann::ordered_json figures = r.figures;
    figures["seconds"] = r.seconds;
    if (r.trace.enabled) figures["trace"] = trace_json(r.trace);  // with trace=true
    report[key] = std::move(figures);
  }
  if (!run.output.empty())
    write_file_bytes(run.output, write_mesh(model.mesh, run.output_format, run.write));
  if (run.json) {
    const nlohmann::ordered_json& out = run.steps.size() == 1 ? report.begin().value() : report;
    std::cout << out.dump(2) << "\n";
  }
  return 0;
}

int command_samples() {
  for (const SampleInfo& s : list_samples())
    std::printf("sample:%-16s %s%s\n", s.name.c_str(), s.description.c_str(),
                s.point_cloud ? " (points)" : "");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::fputs(kUsage, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  try {
    if (command == "info") return command_info(args);
    if (command == "convert") return command_convert(args);
    if (command == "samples") return command_samples();
    if (command == "ops") return command_ops(args);
    if (command == "run") return command_run(args);
    if (command == "schema" && args.empty()) {
      std::cout << boundary_schema().dump(2) << "\n";
      return 0;
    }
    std::fprintf(stderr, "polylab: unknown command '%s'\n%s", command.c_str(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "polylab: %s\n", e.what());
    return 1;
  }
}
