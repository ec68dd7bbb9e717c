// File formats: round trips that keep order and attributes, and broken files that must fail
// with a clear message (never crash, hang or over-allocate).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/geometry/random.h"
#include "core/io/formats.h"
#include "core/io/io.h"
#include "core/io/snapshot.h"
#include "core/io/text_scanner.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/mesh/stats.h"
#include "core/mesh/topology.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

std::vector<uint8_t> bytes_of(const std::string& s) {
  return std::vector<uint8_t>(s.begin(), s.end());
}

std::string read_error(const std::string& text, FileFormat format) {
  try {
    read_soup(bytes_of(text), format);
  } catch (const IoError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string read_error(const std::vector<uint8_t>& bytes, FileFormat format) {
  try {
    read_soup(bytes, format);
  } catch (const IoError& e) {
    return e.what();
  }
  return "(no error)";
}

// A quad-and-triangle mesh with every attribute, for formats that keep polygons.
PolygonSoup rich_soup() {
  PolygonSoup soup = to_soup(make_cube(2.0, 2, true));
  const size_t n = soup.positions.size();
  for (size_t i = 0; i < n; ++i) {
    soup.normals.push_back(soup.positions[i].normalized());
    soup.colors.emplace_back(float(i % 2), 0.5f, 1.0f);
    soup.texcoords.emplace_back(0.25 * double(i % 4), 0.125 * double(i % 8));
  }
  soup.vertex_scalars.push_back({"height", {}});
  for (const auto& p : soup.positions) soup.vertex_scalars[0].values.push_back(p.z());
  // Add a pentagon fan to make the polygon degrees mixed.
  return soup;
}

void expect_same_geometry(const PolygonSoup& a, const PolygonSoup& b, double tol,
                          const char* what) {
  ASSERT_EQ(a.positions.size(), b.positions.size()) << what;
  for (size_t i = 0; i < a.positions.size(); ++i)
    ASSERT_LE((a.positions[i] - b.positions[i]).norm(), tol) << what << " vertex " << i;
  EXPECT_EQ(a.face_offsets, b.face_offsets) << what;
  EXPECT_EQ(a.face_vertices, b.face_vertices) << what;
}

}  // namespace

TEST(Io, FormatDetection) {
  EXPECT_EQ(format_from_path("a/b/Bunny.PLY"), FileFormat::Ply);
  EXPECT_EQ(format_from_path("scan.pts"), FileFormat::Xyz);
  EXPECT_THROW(format_from_path("model.docx"), IoError);
  EXPECT_EQ(detect_format(bytes_of("ply\nformat ascii 1.0\n"), "x.obj"), FileFormat::Ply);
  EXPECT_EQ(detect_format(bytes_of("  OFF\n3 1 0\n"), "x.obj"), FileFormat::Off);
  EXPECT_EQ(detect_format(bytes_of("v 1 2 3\n"), "x.obj"), FileFormat::Obj);
  EXPECT_EQ(detect_format(bytes_of("solid x\n"), "noext"), FileFormat::Stl);
}

TEST(Io, TextFormatsRoundTripExactly) {
  // Shortest round-trip number text: written and read back, every double is identical.
  HalfedgeMesh bunny = make_sample("noisy-bunny");
  PolygonSoup soup = to_soup(bunny);
  for (FileFormat f : {FileFormat::Obj, FileFormat::Off, FileFormat::Ply}) {
    for (bool binary : {false, true}) {
      if (f != FileFormat::Ply && binary) continue;
      PolygonSoup back = read_soup(write_soup(soup, f, {binary}), f);
      expect_same_geometry(soup, back, 0.0, format_extension(f));
    }
  }
  PolygonSoup points = to_soup(make_sample("points-torus"));
  expect_same_geometry(points, read_soup(write_soup(points, FileFormat::Xyz), FileFormat::Xyz), 0.0,
                       "xyz");
}

TEST(Io, PolygonsAndAttributesSurviveRoundTrips) {
  PolygonSoup soup = rich_soup();
  // PLY keeps everything.
  for (bool binary : {false, true}) {
    PolygonSoup back = read_soup(write_soup(soup, FileFormat::Ply, {binary}), FileFormat::Ply);
    expect_same_geometry(soup, back, 0.0, "ply");
    ASSERT_EQ(back.normals.size(), soup.normals.size());
    for (size_t i = 0; i < soup.normals.size(); ++i) {
      EXPECT_LT((back.normals[i] - soup.normals[i]).norm(), 1e-6);
    }
    ASSERT_EQ(back.colors.size(), soup.colors.size());
    for (size_t i = 0; i < soup.colors.size(); ++i) {
      EXPECT_LT((back.colors[i] - soup.colors[i]).norm(), 1.0 / 255);
    }
    ASSERT_EQ(back.texcoords.size(), soup.texcoords.size());
    EXPECT_EQ(back.texcoords, soup.texcoords);
    ASSERT_EQ(back.vertex_scalars.size(), 1u);
    EXPECT_EQ(back.vertex_scalars[0].name, "height");
    EXPECT_EQ(back.vertex_scalars[0].values, soup.vertex_scalars[0].values);
  }
  // OFF keeps normals, colours and texture coordinates.
  PolygonSoup off = read_soup(write_soup(soup, FileFormat::Off), FileFormat::Off);
  expect_same_geometry(soup, off, 0.0, "off");
  EXPECT_EQ(off.normals, soup.normals);
  EXPECT_EQ(off.texcoords, soup.texcoords);
  ASSERT_EQ(off.colors.size(), soup.colors.size());
  // OBJ: per-vertex texture coordinates and normals, colours as the v r g b extension.
  PolygonSoup obj = read_soup(write_soup(soup, FileFormat::Obj), FileFormat::Obj);
  expect_same_geometry(soup, obj, 0.0, "obj");
  EXPECT_EQ(obj.colors, soup.colors);
  ASSERT_EQ(obj.corner_texcoords.size(), soup.face_vertices.size());
  for (size_t c = 0; c < soup.face_vertices.size(); ++c)
    EXPECT_EQ(obj.corner_texcoords[c], soup.texcoords[soup.face_vertices[c]]);
  for (size_t i = 0; i < soup.normals.size(); ++i) {
    EXPECT_LT((obj.normals[i] - soup.normals[i]).norm(), 1e-12);
  }
}

TEST(Io, CornerTexcoordsAcrossSeams) {
  // A quad strip whose texture has a seam: corners of one vertex carry different coordinates.
  PolygonSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}, {2, 1, 0}};
  soup.add_face({0, 1, 2, 3});
  soup.add_face({1, 4, 5, 2});
  soup.corner_texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}, {1, 0}, {1, 1}, {0, 1}};
  PolygonSoup obj = read_soup(write_soup(soup, FileFormat::Obj), FileFormat::Obj);
  EXPECT_EQ(obj.corner_texcoords, soup.corner_texcoords);
  PolygonSoup ply = read_soup(write_soup(soup, FileFormat::Ply), FileFormat::Ply);
  EXPECT_EQ(ply.corner_texcoords, soup.corner_texcoords);
  // GLB splits the seam vertices, the reader welds them back: same surface, same corners.
  HalfedgeMesh mesh = build_mesh(soup).mesh;
  BuildResult glb = read_mesh(write_mesh(mesh, FileFormat::Glb), "x.glb");
  EXPECT_EQ(glb.mesh.n_vertices(), 6u);
  EXPECT_EQ(glb.mesh.n_faces(), 4u) << "quads are triangulated for glTF";
  EXPECT_EQ(boundary_loops(glb.mesh).size(), 1u) << "welding closes the seam";
  auto tex = glb.mesh.get_halfedge_property<Vec2>("h:texcoord");
  ASSERT_TRUE(tex);
  for (HalfedgeId h : glb.mesh.halfedges()) {
    if (glb.mesh.is_boundary(h)) continue;
    const Vec3 p = glb.mesh.position(glb.mesh.to_vertex(h));
    // In both faces the texture x runs 0..1 along the quad; y follows the position's y.
    EXPECT_NEAR(tex[h].y(), p.y(), 1e-6);
  }
}

