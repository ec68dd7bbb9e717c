// Helpers shared by the native tests.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/mesh/validity.h"

#define EXPECT_MESH_VALID(mesh)                                     \
  do {                                                              \
    const auto validity_report = polylab::check_validity(mesh);     \
    EXPECT_TRUE(validity_report.ok()) << validity_report.summary(); \
  } while (0)

/// The message of the polylab::Error that f throws, or "(no error)".
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const polylab::Error& e) {
    return e.what();
  }
  return "(no error)";
}
