// libFuzzer target for the CLI's parameter parsing: the input is split at newlines into the
// arguments of `polylab run` (operation names, --param NAME=VALUE, --then, files, options) and
// parsed exactly as the CLI parses them, then each step's values go through the JSON path the
// wasm bindings use. Every rejection must be an InputError or IoError with a message; accepted
// values must lie within their schema's range and choices.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli/run_args.h"
#include "core/error.h"

using namespace polylab;

namespace {

[[noreturn]] void finding(const std::string& detail) {
  std::fprintf(stderr, "fuzz finding: %s\n", detail.c_str());
  std::abort();
}

void check_in_schema(const Operation& op, const ParamValues& values) {
  for (const ParamSpec& spec : op.params) {
    const ParamValue& v = values.values().at(spec.name);
    if (spec.type == ParamType::Int || spec.type == ParamType::Float) {
      const double x =
          spec.type == ParamType::Int ? double(std::get<int64_t>(v)) : std::get<double>(v);
      if (!std::isfinite(x) || x < spec.min || x > spec.max)
        finding(op.name + " accepted " + spec.name + " = " + param_value_text(v) +
                " outside its range");
    }
    if (spec.type == ParamType::Choice) {
      const std::string& word = std::get<std::string>(v);
      bool known = false;
      for (const std::string& c : spec.choices) known = known || c == word;
      if (!known) finding(op.name + " accepted " + spec.name + " = '" + word + "'");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> args(1);
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == '\n')
      args.emplace_back();
    else
      args.back().push_back(char(data[i]));
  }
  RunArgs run;
  try {
    run = parse_run_args(args);
  } catch (const Error& e) {
    if (std::string(e.what()).empty()) finding("an error without a message");
    return 0;
  }
  for (const RunStep& step : run.steps) {
    check_in_schema(*step.op, step.values);
    // The same values as JSON text (what the bindings receive) must be accepted and mean the same.
    const ParamValues again = step.op->parse(nlohmann::json::parse(step.values.to_json().dump()));
    if (again.values() != step.values.values())
      finding(step.op->name + ": the JSON form of accepted values reads back differently");
  }
  return 0;
}
