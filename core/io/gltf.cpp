#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "core/io/formats.h"
#include "core/io/number_format.h"
#include "core/io/reader_notes.h"
#include "core/io/tinygltf_config.h"
#include "core/mesh/weld.h"

namespace polylab {

namespace {

bool ignore_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                  const unsigned char*, int, void*) {
  return true;  // geometry only: images are neither decoded nor required
}

// File access for .gltf files with external buffers. Only used natively with a base folder;
// in the browser there is no file system and the message says so.
struct FileAccess {
  bool allowed = false;
};
bool file_exists(const std::string& path, void* user) {
  if (!static_cast<FileAccess*>(user)->allowed) return false;
  std::ifstream f(path, std::ios::binary);
  return bool(f);
}
std::string expand_path(const std::string& path, void*) {
  return path;
}
bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
  if (!static_cast<FileAccess*>(user)->allowed) {
    if (err) *err = "external file '" + path + "' cannot be read here; use GLB or embedded buffers";
    return false;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (err) *err = "cannot open '" + path + "'";
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return true;
}
bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "writing files is not supported";
  return false;
}

size_t component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return 8;
  }
  return 0;
}

double read_component(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(double(v) / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? double(*p) / 255.0 : double(*p);
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(double(v) / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? double(v) / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
  }
  return 0;
}

// Reads accessor `index` as `components` numbers per element, with every offset checked
// against its buffer view and buffer.
std::vector<double> read_accessor(const tinygltf::Model& m, int index, int components,
                                  const std::string& what) {
  auto fail = [&](const std::string& why) -> void {
    throw IoError("glTF: accessor " + std::to_string(index) + " (" + what + ") " + why);
  };
  if (index < 0 || size_t(index) >= m.accessors.size()) fail("does not exist");
  const tinygltf::Accessor& a = m.accessors[size_t(index)];
  if (a.sparse.isSparse) fail("is sparse, which is not supported");
  if (tinygltf::GetNumComponentsInType(uint32_t(a.type)) != components)
    fail("has " + std::to_string(tinygltf::GetNumComponentsInType(uint32_t(a.type))) +
         " components per element, expected " + std::to_string(components));
  const size_t csize = component_size(a.componentType);
  if (csize == 0) fail("has an unknown component type");
  if (a.bufferView < 0 || size_t(a.bufferView) >= m.bufferViews.size())
    fail("refers to a missing buffer view");
  const tinygltf::BufferView& bv = m.bufferViews[size_t(a.bufferView)];
  if (bv.buffer < 0 || size_t(bv.buffer) >= m.buffers.size()) fail("refers to a missing buffer");
  const std::vector<unsigned char>& data = m.buffers[size_t(bv.buffer)].data;
  const size_t element = csize * size_t(components);
  const size_t stride = bv.byteStride ? bv.byteStride : element;
  if (stride < element) fail("has a byte stride smaller than its elements");
  const uint64_t start = uint64_t(bv.byteOffset) + a.byteOffset;
  if (a.count > 0) {
    const uint64_t end = start + uint64_t(stride) * (a.count - 1) + element;
    if (end > uint64_t(bv.byteOffset) + bv.byteLength || end > data.size())
      fail("reaches byte " + std::to_string(end) + " beyond its buffer of " +
           std::to_string(data.size()) + " bytes");
  }
  std::vector<double> out(a.count * size_t(components));
  for (size_t i = 0; i < a.count; ++i) {
    const unsigned char* p = data.data() + start + i * stride;
    for (int c = 0; c < components; ++c) {
      const double v = read_component(p + size_t(c) * csize, a.componentType, a.normalized);
      if (!std::isfinite(v)) fail("holds a value that is not finite");
      out[i * size_t(components) + size_t(c)] = v;
    }
  }
  return out;
}

Eigen::Matrix4d local_matrix(const tinygltf::Node& n) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (n.matrix.size() == 16) {
    for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = n.matrix[size_t(i)];  // column-major
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3)
    t.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    t.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])
                 .normalized());
  if (n.scale.size() == 3) t.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
  return t.matrix();
}

struct GltfReader {
  const tinygltf::Model& model;
  PolygonSoup soup;
  bool any_normals = false, any_texcoords = false, any_colors = false;
  std::vector<uint8_t> has_normal, has_texcoord, has_color;  // per soup vertex
  std::vector<uint8_t> visiting;
  size_t skipped_line_primitives = 0;

