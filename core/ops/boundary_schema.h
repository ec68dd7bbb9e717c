// The schema of everything that crosses the wasm boundary as JSON: the statistics of a model,
// the operation catalogue, a run's result and the samples. It is written once, here; a native
// test checks the writers (stats_to_json, operations_json, run_result_json, samples_json)
// against it key by key, and the build generates the TypeScript types and the engine's runtime
// checks from it (scripts/generate_types.mjs), so the two sides cannot drift apart.
//
// Format: {"version", "types": {NAME: {"doc", TYPE}}}, where a TYPE is one of
//   "int" | "number" | "bool" | "string" | "json"      (json: any JSON value)
//   {"array": TYPE} | {"record": TYPE}                   (record: an object of NAME: TYPE)
//   {"ref": NAME} | {"enum": [words]} | {"one_of": [TYPE, ...]}
//   {"object": [{"name", "type": TYPE, "optional": bool, "doc"}, ...]}
#pragma once

#include <nlohmann/json.hpp>

namespace polylab {

nlohmann::ordered_json boundary_schema();

}  // namespace polylab
