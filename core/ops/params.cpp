#include "core/ops/params.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/io/text_scanner.h"

namespace polylab {

namespace {

constexpr size_t kMaxTextLength = 4096;

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(15);
  s << v;
  return s.str();
}

}  // namespace

const char* param_type_name(ParamType type) {
  switch (type) {
    case ParamType::Int:
      return "int";
    case ParamType::Float:
      return "float";
    case ParamType::Bool:
      return "bool";
    case ParamType::Choice:
      return "choice";
    case ParamType::Text:
      return "text";
    case ParamType::Model:
      return "model";
  }
  return "";
}

ParamSpec ParamSpec::integer(std::string name, int64_t def, int64_t min, int64_t max,
                             std::string help, std::string unit) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::Int;
  s.default_value = def;
  s.min = double(min);
  s.max = double(max);
  s.help = std::move(help);
  s.unit = std::move(unit);
  return s;
}

ParamSpec ParamSpec::number(std::string name, double def, double min, double max, std::string help,
                            std::string unit) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::Float;
  s.default_value = def;
  s.min = min;
  s.max = max;
  s.help = std::move(help);
  s.unit = std::move(unit);
  return s;
}

ParamSpec ParamSpec::boolean(std::string name, bool def, std::string help) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::Bool;
  s.default_value = def;
  s.help = std::move(help);
  return s;
}

ParamSpec ParamSpec::choice(std::string name, std::vector<std::string> choices, std::string def,
                            std::string help) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::Choice;
  s.choices = std::move(choices);
  s.default_value = std::move(def);
  s.help = std::move(help);
  return s;
}

ParamSpec ParamSpec::text(std::string name, std::string def, std::string help) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::Text;
  s.default_value = std::move(def);
  s.help = std::move(help);
  return s;
}

ParamSpec ParamSpec::model(std::string name, std::string help) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = ParamType::Model;
  s.default_value = std::string();
  s.help = std::move(help);
  return s;
}

const ParamValue& ParamValues::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw Error("internal: parameter '" + name + "' is not defined");
  return it->second;
}

int64_t ParamValues::integer(const std::string& name) const {
  return std::get<int64_t>(get(name));
}

double ParamValues::number(const std::string& name) const {
  const ParamValue& v = get(name);
  if (auto i = std::get_if<int64_t>(&v)) return double(*i);
  return std::get<double>(v);
}

bool ParamValues::boolean(const std::string& name) const {
  return std::get<bool>(get(name));
}

const std::string& ParamValues::text(const std::string& name) const {
  return std::get<std::string>(get(name));
}

nlohmann::ordered_json ParamValues::to_json() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& entry : values_) {
    const std::string& name = entry.first;  // a structured binding cannot be captured in C++17
    std::visit([&](const auto& v) { j[name] = v; }, entry.second);
  }
  return j;
}

