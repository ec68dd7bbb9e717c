// The arguments of `polylab run`: operations, their parameters, files and options, parsed and
// validated before any work starts (OPERATIONS.md fixes the interface). A function of its own so
// the parameter fuzzer (tests/fuzz) drives exactly what the CLI runs.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/io/io.h"
#include "core/ops/registry.h"

namespace polylab {

struct RunStep {
  const Operation* op = nullptr;
  std::vector<std::pair<std::string, std::string>> text;  // NAME=VALUE as given
  ParamValues values;                                     // validated against op's schema
};

struct RunArgs {
  std::vector<RunStep> steps;
  std::string input;
  std::string output;  // empty: no file written
  FileFormat output_format = FileFormat::Ply;
  bool json = false;
  bool quiet = false;
  WriteOptions write;
};

/// Parses `run`'s arguments (everything after the word run). Throws InputError or IoError with
/// a message naming the argument at fault.
RunArgs parse_run_args(const std::vector<std::string>& args);

}  // namespace polylab