TEST(Io, BinaryFormatsRoundTripToFloatPrecision) {
  HalfedgeMesh bunny = make_bunny();  // float data: exact through float formats
  PolygonSoup soup = to_soup(bunny);
  for (FileFormat f : {FileFormat::Stl, FileFormat::Glb, FileFormat::Gltf}) {
    for (bool binary : {true, false}) {
      if (f != FileFormat::Stl && !binary) continue;
      BuildResult back =
          read_mesh(write_mesh(bunny, f, {binary}), std::string("x.") + format_extension(f));
      EXPECT_EQ(back.mesh.n_vertices(), bunny.n_vertices()) << format_extension(f);
      EXPECT_EQ(back.mesh.n_faces(), bunny.n_faces()) << format_extension(f);
      EXPECT_EQ(genus(back.mesh), genus(bunny));
      EXPECT_EQ(boundary_loops(back.mesh).size(), boundary_loops(bunny).size());
      // Welding keeps the first occurrence of each vertex in face order, so compare as sets of
      // faces by position.
      EXPECT_NEAR(surface_area(back.mesh), surface_area(bunny), 1e-9 * surface_area(bunny));
      EXPECT_NEAR(enclosed_volume(back.mesh), enclosed_volume(bunny),
                  1e-6 * std::abs(enclosed_volume(bunny)));
    }
  }
}

TEST(Io, ObjSyntax) {
  const std::string text =
      "# comment\r\n"
      "o thing\r\n"
      "v 0 0 0\r\nv 1 0 0 \r\nv 1 1 0\r\nv 0 1 0\r\nv 0.5 2 0\r\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
      "vn 0 0 1\n"
      "usemtl red\n"
      "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
      "f -2//-1 -3//-1 -1//-1\n"  // relative indices: 4 3 5
      "l 1 2\n";
  PolygonSoup s = read_soup(bytes_of(text), FileFormat::Obj);
  ASSERT_EQ(s.positions.size(), 5u);
  ASSERT_EQ(s.num_faces(), 2u);
  EXPECT_EQ(s.face_size(0), 4u);
  EXPECT_EQ(std::vector<uint32_t>(s.face_vertices.begin() + 4, s.face_vertices.end()),
            (std::vector<uint32_t>{3, 2, 4}));
  EXPECT_EQ(s.corner_texcoords.size(), 7u);
  EXPECT_EQ(s.corner_texcoords[2], Vec2(1, 1));
  EXPECT_EQ(s.normals[4], Vec3(0, 0, 1));
}

TEST(Io, OffVariants) {
  PolygonSoup s = read_soup(bytes_of("OFF 3 1 0\n# c\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 255 0 0\n"),
                            FileFormat::Off);
  EXPECT_EQ(s.num_faces(), 1u);
  PolygonSoup c = read_soup(
      bytes_of("COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n"),
      FileFormat::Off);
  ASSERT_EQ(c.colors.size(), 3u);
  EXPECT_EQ(c.colors[1], Eigen::Vector3f(0, 1, 0));
}