std::string param_value_text(const ParamValue& value) {
  if (auto b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (auto i = std::get_if<int64_t>(&value)) return std::to_string(*i);
  if (auto d = std::get_if<double>(&value)) return number_text(*d);
  return std::get<std::string>(value);
}

void ParamParser::fail(const std::string& message) const {
  throw InputError(operation_ + ": " + message);
}

const ParamSpec& ParamParser::spec(const std::string& name) const {
  for (const ParamSpec& s : specs_)
    if (s.name == name) return s;
  std::string known;
  for (const ParamSpec& s : specs_) known += (known.empty() ? "" : ", ") + s.name;
  fail("unknown parameter '" + name.substr(0, 64) + "'" +
       (known.empty() ? "; this operation takes no parameters" : "; its parameters are " + known));
}

void ParamParser::check_range(const ParamSpec& s, double v) const {
  if (!(v >= s.min && v <= s.max))
    fail("parameter '" + s.name + "' must be between " + number_text(s.min) + " and " +
         number_text(s.max) + " (got " + number_text(v) + ")");
}

namespace {

// Well-formed UTF-8 (RFC 3629: shortest forms, no surrogates, at most U+10FFFF). Text values go
// into JSON reports and the web app's history, which hold only valid text.
bool is_utf8(const std::string& text) {
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const auto* end = p + text.size();
  while (p < end) {
    const unsigned c = *p++;
    if (c < 0x80) continue;
    int more = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the range of the first continuation byte
    if (c >= 0xC2 && c <= 0xDF) {
      more = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      more = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      more = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return false;
    }
    for (int k = 0; k < more; ++k, lo = 0x80, hi = 0xBF)
      if (p >= end || *p < lo || *p++ > hi) return false;
  }
  return true;
}

}  // namespace

ParamValue ParamParser::parse_text(const ParamSpec& s, const std::string& text) const {
  switch (s.type) {
    case ParamType::Int: {
      int64_t v;
      if (!parse_int64(text.data(), text.data() + text.size(), v))
        fail("parameter '" + s.name + "' must be a whole number (got '" + text.substr(0, 64) +
             "')");
      check_range(s, double(v));
      return v;
    }
    case ParamType::Float: {
      double v;
      if (!parse_double(text.data(), text.data() + text.size(), v) || !std::isfinite(v))
        fail("parameter '" + s.name + "' must be a number (got '" + text.substr(0, 64) + "')");
      check_range(s, v);
      return v;
    }
    case ParamType::Bool:
      if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
      if (text == "false" || text == "0" || text == "no" || text == "off") return false;
      fail("parameter '" + s.name + "' must be true or false (got '" + text.substr(0, 64) + "')");
    case ParamType::Choice: {
      for (const std::string& c : s.choices)
        if (c == text) return text;
      std::string list;
      for (const std::string& c : s.choices) list += (list.empty() ? "" : ", ") + c;
      fail("parameter '" + s.name + "' must be one of " + list + " (got '" + text.substr(0, 64) +
           "')");
    }
    case ParamType::Text:
    case ParamType::Model:
      if (text.size() > kMaxTextLength) fail("parameter '" + s.name + "' is too long");
      if (!is_utf8(text)) fail("parameter '" + s.name + "' is not valid UTF-8 text");
      return text;
  }
  fail("internal: unknown parameter type");
}

ParamValue ParamParser::parse_json(const ParamSpec& s, const nlohmann::json& v) const {
  switch (s.type) {
    case ParamType::Int:
      if (v.is_number_integer()) {
        const int64_t i = v.get<int64_t>();
        check_range(s, double(i));
        return i;
      }
      if (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>() &&
          std::abs(v.get<double>()) < 9e15) {
        check_range(s, v.get<double>());
        return int64_t(v.get<double>());
      }
      fail("parameter '" + s.name + "' must be a whole number (got " + v.dump().substr(0, 64) +
           ")");
    case ParamType::Float:
      if (!v.is_number())
        fail("parameter '" + s.name + "' must be a number (got " + v.dump().substr(0, 64) + ")");
      check_range(s, v.get<double>());
      return v.get<double>();
    case ParamType::Bool:
      if (!v.is_boolean())
        fail("parameter '" + s.name + "' must be true or false (got " + v.dump().substr(0, 64) +
             ")");
      return v.get<bool>();
    case ParamType::Choice:
    case ParamType::Text:
    case ParamType::Model:
      if (!v.is_string())
        fail("parameter '" + s.name + "' must be text (got " + v.dump().substr(0, 64) + ")");
      return parse_text(s, v.get<std::string>());
  }
  fail("internal: unknown parameter type");
}

ParamValues ParamParser::with_defaults() const {
  ParamValues values;
  for (const ParamSpec& s : specs_) values.values_[s.name] = s.default_value;
  return values;
}

ParamValues ParamParser::from_text(
    const std::vector<std::pair<std::string, std::string>>& pairs) const {
  ParamValues values = with_defaults();
  for (const auto& [name, text] : pairs) {
    const ParamSpec& s = spec(name);
    values.values_[s.name] = parse_text(s, text);
    values.given_[s.name] = true;
  }
  return values;
}

ParamValues ParamParser::from_json(const nlohmann::json& object) const {
  if (!object.is_null() && !object.is_object()) fail("parameters must be an object of name: value");
  ParamValues values = with_defaults();
  if (object.is_null()) return values;
  for (auto it = object.begin(); it != object.end(); ++it) {
    const ParamSpec& s = spec(it.key());
    values.values_[s.name] = parse_json(s, it.value());
    values.given_[s.name] = true;
  }
  return values;
}

nlohmann::ordered_json param_spec_json(const ParamSpec& s) {
  nlohmann::ordered_json j;
  j["name"] = s.name;
  j["type"] = param_type_name(s.type);
  std::visit([&](const auto& v) { j["default"] = v; }, s.default_value);
  if (s.type == ParamType::Int || s.type == ParamType::Float) {
    if (std::isfinite(s.min)) j["min"] = s.min;
    if (std::isfinite(s.max)) j["max"] = s.max;
  }
  if (s.type == ParamType::Choice) j["choices"] = s.choices;
  if (!s.unit.empty()) j["unit"] = s.unit;
  j["help"] = s.help;
  return j;
}

}  // namespace polylab