  void add_primitive(const tinygltf::Primitive& prim, const Eigen::Matrix4d& world,
                     size_t mesh_index) {
    const std::string where = "mesh " + std::to_string(mesh_index);
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN && mode != TINYGLTF_MODE_POINTS) {
      ++skipped_line_primitives;  // lines carry no surface
      return;
    }
    auto attr = [&](const char* name) {
      auto it = prim.attributes.find(name);
      if (it == prim.attributes.end()) return -1;
      if (it->second < 0 || size_t(it->second) >= model.accessors.size())
        throw IoError("glTF: the " + std::string(name) + " of " + where + " names accessor " +
                      std::to_string(it->second) + ", which does not exist");
      return it->second;
    };
    const int pos_index = attr("POSITION");
    if (pos_index < 0) throw IoError("glTF: a primitive of " + where + " has no POSITION");
    const std::vector<double> pos = read_accessor(model, pos_index, 3, "POSITION of " + where);
    const size_t n = pos.size() / 3;
    const uint32_t base = uint32_t(soup.positions.size());
    const Eigen::Matrix3d linear = world.topLeftCorner<3, 3>();
    const Eigen::Matrix3d normal_matrix = linear.inverse().transpose();
    const bool mirrored = linear.determinant() < 0;
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector4d p(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], 1.0);
      soup.positions.push_back((world * p).head<3>());
      if (!soup.positions.back().allFinite())
        throw IoError("glTF: the node transforms of " + where + " take its vertex " +
                      std::to_string(i) + " beyond double precision");
    }
    has_normal.resize(soup.positions.size(), 0);
    has_texcoord.resize(soup.positions.size(), 0);
    has_color.resize(soup.positions.size(), 0);
    soup.normals.resize(soup.positions.size(), Eigen::Vector3d::Zero());
    soup.texcoords.resize(soup.positions.size(), Eigen::Vector2d::Zero());
    soup.colors.resize(soup.positions.size(), Eigen::Vector3f(1, 1, 1));
    if (int i = attr("NORMAL"); i >= 0) {
      const std::vector<double> v = read_accessor(model, i, 3, "NORMAL of " + where);
      if (v.size() != pos.size())
        throw IoError("glTF: NORMAL and POSITION counts differ in " + where);
      for (size_t k = 0; k < n; ++k) {
        soup.normals[base + k] =
            unit_normal(normal_matrix * Eigen::Vector3d(v[3 * k], v[3 * k + 1], v[3 * k + 2]));
        has_normal[base + k] = 1;
      }
      any_normals = true;
    }
    if (int i = attr("TEXCOORD_0"); i >= 0) {
      const std::vector<double> v = read_accessor(model, i, 2, "TEXCOORD_0 of " + where);
      if (v.size() / 2 != n)
        throw IoError("glTF: TEXCOORD_0 and POSITION counts differ in " + where);
      // glTF's v axis points down the image; OBJ's and PLY's point up.
      for (size_t k = 0; k < n; ++k) {
        soup.texcoords[base + k] = Eigen::Vector2d(v[2 * k], 1.0 - v[2 * k + 1]);
        has_texcoord[base + k] = 1;
      }
      any_texcoords = true;
    }
    if (int i = attr("COLOR_0"); i >= 0) {
      const int comps = tinygltf::GetNumComponentsInType(uint32_t(model.accessors[size_t(i)].type));
      if (comps != 3 && comps != 4) throw IoError("glTF: COLOR_0 must be VEC3 or VEC4 in " + where);
      const std::vector<double> v = read_accessor(model, i, comps, "COLOR_0 of " + where);
      if (v.size() / size_t(comps) != n)
        throw IoError("glTF: COLOR_0 and POSITION counts differ in " + where);
      for (size_t k = 0; k < n; ++k) {
        soup.colors[base + k] = unit_rgb(v[comps * k], v[comps * k + 1], v[comps * k + 2]);
        has_color[base + k] = 1;
      }
      any_colors = true;
    }
    if (mode == TINYGLTF_MODE_POINTS) return;

    std::vector<uint32_t> idx;
    if (prim.indices >= 0) {
      const std::vector<double> v = read_accessor(model, prim.indices, 1, "indices of " + where);
      idx.reserve(v.size());
      for (double d : v) {
        if (d < 0 || d >= double(n))
          throw IoError("glTF: " + where + " has the index " + number_string(d) +
                        " but its primitive has " + std::to_string(n) + " vertices");
        idx.push_back(uint32_t(d));
      }
    } else {
      idx.resize(n);
      for (size_t k = 0; k < n; ++k) idx[k] = uint32_t(k);
    }
    auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
      if (mirrored) std::swap(b, c);
      soup.add_face({base + a, base + b, base + c});
    };
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      for (size_t k = 0; k + 2 < idx.size(); k += 3) add(idx[k], idx[k + 1], idx[k + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      std::vector<int64_t> strip(idx.begin(), idx.end());
      for (int64_t& v : strip) v += base;
      const size_t first = soup.num_faces();
      append_triangle_strip(soup, strip.data(), strip.size(), false);
      if (mirrored)
        for (size_t f = first; f < soup.num_faces(); ++f)
          std::reverse(soup.face_vertices.begin() + soup.face_offsets[f],
                       soup.face_vertices.begin() + soup.face_offsets[f + 1]);
    } else {
      for (size_t k = 1; k + 1 < idx.size(); ++k) add(idx[0], idx[k], idx[k + 1]);
    }
  }

  void visit(int node_index, const Eigen::Matrix4d& parent, int depth) {
    if (node_index < 0 || size_t(node_index) >= model.nodes.size())
      throw IoError("glTF: node " + std::to_string(node_index) + " does not exist");
    if (depth > 256 || visiting[size_t(node_index)])
      throw IoError("glTF: the node hierarchy is cyclic or deeper than 256 levels (at node " +
                    std::to_string(node_index) + ")");
    visiting[size_t(node_index)] = 1;
    const tinygltf::Node& node = model.nodes[size_t(node_index)];
    const Eigen::Matrix4d world = parent * local_matrix(node);
    if (node.mesh >= 0) {
      if (size_t(node.mesh) >= model.meshes.size())
        throw IoError("glTF: node " + std::to_string(node_index) + " refers to a missing mesh");
      for (const auto& prim : model.meshes[size_t(node.mesh)].primitives)
        add_primitive(prim, world, size_t(node.mesh));
    }
    for (int child : node.children) visit(child, world, depth + 1);
    visiting[size_t(node_index)] = 0;
  }
};

}  // namespace