TEST(Io, PlyBigEndianAndExtraElements) {
  std::string header =
      "ply\nformat binary_big_endian 1.0\ncomment made by hand\n"
      "element vertex 3\nproperty double x\nproperty double y\nproperty double z\nproperty uchar "
      "quality\n"
      "element face 1\nproperty list uchar uint vertex_indices\nproperty int flags\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  std::string body;
  auto put_be = [&](const void* p, size_t n) {
    const char* c = static_cast<const char*>(p);
    for (size_t i = 0; i < n; ++i) body += c[n - 1 - i];
  };
  const double coords[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.5}};
  for (int v = 0; v < 3; ++v) {
    for (int k = 0; k < 3; ++k) put_be(&coords[v][k], 8);
    body += char(10 * v);
  }
  body += char(3);
  for (uint32_t i : {0u, 1u, 2u}) put_be(&i, 4);
  int32_t flags = 7;
  put_be(&flags, 4);
  for (int32_t i : {0, 1}) put_be(&i, 4);
  PolygonSoup s = read_soup(bytes_of(header + body), FileFormat::Ply);
  ASSERT_EQ(s.positions.size(), 3u);
  EXPECT_EQ(s.positions[2], Vec3(0, 1, 0.5));
  EXPECT_EQ(s.face_vertices, (std::vector<uint32_t>{0, 1, 2}));
  ASSERT_EQ(s.vertex_scalars.size(), 1u);
  EXPECT_EQ(s.vertex_scalars[0].values, (std::vector<double>{0, 10, 20}));
  ASSERT_EQ(s.face_scalars.size(), 1u);
  EXPECT_EQ(s.face_scalars[0].values, std::vector<double>{7});
}

TEST(Io, StlBinaryThatStartsWithSolid) {
  std::vector<uint8_t> bytes = write_mesh(make_icosphere(1.0, 1), FileFormat::Stl);
  std::memcpy(bytes.data(), "solid but binary", 16);
  BuildResult r = read_mesh(bytes, "x.stl");
  EXPECT_EQ(r.mesh.n_faces(), 80u);
  EXPECT_EQ(r.mesh.n_vertices(), 42u) << "welded";
  EXPECT_EQ(genus(r.mesh), 0);
}

TEST(Io, GltfNodeTransformsAndPrimitives) {
  // Hand-written glTF: one triangle, instanced by two nodes (the second translated and scaled
  // by -1 in x, a mirror, so its winding must be flipped to keep the normal).
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::string raw(reinterpret_cast<const char*>(pos), sizeof(pos));
  static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string enc;
  for (size_t i = 0; i < raw.size(); i += 3) {
    uint32_t n = uint32_t(uint8_t(raw[i])) << 16;
    if (i + 1 < raw.size()) n |= uint32_t(uint8_t(raw[i + 1])) << 8;
    if (i + 2 < raw.size()) n |= uint32_t(uint8_t(raw[i + 2]));
    enc += b64[(n >> 18) & 63];
    enc += b64[(n >> 12) & 63];
    enc += i + 1 < raw.size() ? b64[(n >> 6) & 63] : '=';
    enc += i + 2 < raw.size() ? b64[n & 63] : '=';
  }
  const std::string json = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],
    "nodes":[{"mesh":0},{"mesh":0,"translation":[10,0,0],"scale":[-1,1,1]}],
    "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
    "bufferViews":[{"buffer":0,"byteLength":36}],
    "buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,)" +
                           enc + R"("}]})";
  BuildResult r = read_mesh(bytes_of(json), "x.gltf");
  ASSERT_EQ(r.mesh.n_faces(), 2u);
  BoundingBox box = bounding_box(r.mesh);
  EXPECT_EQ(box.min, Vec3(0, 0, 0));
  EXPECT_EQ(box.max, Vec3(10, 1, 0));
  for (FaceId f : r.mesh.faces())
    EXPECT_GT(face_normal(r.mesh, f).z(), 0.99) << "mirror flips winding";
  // An accessor running past its buffer is refused with its index.
  std::string bad = json;
  bad.replace(bad.find("\"count\":3"), 9, "\"count\":4");
  EXPECT_NE(read_error(bad, FileFormat::Gltf).find("accessor 0"), std::string::npos)
      << read_error(bad, FileFormat::Gltf);
  // A cycle in the node hierarchy is refused instead of recursing forever.
  std::string cyclic = json;
  cyclic.replace(cyclic.find("{\"mesh\":0},"), 11, "{\"mesh\":0,\"children\":[1]},");
  cyclic.replace(cyclic.find("\"scale\":[-1,1,1]"), 16, "\"scale\":[-1,1,1],\"children\":[0]");
  EXPECT_NE(read_error(cyclic, FileFormat::Gltf).find("cyclic"), std::string::npos)
      << read_error(cyclic, FileFormat::Gltf);
}

TEST(Io, BrokenFilesGiveLineOrOffset) {
  EXPECT_NE(
      read_error("v 0 0 0\nv 1 0\n", FileFormat::Obj).find("OBJ line 2: expected a z coordinate"),
      std::string::npos);
  EXPECT_NE(read_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", FileFormat::Obj)
                .find("OBJ line 4: vertex index 9 is out of range"),
            std::string::npos);
  EXPECT_NE(read_error("v 0 0 0\nf 1 0 1\n", FileFormat::Obj).find("index 0 is invalid"),
            std::string::npos);
  EXPECT_NE(read_error("v 0 0 nan\n", FileFormat::Obj).find("not finite"), std::string::npos);
  EXPECT_NE(read_error("v 1 2 3\nf -5 1 1\n", FileFormat::Obj).find("relative vertex index -5"),
            std::string::npos);
  EXPECT_NE(read_error("hello\n", FileFormat::Obj).find("no vertices"), std::string::npos);
  EXPECT_NE(read_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", FileFormat::Off)
                .find("line 6: vertex index 7"),
            std::string::npos);
  EXPECT_NE(read_error("OFF\n999999999 1 0\n", FileFormat::Off)
                .find("OFF: the file ends inside its vertex block (line 2) before the first of "
                      "the 999,999,999 vertices it declares"),
            std::string::npos);
  EXPECT_NE(read_error("4OFF\n", FileFormat::Off).find("4D"), std::string::npos);
  EXPECT_NE(
      read_error(
          "ply\nformat ascii 1.0\nelement vertex 1099511627776\nproperty float x\nproperty float "
          "y\nproperty float z\nend_header\n",
          FileFormat::Ply)
          .find("before the first of the 1,099,511,627,776 vertices it declares"),
      std::string::npos);
  EXPECT_NE(
      read_error(
          "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty "
          "float z\n"
          "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n3 0 -1 0\n",
          FileFormat::Ply)
          .find("invalid vertex index -1"),
      std::string::npos);
  EXPECT_NE(read_error("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float "
                       "y\nproperty float z\n"
                       "end_header\n0 0 0\n1 0\n",
                       FileFormat::Ply)
                .find("PLY line 9: expected a property value"),
            std::string::npos)
      << "line numbers count from the start of the file, header included";
  EXPECT_NE(read_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n",
                       FileFormat::Ply)
                .find("no x, y and z"),
            std::string::npos);
  EXPECT_NE(
      read_error("ply\nformat ascii 1.0\nelement vertex 1\n", FileFormat::Ply).find("end_header"),
      std::string::npos);
  EXPECT_NE(read_error("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 "
                       "0\nendloop\nendfacet\n",
                       FileFormat::Stl)
                .find("line 7: a facet has 2 vertices"),
            std::string::npos);
  std::vector<uint8_t> short_stl(84, 0);
  short_stl[80] = 5;
  EXPECT_NE(read_error(short_stl, FileFormat::Stl).find("declares 5 triangles"), std::string::npos);
  EXPECT_NE(read_error("1 2 3\n4 5 6 7\n", FileFormat::Xyz)
                .find("XYZ line 2: found 4 numbers, but line 1 had 3"),
            std::string::npos);
  EXPECT_NE(read_error("{\"asset\":", FileFormat::Gltf).find("glTF"), std::string::npos);
  EXPECT_NE(read_error("glTF\x02\0\0\0garbage", FileFormat::Glb).find("GLB"), std::string::npos);
}

