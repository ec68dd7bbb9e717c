// One reader/writer pair per file format. Readers turn bytes into a polygon soup and throw
// IoError with a line number or byte offset for anything malformed; they never read out of
// bounds and allocate at most in proportion to the input size. What they skip, and a file that
// ends early (whose whole entries they keep), goes into the soup's warnings. Writers keep
// vertex and face order.
#pragma once

#include <string>
#include <vector>

#include "core/io/bytes.h"
#include "core/mesh/polygon_soup.h"

namespace polylab {

/// Wavefront OBJ: v (with optional r g b), vt, vn, polygon faces with slashed and negative
/// indices; groups are ignored, and materials, lines and curves skipped with a warning. Corner
/// vt become corner_texcoords, vn are averaged per vertex. A last line cut off half way is
/// dropped with a warning, as is a file shorter than the counts its header comment declares.
PolygonSoup read_obj(ByteView bytes);
std::vector<uint8_t> write_obj(const PolygonSoup& soup);

/// OFF with the optional ST, C and N prefixes (texture coordinates, colours, normals).
PolygonSoup read_off(ByteView bytes);
std::vector<uint8_t> write_off(const PolygonSoup& soup);

/// PLY, ASCII or binary in either byte order. Vertex x y z, nx ny nz, red green blue,
/// texture coordinates (u v, s t, texture_u texture_v), the face vertex_indices and texcoord
/// lists, and tristrips (vertex_indices with -1 restarting a strip) are understood; other
/// scalar properties become scalar fields; other elements and list properties are skipped
/// with a warning. A body that ends early keeps its whole entries and says so in a warning.
PolygonSoup read_ply(ByteView bytes);
std::vector<uint8_t> write_ply(const PolygonSoup& soup, bool binary = true);

/// STL, ASCII or binary; identical vertex positions are welded.
PolygonSoup read_stl(ByteView bytes);
/// Binary or ASCII STL; polygons are fan-triangulated (triangulate the mesh first for
/// non-convex polygons).
std::vector<uint8_t> write_stl(const PolygonSoup& soup, bool binary = true);

/// Point lists: x y z per line, optionally with an intensity (4 columns) or a normal
/// (6 columns, or 7 with intensity).
PolygonSoup read_xyz(ByteView bytes);
std::vector<uint8_t> write_xyz(const PolygonSoup& soup);

/// glTF 2.0 (JSON with embedded or, natively, external buffers) and GLB, through tinygltf: every
/// triangle and point primitive of the default scene with node transforms applied; identical
/// positions are welded so seams in the file do not become holes.
PolygonSoup read_gltf(ByteView bytes, bool binary, const std::string& base_dir);
/// GLB (binary) or glTF with an embedded buffer; one primitive of triangles (or points) with
/// POSITION, NORMAL, TEXCOORD_0 (vertices are split along texture seams), COLOR_0 and scalar
/// fields as application attributes "_NAME".
std::vector<uint8_t> write_gltf(const PolygonSoup& soup, bool binary);

}  // namespace polylab