PolygonSoup read_gltf(ByteView bytes, bool binary, const std::string& base_dir) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(ignore_image, nullptr);
  FileAccess access{!base_dir.empty()};
  loader.SetFsCallbacks({file_exists, expand_path, read_whole_file, refuse_write, &access});
  std::string err, warn;
  if (bytes.size > UINT32_MAX) throw IoError("glTF: files over 4 GB are not supported");
  bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data,
                                                 unsigned(bytes.size), base_dir)
                   : loader.LoadASCIIFromString(&model, &err, &warn,
                                                reinterpret_cast<const char*>(bytes.data),
                                                unsigned(bytes.size), base_dir);
  if (!ok) {
    std::string msg = err.empty() ? warn : err;
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    throw IoError(std::string(binary ? "GLB" : "glTF") + ": " +
                  (msg.empty() ? "cannot parse the file" : msg));
  }
  GltfReader reader{
      model, {}, false, false, false, {}, {}, {}, std::vector<uint8_t>(model.nodes.size(), 0)};
  const int scene = model.defaultScene >= 0 ? model.defaultScene : (model.scenes.empty() ? -1 : 0);
  if (scene >= 0 && size_t(scene) < model.scenes.size()) {
    for (int node : model.scenes[size_t(scene)].nodes)
      reader.visit(node, Eigen::Matrix4d::Identity(), 0);
  } else {
    for (size_t m = 0; m < model.meshes.size(); ++m)
      for (const auto& prim : model.meshes[m].primitives)
        reader.add_primitive(prim, Eigen::Matrix4d::Identity(), m);
  }
  PolygonSoup& soup = reader.soup;
  if (soup.positions.empty()) throw IoError("glTF: the file holds no triangle or point geometry");
  if (reader.skipped_line_primitives > 0)
    soup.warnings.push_back("glTF: " + count_with_separators(reader.skipped_line_primitives) +
                            " line primitives are not read (they carry no surface)");
  if (!model.textures.empty())
    soup.warnings.push_back("glTF: the " + count_with_separators(model.textures.size()) +
                            " textures are not loaded (texture coordinates are)");
  if (!reader.any_normals) soup.normals.clear();
  if (!reader.any_texcoords) soup.texcoords.clear();
  if (!reader.any_colors) soup.colors.clear();
  // glTF duplicates vertices along normal and texture seams; weld identical positions so the
  // surface is connected (texture seams survive as per-corner coordinates).
  return weld_vertices(soup).soup;
}