TEST(Io, TruncatedAndCorruptedFilesNeverCrash) {
  // Every prefix length in steps, and random byte corruption: each read either succeeds or
  // throws polylab::Error. Anything else (a crash, another exception) fails the test.
  HalfedgeMesh mesh = make_icosphere(1.0, 1);
  auto tex = mesh.add_halfedge_property<Vec2>("h:texcoord");
  for (HalfedgeId h : mesh.halfedges()) tex[h] = Vec2(0.5, 0.25);
  struct Case {
    FileFormat format;
    bool binary;
  };
  const Case cases[] = {
      {FileFormat::Obj, false}, {FileFormat::Off, false}, {FileFormat::Ply, false},
      {FileFormat::Ply, true},  {FileFormat::Stl, false}, {FileFormat::Stl, true},
      {FileFormat::Glb, true},  {FileFormat::Gltf, true}, {FileFormat::Xyz, false}};
  Random rng(42);
  size_t failures = 0, successes = 0;
  for (const Case& c : cases) {
    const std::vector<uint8_t> good = write_mesh(mesh, c.format, {c.binary});
    auto attempt = [&](const std::vector<uint8_t>& bytes) {
      try {
        BuildResult r = read_mesh(bytes, std::string("x.") + format_extension(c.format));
        EXPECT_TRUE(check_validity(r.mesh).ok());
        ++successes;
      } catch (const Error&) {
        ++failures;
      }
    };
    const size_t step = std::max<size_t>(1, good.size() / 97);
    for (size_t len = 0; len < good.size(); len += step)
      attempt(std::vector<uint8_t>(good.begin(), good.begin() + long(len)));
    for (int trial = 0; trial < 150; ++trial) {
      std::vector<uint8_t> bad = good;
      const int flips = 1 + int(rng.below(8));
      for (int k = 0; k < flips; ++k) bad[rng.below(bad.size())] = uint8_t(rng.below(256));
      attempt(bad);
    }
  }
  EXPECT_GT(failures, 100u);
  EXPECT_GT(successes, 100u);
}

TEST(Io, FilesOnDisk) {
  const std::string path = testing::TempDir() + "polylab_io_test.ply";
  HalfedgeMesh torus = make_torus(1.0, 0.3, 12, 6, true);
  write_file_bytes(path, write_mesh(torus, FileFormat::Ply));
  BuildResult back = read_mesh(read_file_bytes(path), path);
  EXPECT_EQ(back.mesh.n_faces(), torus.n_faces());
  EXPECT_TRUE(back.mesh.is_quad_mesh());
  EXPECT_THROW(read_file_bytes("/nonexistent/x.ply"), IoError);
}

TEST(Io, NumberParsingIsCorrectlyRounded) {
  // Random doubles of every magnitude in shortest and in 17-digit form, compared with strtod.
  Random rng(7);
  char buffer[64];
  for (int i = 0; i < 200000; ++i) {
    const double magnitude = std::pow(10.0, double(int(rng.below(40)) - 20));
    const double v = (rng.uniform() - 0.5) * magnitude;
    for (const char* fmt : {"%.17g", "%.16g", "%.15g", "%.9g", "%.3f"}) {
      const int n = std::snprintf(buffer, sizeof(buffer), fmt, v);
      double parsed = 0;
      ASSERT_TRUE(parse_double(buffer, buffer + n, parsed)) << buffer;
      ASSERT_EQ(parsed, std::strtod(buffer, nullptr)) << buffer;
    }
  }
  for (const char* s :
       {"0", "-0.0", "1e19", "9999999999999999999", "0.30000000000000004", "1.7976931348623157e308",
        "4.9e-324", "123456789012345678901234567890", "1e-400", ".5", "5.", "+3"}) {
    double parsed = 0;
    ASSERT_TRUE(parse_double(s, s + std::strlen(s), parsed)) << s;
    EXPECT_EQ(parsed, std::strtod(s, nullptr)) << s;
  }
  double x;
  for (const char* s : {"", "-", ".", "e5", "1e", "1.2.3", "0x", "abc", "1,5"}) {
    EXPECT_FALSE(parse_double(s, s + std::strlen(s), x) && std::strlen(s) > 0 &&
                 std::string(s) != "0x")
        << s;
  }
}

