// Small pieces shared by operation registrations (not algorithms).
#pragma once

#include <string>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/ops/registry.h"

namespace polylab {

/// The mesh itself if it is made of triangles, else a triangulated copy in `storage`. Both
/// have the same vertices (triangulation only adds edges and faces), so per-vertex results
/// computed on the returned mesh apply to the original.
const HalfedgeMesh& triangles_of(const HalfedgeMesh& mesh, HalfedgeMesh& storage,
                                 Progress& progress);

/// A per-vertex mask from a field: the vertices where the vertex field NAME is above 0.5, or
/// the vertices of faces where the face field NAME is. Empty name: an empty mask (all).
/// Throws InputError naming the fields the model has if there is no such field.
std::vector<uint8_t> selection_from_field(const HalfedgeMesh& mesh, const std::string& name);

/// Writes values (indexed by VertexId) into the double property v:NAME and declares the field.
void store_vertex_field(Model& model, OpContext& ctx, const std::string& name,
                        const std::vector<double>& values);

/// Writes values (indexed by FaceId) into the double property f:NAME and declares the field.
void store_face_field(Model& model, OpContext& ctx, const std::string& name,
                      const std::vector<double>& values);

/// The live vertices of a model and their unit normals: its own v:normal, else a mesh's vertex
/// normals, else, when `estimate` is set, normals estimated for a cloud (PCA over `normals_k`
/// neighbours with MST orientation; `*estimated` tells). Otherwise `normals` stays empty.
/// InputError for fewer than `min_points` points or a coordinate that is not finite, naming
/// `what`.
void model_points(const HalfedgeMesh& mesh, size_t min_points, bool estimate, Progress& progress,
                  const std::string& what, std::vector<Vec3>& points, std::vector<Vec3>& normals,
                  bool* estimated = nullptr, int normals_k = 12);

/// The numbers of a text parameter, separated by spaces or commas; false if some word is not a
/// finite number.
bool parse_numbers(const std::string& text, std::vector<double>& out);

/// Figures comparing positions before and after a filter: the largest and RMS displacement as
/// fractions of the bounding-box diagonal, and for closed meshes the relative volume change.
void report_displacement(const HalfedgeMesh& before, const HalfedgeMesh& after, OpContext& ctx);

}  // namespace polylab
