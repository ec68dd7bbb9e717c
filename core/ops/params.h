// Parameter schemas of operations and the validated values an operation runs with. The same
// schema validates text (CLI --param, shareable links) and JSON (the wasm bindings, the JS API).
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace polylab {

enum class ParamType {
  Int,
  Float,
  Bool,
  Choice,  // one of a fixed list of words
  Text,    // free text (bounded length)
  Model,   // another model: a file path or sample:NAME in the CLI, a model name in the web app
};

const char* param_type_name(ParamType type);

using ParamValue = std::variant<bool, int64_t, double, std::string>;

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Float;
  ParamValue default_value = 0.0;
  double min = -std::numeric_limits<double>::infinity();  // Int and Float only, inclusive
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // Choice only
  std::string unit;  // e.g. "model units", "fraction of the bbox diagonal", "degrees"
  std::string help;  // one short sentence for the form and `polylab ops`

  // Builders that read like the catalogue.
  static ParamSpec integer(std::string name, int64_t def, int64_t min, int64_t max,
                           std::string help, std::string unit = "");
  static ParamSpec number(std::string name, double def, double min, double max, std::string help,
                          std::string unit = "");
  static ParamSpec boolean(std::string name, bool def, std::string help);
  static ParamSpec choice(std::string name, std::vector<std::string> choices, std::string def,
                          std::string help);
  static ParamSpec model(std::string name, std::string help);
  static ParamSpec text(std::string name, std::string def, std::string help);
};

/// Validated values for every parameter of one operation (defaults filled in).
class ParamValues {
 public:
  int64_t integer(const std::string& name) const;
  double number(const std::string& name) const;  // Float, or Int converted
  bool boolean(const std::string& name) const;
  const std::string& text(const std::string& name) const;  // Choice, Text and Model
  /// True if the caller gave this parameter rather than taking its default.
  bool is_set(const std::string& name) const { return given_.count(name) > 0; }

  const std::map<std::string, ParamValue>& values() const { return values_; }
  nlohmann::ordered_json to_json() const;

 private:
  friend class ParamParser;
  const ParamValue& get(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
  std::map<std::string, bool> given_;
};

/// Checks user-supplied values against a schema. Every error names the operation, the parameter
/// and what was expected, and is thrown as InputError.
class ParamParser {
 public:
  ParamParser(std::string operation, const std::vector<ParamSpec>& specs)
      : operation_(std::move(operation)), specs_(specs) {}

  /// From NAME=VALUE text pairs (CLI, links). Later pairs override earlier ones.
  ParamValues from_text(const std::vector<std::pair<std::string, std::string>>& pairs) const;
  /// From a JSON object (numbers, booleans, strings).
  ParamValues from_json(const nlohmann::json& object) const;

 private:
  const ParamSpec& spec(const std::string& name) const;
  ParamValue parse_text(const ParamSpec& spec, const std::string& text) const;
  ParamValue parse_json(const ParamSpec& spec, const nlohmann::json& value) const;
  void check_range(const ParamSpec& spec, double value) const;
  ParamValues with_defaults() const;
  [[noreturn]] void fail(const std::string& message) const;

  std::string operation_;
  const std::vector<ParamSpec>& specs_;
};

/// The schema as JSON for the CLI (`polylab ops --json`) and the web form.
nlohmann::ordered_json param_spec_json(const ParamSpec& spec);

/// Text of a value as it appears in the CLI and links ("0.5", "true", "cotangent").
std::string param_value_text(const ParamValue& value);

}  // namespace polylab