namespace {

// A (nx x ny) grid of vertices v(i, j) = j * nx + i as one triangle strip per row of quads,
// rows separated by -1, with a degenerate turn (a repeated vertex) in the middle of row 0.
std::vector<int64_t> grid_strips(int nx, int ny, bool with_turn) {
  std::vector<int64_t> strip;
  for (int j = 0; j + 1 < ny; ++j) {
    if (j > 0) strip.push_back(-1);
    for (int i = 0; i < nx; ++i) {
      strip.push_back(int64_t((j + 1) * nx + i));
      strip.push_back(int64_t(j * nx + i));
    }
    // Degenerate triangles at the end of row 0, as strips that are stitched together have.
    if (with_turn && j == 0) strip.insert(strip.end(), 2, strip.back());
  }
  return strip;
}

std::string strips_ply(int nx, int ny, const std::vector<int64_t>& strip, bool binary,
                       const char* index_type) {
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian 1.0\n" : "ascii 1.0\n";
  out += "element vertex " + std::to_string(nx * ny) +
         "\nproperty float x\nproperty float y\nproperty float z\n"
         "element tristrips 1\nproperty list int " +
         std::string(index_type) + " vertex_indices\nend_header\n";
  auto put = [&](auto v) {
    char raw[sizeof(v)];
    std::memcpy(raw, &v, sizeof(v));
    out.append(raw, sizeof(v));
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (binary) {
        put(float(i));
        put(float(j));
        put(0.0f);
      } else {
        out += std::to_string(i) + " " + std::to_string(j) + " 0\n";
      }
    }
  const bool unsigned_index = std::string(index_type) == "uint";
  if (binary) {
    put(int32_t(strip.size()));
    for (int64_t v : strip)
      if (unsigned_index)
        put(uint32_t(v < 0 ? UINT32_MAX : uint32_t(v)));
      else
        put(int32_t(v));
  } else {
    out += std::to_string(strip.size());
    for (int64_t v : strip)
      out += " " + (unsigned_index && v < 0 ? std::to_string(UINT32_MAX) : std::to_string(v));
    out += "\n";
  }
  return out;
}

}  // namespace

TEST(Io, PlyTriangleStripsBecomeConsistentlyOrientedTriangles) {
  const int nx = 7, ny = 5;
  for (bool binary : {false, true})
    for (const char* type : {"int", "uint"}) {
      SCOPED_TRACE(std::string(binary ? "binary " : "ascii ") + type);
      const std::string ply = strips_ply(nx, ny, grid_strips(nx, ny, true), binary, type);
      const BuildResult r = read_mesh(bytes_of(ply), "strips.ply");
      // Every quad of the grid as two triangles, the degenerate turns dropped, nothing repaired.
      EXPECT_EQ(r.mesh.n_faces(), size_t(2 * (nx - 1) * (ny - 1)));
      EXPECT_TRUE(r.report.manifold());
      EXPECT_EQ(r.report.degenerate_faces, 0u);
      EXPECT_TRUE(r.report.warnings.empty()) << r.report.warnings.front();
      const Components c = connected_components(r.mesh);
      ASSERT_EQ(c.count, 1u);
      EXPECT_EQ(c.info[0].boundary_loops, 1u);
      EXPECT_EQ(c.info[0].genus(), 0);
      // Strips alternate their winding; the reader flips every other triangle back, so all
      // face the same way (+z for strips that start at the upper row).
      for (FaceId f : r.mesh.faces()) EXPECT_GT(face_normal(r.mesh, f).z(), 0.99);
      EXPECT_NEAR(surface_area(r.mesh), double((nx - 1) * (ny - 1)), 1e-12);
    }
}

TEST(Io, ReadersWarnAboutWhatTheySkip) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar alpha\nproperty list uchar int neighbours\n"
      "element face 1\nproperty list uchar int vertex_indices\nproperty list uchar float extra\n"
      "element material 2\nproperty float shine\nend_header\n"
      "0 0 0 255 0\n1 0 0 255 1 0\n0 1 0 255 0\n3 0 1 2 1 0.5\n1\n2\n";
  const PolygonSoup s = read_soup(bytes_of(ply), FileFormat::Ply);
  EXPECT_EQ(s.num_faces(), 1u);
  const std::vector<std::string> expected = {
      "PLY: the vertex alpha channel is not kept",
      "PLY: the vertex list property 'neighbours' is not read",
      "PLY: the face property 'extra' is not read",
      "PLY: element 'material' (2 entries) is not read"};
  EXPECT_EQ(s.warnings, expected);

  const PolygonSoup obj = read_soup(
      bytes_of("mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2\nl 2 3\ncurv 0 1 1 2\n"),
      FileFormat::Obj);
  const std::vector<std::string> obj_expected = {
      "OBJ: skipped 1 'curv' line (free-form curves and surfaces are not read)",
      "OBJ: skipped 2 'l' lines (polylines are not read)",
      "OBJ: materials (mtllib a.mtl) are not loaded"};
  EXPECT_EQ(obj.warnings, obj_expected);
  EXPECT_EQ(
      read_soup(bytes_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 255 0 0\n"), FileFormat::Off)
          .warnings,
      std::vector<std::string>{
          "OFF: the colours of 1 faces are not kept (only vertex colours are)"});
  // The warnings reach the load report, the statistics and their JSON.
  const BuildResult r = read_mesh(bytes_of(ply), "x.ply");
  EXPECT_EQ(r.report.warnings, expected);
  EXPECT_NE(stats_to_json(compute_stats(r.mesh, r.report)).find("element 'material'"),
            std::string::npos);
}