std::vector<uint8_t> write_gltf(const PolygonSoup& soup, bool binary) {
  // Split vertices where corners carry different texture coordinates.
  const bool corner_tex = !soup.corner_texcoords.empty();
  std::vector<uint32_t> origin;          // output vertex -> soup vertex
  std::vector<Eigen::Vector2d> out_tex;  // per output vertex
  std::vector<uint32_t> corner_out(soup.face_vertices.size());
  if (corner_tex) {
    std::map<std::tuple<uint32_t, double, double>, uint32_t> index;
    for (size_t c = 0; c < soup.face_vertices.size(); ++c) {
      const auto& t = soup.corner_texcoords[c];
      auto [it, inserted] = index.emplace(std::make_tuple(soup.face_vertices[c], t.x(), t.y()),
                                          uint32_t(origin.size()));
      if (inserted) {
        origin.push_back(soup.face_vertices[c]);
        out_tex.push_back(t);
      }
      corner_out[c] = it->second;
    }
    // Vertices used by no face (points) are kept too.
    std::vector<uint8_t> used(soup.positions.size(), 0);
    for (uint32_t v : soup.face_vertices) used[v] = 1;
    for (uint32_t v = 0; v < soup.positions.size(); ++v)
      if (!used[v]) {
        origin.push_back(v);
        out_tex.push_back(Eigen::Vector2d::Zero());
      }
  } else {
    origin.resize(soup.positions.size());
    for (uint32_t v = 0; v < origin.size(); ++v) origin[v] = v;
    corner_out = soup.face_vertices;
    if (!soup.texcoords.empty()) out_tex = soup.texcoords;
  }

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "Polylab";
  model.buffers.emplace_back();
  std::vector<unsigned char>& data = model.buffers[0].data;
  auto add_view = [&](const void* bytes, size_t size, int target) {
    while (data.size() % 4) data.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = size;
    view.target = target;
    const unsigned char* p = static_cast<const unsigned char*>(bytes);
    data.insert(data.end(), p, p + size);
    model.bufferViews.push_back(view);
    return int(model.bufferViews.size() - 1);
  };
  auto add_float_accessor = [&](const std::vector<float>& values, int type, int comps) {
    tinygltf::Accessor a;
    a.bufferView =
        add_view(values.data(), values.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = values.size() / size_t(comps);
    a.type = type;
    model.accessors.push_back(a);
    return int(model.accessors.size() - 1);
  };

  tinygltf::Primitive prim;
  const size_t nv = origin.size();
  std::vector<float> buf;
  buf.reserve(nv * 3);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (uint32_t o : origin) {
    const auto& p = soup.positions[o];
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    for (int k = 0; k < 3; ++k) buf.push_back(float(p[k]));
  }
  prim.attributes["POSITION"] = add_float_accessor(buf, TINYGLTF_TYPE_VEC3, 3);
  if (nv > 0) {
    auto& a = model.accessors.back();
    for (int k = 0; k < 3; ++k) {
      a.minValues.push_back(double(float(lo[k])));
      a.maxValues.push_back(double(float(hi[k])));
    }
  }
  if (!soup.normals.empty()) {
    buf.clear();
    for (uint32_t o : origin)
      for (int k = 0; k < 3; ++k) buf.push_back(float(soup.normals[o][k]));
    prim.attributes["NORMAL"] = add_float_accessor(buf, TINYGLTF_TYPE_VEC3, 3);
  }
  if (!out_tex.empty()) {
    buf.clear();
    for (const auto& t : out_tex) {
      buf.push_back(float(t.x()));
      buf.push_back(float(1.0 - t.y()));
    }
    prim.attributes["TEXCOORD_0"] = add_float_accessor(buf, TINYGLTF_TYPE_VEC2, 2);
  }
  if (!soup.colors.empty()) {
    buf.clear();
    for (uint32_t o : origin)
      for (int k = 0; k < 3; ++k) buf.push_back(soup.colors[o][k]);
    prim.attributes["COLOR_0"] = add_float_accessor(buf, TINYGLTF_TYPE_VEC3, 3);
  }
  for (const auto& s : soup.vertex_scalars) {
    buf.clear();
    for (uint32_t o : origin) buf.push_back(float(s.values[o]));
    std::string name = "_";
    for (char ch : s.name) name += char(std::toupper(static_cast<unsigned char>(ch)));
    prim.attributes[name] = add_float_accessor(buf, TINYGLTF_TYPE_SCALAR, 1);
  }
  if (soup.num_faces() > 0) {
    std::vector<uint32_t> idx;
    idx.reserve(soup.face_vertices.size());
    for (size_t f = 0; f < soup.num_faces(); ++f) {
      const uint32_t b = soup.face_offsets[f], e = soup.face_offsets[f + 1];
      for (uint32_t c = b + 1; c + 1 < e; ++c) {
        idx.push_back(corner_out[b]);
        idx.push_back(corner_out[c]);
        idx.push_back(corner_out[c + 1]);
      }
    }
    tinygltf::Accessor a;
    a.bufferView = add_view(idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.count = idx.size();
    a.type = TINYGLTF_TYPE_SCALAR;
    model.accessors.push_back(a);
    prim.indices = int(model.accessors.size() - 1);
    prim.mode = TINYGLTF_MODE_TRIANGLES;
  } else {
    prim.mode = TINYGLTF_MODE_POINTS;
  }
  tinygltf::Mesh mesh;
  mesh.name = "polylab";
  mesh.primitives.push_back(prim);
  model.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  tinygltf::TinyGLTF writer;
  std::ostringstream stream;
  if (!writer.WriteGltfSceneToStream(&model, stream, false, binary))
    throw IoError("glTF: writing failed");
  const std::string s = stream.str();
  return std::vector<uint8_t>(s.begin(), s.end());
}

}  // namespace polylab
