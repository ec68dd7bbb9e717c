#include "cli/run_args.h"

#include "core/error.h"

namespace polylab {

RunArgs parse_run_args(const std::vector<std::string>& args) {
  RunArgs run;
  std::vector<std::string> files;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* flag) -> const std::string& {
      if (i + 1 >= args.size()) throw InputError(std::string(flag) + " needs a value");
      return args[++i];
    };
    if (a == "--param" || a == "-p") {
      const std::string& kv = value("--param");
      const size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError("--param takes NAME=VALUE, got '" + kv + "'");
      if (run.steps.empty()) throw InputError("--param must follow an operation");
      run.steps.back().text.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else if (a == "--then") {
      run.steps.push_back({&registry().get(value("--then")), {}, {}});
    } else if (a == "--json") {
      run.json = true;
    } else if (a == "--quiet") {
      run.quiet = true;
    } else if (a == "--ascii") {
      run.write.binary = false;
    } else if (!a.empty() && a[0] == '-') {
      throw InputError("run: unknown option '" + a + "'");
    } else if (run.steps.empty()) {
      run.steps.push_back({&registry().get(a), {}, {}});
    } else {
      files.push_back(a);
    }
  }
  if (run.steps.empty()) throw InputError("run needs an operation (see `polylab ops`)");
  if (files.empty()) throw InputError("run needs an input file or sample:NAME");
  if (files.size() > 2)
    throw InputError("run takes IN and optionally OUT, got " + std::to_string(files.size()) +
                     " files");
  for (RunStep& s : run.steps) s.values = s.op->parse(s.text);
  run.input = files[0];
  if (files.size() == 2) {
    run.output = files[1];
    run.output_format = format_from_path(run.output);
  }
  return run;
}

}  // namespace polylab