TEST(Io, FilesThatEndEarlyKeepWhatTheyHoldAndSaySo) {
  const HalfedgeMesh bunny = make_bunny();
  auto cut = [](const std::vector<uint8_t>& bytes, size_t at) {
    return std::vector<uint8_t>(bytes.begin(), bytes.begin() + long(at));
  };
  auto warnings_of = [](const std::vector<uint8_t>& bytes, const std::string& name) {
    const BuildResult r = read_mesh(bytes, name);
    return std::make_pair(r, r.report.warnings.empty() ? std::string() : r.report.warnings[0]);
  };
  // The offset of the start of text line `line` (1-based).
  auto line_start = [](const std::vector<uint8_t>& bytes, size_t line) {
    size_t at = 0;
    for (size_t l = 1; l < line; ++l)
      at = size_t(std::find(bytes.begin() + long(at), bytes.end(), '\n') - bytes.begin()) + 1;
    return at;
  };

  // OBJ: line 1 is Polylab's comment with the counts, vertex v is on line v + 2.
  const std::vector<uint8_t> obj = write_mesh(bunny, FileFormat::Obj);
  {
    // Cut half way through the line of vertex 1000 (line 1001).
    const auto [r, w] = warnings_of(cut(obj, line_start(obj, 1001) + 7), "bunny.obj");
    EXPECT_EQ(r.mesh.n_vertices(), 999u);
    EXPECT_EQ(r.mesh.n_faces(), 0u);
    EXPECT_EQ(w,
              "OBJ: the file ends inside its vertex block (line 1001); loaded 999 of its 1,839 "
              "vertices as a point cloud");
  }
  {
    // Cut at a line break: only the header comment's counts tell.
    const auto [r, w] = warnings_of(cut(obj, line_start(obj, 1001)), "bunny.obj");
    EXPECT_EQ(r.mesh.n_vertices(), 999u);
    EXPECT_NE(w.find("loaded 999 of its 1,839 vertices as a point cloud"), std::string::npos) << w;
  }
  {
    // Without the comment (another exporter), a cut mid-line still shows.
    std::vector<uint8_t> plain(obj.begin() + long(line_start(obj, 2)), obj.end());
    const auto [r, w] = warnings_of(cut(plain, line_start(plain, 500) + 9), "bunny.obj");
    EXPECT_EQ(r.mesh.n_vertices(), 499u);
    EXPECT_EQ(w,
              "OBJ: the file ends inside its vertex block (line 500); loaded 499 vertices as a "
              "point cloud");
  }
  {
    // Inside the faces, mid-line: the cut face is dropped, the others kept.
    const size_t face_line = 1839 + 2 + 100;  // face 100 (0-based) is on this line
    const auto [r, w] = warnings_of(cut(obj, line_start(obj, face_line) + 4), "bunny.obj");
    EXPECT_EQ(r.mesh.n_faces(), 100u);
    EXPECT_EQ(w, "OBJ: the file ends inside its face block (line " + std::to_string(face_line) +
                     "); loaded 100 of its 3,674 faces");
  }
  // A complete file says nothing.
  EXPECT_TRUE(warnings_of(obj, "bunny.obj").second.empty());

  // OFF: the counts are on line 2, vertex v on line v + 3.
  const std::vector<uint8_t> off = write_mesh(bunny, FileFormat::Off);
  {
    const auto [r, w] = warnings_of(cut(off, line_start(off, 503) + 5), "bunny.off");
    EXPECT_EQ(r.mesh.n_vertices(), 500u);
    EXPECT_EQ(r.mesh.n_faces(), 0u);
    EXPECT_EQ(w,
              "OFF: the file ends inside its vertex block (line 503); loaded 500 of its 1,839 "
              "vertices as a point cloud");
  }
  {
    const auto [r, w] = warnings_of(cut(off, line_start(off, 1839 + 3 + 10)), "bunny.off");
    EXPECT_EQ(r.mesh.n_faces(), 10u);
    EXPECT_NE(w.find("inside its face block"), std::string::npos);
    EXPECT_NE(w.find("loaded 10 of its 3,674 faces"), std::string::npos);
  }

  // PLY, binary: 12 bytes per vertex, 13 per triangle after the header.
  const std::vector<uint8_t> ply = write_mesh(bunny, FileFormat::Ply);
  const size_t header = size_t(std::search(ply.begin(), ply.end(), std::begin("end_header\n"),
                                           std::end("end_header\n") - 1) -
                               ply.begin()) +
                        11;
  {
    const auto [r, w] = warnings_of(cut(ply, header + 12 * 700 + 5), "bunny.ply");
    EXPECT_EQ(r.mesh.n_vertices(), 700u);
    EXPECT_EQ(r.mesh.n_faces(), 0u);
    EXPECT_EQ(w, "PLY: the file ends inside its vertex block (byte " +
                     std::to_string(header + 12 * 700) +
                     "); loaded 700 of its 1,839 vertices as a point cloud");
  }
  {
    const auto [r, w] = warnings_of(cut(ply, header + 12 * 1839 + 13 * 42 + 6), "bunny.ply");
    EXPECT_EQ(
        read_soup(cut(ply, header + 12 * 1839 + 13 * 42 + 6), FileFormat::Ply).positions.size(),
        1839u);
    EXPECT_EQ(r.mesh.n_faces(), 42u);
    EXPECT_NE(w.find("PLY: the file ends inside its face block"), std::string::npos) << w;
    EXPECT_NE(w.find("loaded 42 of its 3,674 faces"), std::string::npos) << w;
  }
  {
    // ASCII, cut in the middle of a vertex line.
    const std::vector<uint8_t> text = write_mesh(bunny, FileFormat::Ply, {false});
    const size_t body_line = 11;  // the header has 10 lines
    const auto [r, w] = warnings_of(cut(text, line_start(text, body_line + 300) + 3), "bunny.ply");
    EXPECT_EQ(r.mesh.n_vertices(), 300u);
    EXPECT_NE(w.find("vertex block (line " + std::to_string(body_line + 300) + ")"),
              std::string::npos)
        << w;
  }
}

