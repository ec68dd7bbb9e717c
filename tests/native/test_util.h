// Helpers shared by the native tests.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/mesh/validity.h"
#include "core/ops/registry.h"

#define EXPECT_MESH_VALID(mesh)                                     \
  do {                                                              \
    const auto validity_report = polylab::check_validity(mesh);     \
    EXPECT_TRUE(validity_report.ok()) << validity_report.summary(); \
  } while (0)

/// Runs a registered operation with parameters as text, quietly.
inline polylab::OpResult run_op(polylab::Model& m, const std::string& name,
                                const std::vector<std::pair<std::string, std::string>>& params) {
  static polylab::Progress quiet;
  const polylab::Operation& o = polylab::registry().get(name);
  return polylab::run_operation(m, o, o.parse(params), quiet);
}

/// The message of the polylab::Error that f throws, or "(no error)".
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const polylab::Error& e) {
    return e.what();
  }
  return "(no error)";
}