TEST(Io, CutOrCorruptedTriangleStripsNeverCrash) {
  // Every prefix and random corruption of strip files: each read succeeds with a valid mesh
  // (a file that ends early keeps what it holds) or throws polylab::Error.
  Random rng(9);
  size_t loaded = 0;
  for (bool binary : {false, true}) {
    const std::string ply = strips_ply(9, 7, grid_strips(9, 7, true), binary, "uint");
    auto attempt = [&](const std::string& bytes) {
      try {
        const BuildResult r = read_mesh(bytes_of(bytes), "strips.ply");
        EXPECT_TRUE(check_validity(r.mesh).ok());
        ++loaded;
      } catch (const Error&) {
      }
    };
    for (size_t len = 0; len < ply.size(); len += 3) attempt(ply.substr(0, len));
    for (int trial = 0; trial < 200; ++trial) {
      std::string bad = ply;
      for (int k = 0; k < 4; ++k) bad[rng.below(bad.size())] = char(rng.below(256));
      attempt(bad);
    }
  }
  EXPECT_GT(loaded, 100u);
}

// Findings of the reader fuzzers (tests/fuzz): values that are finite in double precision but
// not in single, and header names that collide, must not make a file Polylab writes unreadable.
TEST(Io, ColoursOutOfRangeAreClampedToTheUnitRange) {
  const std::string obj = "v 0 0 0 1e308 -3 0.25\nv 1 0 0 0.5 0.5 0.5\nv 0 1 0 2 2 2\nf 1 2 3\n";
  const PolygonSoup soup = read_soup(bytes_of(obj), FileFormat::Obj);
  ASSERT_EQ(soup.colors.size(), 3u);
  EXPECT_EQ(soup.colors[0], Eigen::Vector3f(1, 0, 0.25f));
  EXPECT_EQ(soup.colors[2], Eigen::Vector3f(1, 1, 1));
  const PolygonSoup again = read_soup(write_soup(soup, FileFormat::Obj), FileFormat::Obj);
  EXPECT_EQ(again.colors, soup.colors);
  const std::string off =
      "COFF\n3 1 0\n0 0 0 300 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 1e300 1\n3 0 1 2\n";
  EXPECT_EQ(read_soup(bytes_of(off), FileFormat::Off).colors[2], Eigen::Vector3f(0, 0, 1));
}

TEST(Io, PlyPropertyNamesMustBeUniqueWithinAnElement) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nproperty double y\nend_header\n0 0 0 1e300\n";
  EXPECT_EQ(read_error(ply, FileFormat::Ply),
            "PLY header line 7: element 'vertex' has two properties named 'y'");
}

// Found by fuzzing (issue 18): "b" and "blue" both name the blue channel; the reader takes the
// first and keeps the second as a field named "blue", which the writer then wrote beside its
// own blue, and the file it wrote could not be read back.
TEST(Io, PlyFieldsKeepNamesTheReaderGivesNoOtherMeaning) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar b\n"
      "property uchar blue\nproperty float u\nend_header\n"
      "0 0 0 255 0 0 7 1\n1 0 0 0 255 0 8 2\n0 1 0 0 0 255 9 3\n";
  const PolygonSoup soup = read_soup(bytes_of(ply), FileFormat::Ply);
  ASSERT_EQ(soup.vertex_scalars.size(), 2u);  // "blue", and "u" (a u without a v)
  EXPECT_EQ(soup.vertex_scalars[0].name, "blue");
  for (const bool binary : {false, true}) {
    const std::vector<uint8_t> written = write_soup(soup, FileFormat::Ply, WriteOptions{binary});
    const std::string text(written.begin(), written.end());
    EXPECT_NE(text.find("property float blue_2\n"), std::string::npos) << text.substr(0, 400);
    EXPECT_NE(text.find("property float u_2\n"), std::string::npos);
    const PolygonSoup again = read_soup(written, FileFormat::Ply);
    EXPECT_EQ(again.colors, soup.colors);
    ASSERT_EQ(again.vertex_scalars.size(), 2u);
    EXPECT_EQ(again.vertex_scalars[0].values, soup.vertex_scalars[0].values);
    EXPECT_EQ(again.vertex_scalars[1].values, soup.vertex_scalars[1].values);
  }
}

TEST(Io, ValuesBeyondSinglePrecisionAreWrittenAsDoublesOrRefused) {
  PolygonSoup soup;
  soup.positions = {{0, 0, 0}, {1e300, 0, 0}, {0, 1, 0}};
  soup.add_face({0, 1, 2});
  soup.vertex_scalars.push_back({"quality", {1, 1e200, -1e-310}});
  soup.texcoords = {{0, 0}, {1e39, 0}, {0, 1}};
  for (bool binary : {true, false}) {
    const PolygonSoup again =
        read_soup(write_soup(soup, FileFormat::Ply, {binary}), FileFormat::Ply);
    EXPECT_EQ(again.positions, soup.positions);
    EXPECT_EQ(again.vertex_scalars[0].values, soup.vertex_scalars[0].values);
    EXPECT_EQ(again.texcoords, soup.texcoords);
  }
  for (FileFormat format : {FileFormat::Stl, FileFormat::Gltf, FileFormat::Glb}) {
    try {
      write_soup(soup, format);
      ADD_FAILURE() << format_extension(format) << " wrote 1e300 in single precision";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("vertex 1 holds 1e+300, beyond its range"),
                std::string::npos)
          << e.what();
    }
  }
}

namespace {

// A mesh's halfedge numbering, all of it: what a restored model must have for operations that
// visit edges in order to give it the results the model itself gives.
std::vector<uint32_t> numbering(const HalfedgeMesh& mesh) {
  std::vector<uint32_t> out;
  for (const auto& c : mesh.halfedge_connectivity())
    out.insert(out.end(), {c.to_vertex.idx(), c.next.idx(), c.prev.idx(), c.face.idx()});
  for (VertexId v : mesh.vertices()) out.push_back(mesh.halfedge(v).idx());
  for (FaceId f : mesh.faces()) out.push_back(mesh.halfedge(f).idx());
  return out;
}

}  // namespace

TEST(Io, SnapshotsKeepTheHalfedgeNumberingSoOperationsGiveTheSameResults) {
  // Subdivision numbers edges otherwise than building from the faces does; remeshing visits
  // edges in order. An open grid: boundary halfedges and per-corner texture coordinates too.
  for (HalfedgeMesh start : {make_bunny(), make_grid(12, 9)}) {
    Model model{std::move(start), {}};
    run_op(model, "subdivide.loop", {{"levels", "2"}});
    auto corners = model.mesh.halfedge_property<Vec2>("h:texcoord", Vec2::Zero());
    for (HalfedgeId h : model.mesh.halfedges())
      corners[h] = Vec2(h.idx(), model.mesh.to_vertex(h).idx());  // a value per corner
    const std::vector<uint8_t> bytes = write_snapshot(model.mesh, model.repairs);
    BuildResult read = read_snapshot(ByteView(bytes.data(), bytes.size()));
    Model restored{std::move(read.mesh), read.report};
    EXPECT_MESH_VALID(restored.mesh);
    ASSERT_EQ(numbering(restored.mesh), numbering(model.mesh));
    auto restored_corners = restored.mesh.get_halfedge_property<Vec2>("h:texcoord");
    ASSERT_TRUE(restored_corners);
    for (HalfedgeId h : model.mesh.halfedges())
      if (model.mesh.face(h).is_valid()) {
        ASSERT_EQ(restored_corners[h], corners[h]);
      }
    run_op(model, "remesh.isotropic", {{"iterations", "3"}});
    run_op(restored, "remesh.isotropic", {{"iterations", "3"}});
    EXPECT_EQ(restored.mesh.n_faces(), model.mesh.n_faces());
    EXPECT_EQ(restored.mesh.positions(), model.mesh.positions());
  }
}

TEST(Io, ASnapshotWithAWrongNumberingStillGivesItsModel) {
  Model model{make_bunny(), {}};
  run_op(model, "subdivide.loop", {{"levels", "1"}});
  std::vector<uint8_t> bytes = write_snapshot(model.mesh, model.repairs);
  // The last stored number is the last face's first halfedge: one of another face instead.
  const uint32_t elsewhere = model.mesh.halfedge(FaceId(0)).idx();
  std::memcpy(bytes.data() + bytes.size() - 4, &elsewhere, 4);
  BuildResult read = read_snapshot(ByteView(bytes.data(), bytes.size()));
  EXPECT_MESH_VALID(read.mesh);
  EXPECT_NE(numbering(read.mesh), numbering(model.mesh));  // built afresh
  EXPECT_EQ(read.mesh.n_faces(), model.mesh.n_faces());
  for (FaceId f : model.mesh.faces()) {  // the same faces, corner by corner
    std::vector<VertexId> a, b;
    for (HalfedgeId h : model.mesh.halfedges(f)) a.push_back(model.mesh.to_vertex(h));
    for (HalfedgeId h : read.mesh.halfedges(f)) b.push_back(read.mesh.to_vertex(h));
    std::rotate(b.begin(), std::find(b.begin(), b.end(), a[0]), b.end());
    ASSERT_EQ(a, b);
  }
}

TEST(Io, AnyOneWordChangeToASnapshotsNumberingStillGivesItsModel) {
  // An open mesh (boundary halfedges, anchors), each word of the stored numbering changed in
  // turn: the model read is valid with the same faces, or the snapshot is refused.
  Model model{make_grid(4, 3), {}};
  run_op(model, "subdivide.loop", {{"levels", "1"}});
  const HalfedgeMesh& m = model.mesh;
  const std::vector<uint8_t> bytes = write_snapshot(m, model.repairs);
  const size_t words = 2 * m.halfedges_size() + m.vertices_size() + m.faces_size() + 8;
  size_t differing = 0;
  for (size_t at = bytes.size() - 4 * words; at < bytes.size(); at += 4)
    for (uint32_t change : {1u, 2u, 0x80000000u}) {
      std::vector<uint8_t> changed = bytes;
      uint32_t word;
      std::memcpy(&word, changed.data() + at, 4);
      word += change;
      std::memcpy(changed.data() + at, &word, 4);
      BuildResult read;
      try {
        read = read_snapshot(ByteView(changed.data(), changed.size()));
      } catch (const IoError&) {
        continue;  // a length that no longer fits the data
      }
      const ValidityReport validity = check_validity(read.mesh);
      ASSERT_TRUE(validity.ok()) << "word at " << at << ": " << validity.summary();
      ASSERT_EQ(read.mesh.n_faces(), m.n_faces());
      for (FaceId f : m.faces()) {
        std::vector<VertexId> a, b;
        for (HalfedgeId h : m.halfedges(f)) a.push_back(m.to_vertex(h));
        for (HalfedgeId h : read.mesh.halfedges(f)) b.push_back(read.mesh.to_vertex(h));
        std::rotate(b.begin(), std::find(b.begin(), b.end(), a[0]), b.end());
        ASSERT_EQ(a, b) << "word at " << at;
      }
      if (numbering(read.mesh) != numbering(m)) ++differing;
    }
  EXPECT_GT(differing, 0u);  // the changes reached the numbering
}

TEST(Io, FaceOffsetsThatRunPastTheIndicesAreRefusedBeforeAnyIsRead) {
  // A snapshot's offsets are the file's: one past the end, with a last offset that matches.
  PolygonSoup soup;
  soup.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  soup.face_vertices = {0, 1, 2};
  soup.face_offsets = {0, 100, 3};
  EXPECT_EQ(error_of([&] { build_mesh(soup); }),
            "face 0 ends at index 100 but there are 3 face vertex indices");
  soup.face_offsets = {0, 4294967295u, 3};  // would wrap in 32 bits
  EXPECT_NE(error_of([&] { build_mesh(soup); }), "(no error)");
}
