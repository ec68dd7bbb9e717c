#include "core/io/io.h"

#include <algorithm>
#include <cstring>
#include <fstream>

#include "core/error.h"
#include "core/io/formats.h"
#include "core/io/number_format.h"
#include "core/mesh/triangulate.h"

namespace polylab {

namespace {

std::string lower_extension(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

bool starts_with(ByteView b, const char* text) {
  const size_t n = std::strlen(text);
  return b.size >= n && std::memcmp(b.data, text, n) == 0;
}

}  // namespace

const char* format_extension(FileFormat format) {
  switch (format) {
    case FileFormat::Obj:
      return "obj";
    case FileFormat::Off:
      return "off";
    case FileFormat::Ply:
      return "ply";
    case FileFormat::Stl:
      return "stl";
    case FileFormat::Gltf:
      return "gltf";
    case FileFormat::Glb:
      return "glb";
    case FileFormat::Xyz:
      return "xyz";
  }
  return "";
}

const std::vector<FileFormat>& all_formats() {
  static const std::vector<FileFormat> formats = {
      FileFormat::Obj,  FileFormat::Off, FileFormat::Ply, FileFormat::Stl,
      FileFormat::Gltf, FileFormat::Glb, FileFormat::Xyz};
  return formats;
}

FileFormat format_from_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  for (FileFormat f : all_formats())
    if (ext == format_extension(f)) return f;
  if (ext == "pts" || ext == "txt" || ext == "asc") return FileFormat::Xyz;
  std::string known;
  for (FileFormat f : all_formats())
    known += std::string(known.empty() ? "." : ", .") + format_extension(f);
  throw IoError("unknown file type" + (ext.empty() ? std::string() : " '." + ext + "'") + " for '" +
                path + "'; supported: " + known);
}

FileFormat detect_format(ByteView bytes, const std::string& name_hint) {
  if (starts_with(bytes, "ply\n") || starts_with(bytes, "ply\r")) return FileFormat::Ply;
  if (starts_with(bytes, "glTF")) return FileFormat::Glb;
  if (bytes.size >= 84) {
    uint32_t count;
    std::memcpy(&count, bytes.data + 80, 4);
    if (84 + uint64_t(count) * 50 == bytes.size) return FileFormat::Stl;
  }
  size_t i = 0;
  while (i < bytes.size && std::isspace(bytes.data[i])) ++i;
  const ByteView rest(bytes.data + i, bytes.size - i);
  if (starts_with(rest, "{")) return FileFormat::Gltf;
  if (starts_with(rest, "solid")) return FileFormat::Stl;
  for (const char* off : {"OFF", "COFF", "NOFF", "CNOFF", "STOFF", "STCOFF", "STNOFF", "STCNOFF"}) {
    const size_t n = std::strlen(off);
    if (starts_with(rest, off) && (rest.size == n || std::isspace(rest.data[n])))
      return FileFormat::Off;
  }
  return format_from_path(name_hint);
}

PolygonSoup read_soup(ByteView bytes, FileFormat format, const ReadOptions& options) {
  if (bytes.size == 0) throw IoError("the file is empty");
  switch (format) {
    case FileFormat::Obj:
      return read_obj(bytes);
    case FileFormat::Off:
      return read_off(bytes);
    case FileFormat::Ply:
      return read_ply(bytes);
    case FileFormat::Stl:
      return read_stl(bytes);
    case FileFormat::Gltf:
      return read_gltf(bytes, false, options.base_dir);
    case FileFormat::Glb:
      return read_gltf(bytes, true, options.base_dir);
    case FileFormat::Xyz:
      return read_xyz(bytes);
  }
  throw IoError("unknown format");
}

namespace {

// STL and glTF hold single precision only: a value beyond its range would be written as
// infinity, so the write is refused with the element at fault instead.
void require_float_range(const PolygonSoup& soup, const char* format) {
  auto check = [&](const double* values, size_t count, size_t per_element, const char* what) {
    const size_t i = first_beyond_float(values, count * per_element);
    if (i < count * per_element)
      throw IoError(std::string(format) + " stores single precision, and " + what + " " +
                    std::to_string(i / per_element) + " holds " + number_string(values[i]) +
                    ", beyond its range: save as PLY or OBJ instead");
  };
  check(reinterpret_cast<const double*>(soup.positions.data()), soup.positions.size(), 3, "vertex");
  check(reinterpret_cast<const double*>(soup.normals.data()), soup.normals.size(), 3,
        "the normal of vertex");
  check(reinterpret_cast<const double*>(soup.texcoords.data()), soup.texcoords.size(), 2,
        "the texture coordinate of vertex");
  for (const ScalarField& s : soup.vertex_scalars)
    check(s.values.data(), s.values.size(), 1, ("the '" + s.name + "' value of vertex").c_str());
}

}  // namespace

std::vector<uint8_t> write_soup(const PolygonSoup& soup, FileFormat format,
                                const WriteOptions& options) {
  if (format == FileFormat::Stl || format == FileFormat::Gltf || format == FileFormat::Glb)
    require_float_range(soup, format == FileFormat::Stl ? "STL" : "glTF");
  switch (format) {
    case FileFormat::Obj:
      return write_obj(soup);
    case FileFormat::Off:
      return write_off(soup);
    case FileFormat::Ply:
      return write_ply(soup, options.binary);
    case FileFormat::Stl:
      return write_stl(soup, options.binary);
    case FileFormat::Gltf:
      return write_gltf(soup, false);
    case FileFormat::Glb:
      return write_gltf(soup, true);
    case FileFormat::Xyz:
      return write_xyz(soup);
  }
  throw IoError("unknown format");
}

BuildResult read_mesh(ByteView bytes, const std::string& name_hint, const ReadOptions& options) {
  const FileFormat format = detect_format(bytes, name_hint);
  PolygonSoup soup = read_soup(bytes, format, options);
  try {
    return build_mesh(soup);
  } catch (const InputError& e) {
    throw IoError(std::string(format_extension(format)) + " file: " + e.what());
  }
}

std::vector<uint8_t> write_mesh(const HalfedgeMesh& mesh, FileFormat format,
                                const WriteOptions& options) {
  const bool triangles_only =
      format == FileFormat::Stl || format == FileFormat::Gltf || format == FileFormat::Glb;
  if (format == FileFormat::Stl && mesh.n_faces() == 0)
    throw IoError(
        "STL holds triangles only; this model has no faces (export points as PLY or XYZ)");
  if (triangles_only && !mesh.is_triangle_mesh()) {
    HalfedgeMesh copy = mesh;
    Progress progress;
    triangulate(copy, progress);
    return write_soup(to_soup(copy), format, options);
  }
  return write_soup(to_soup(mesh), format, options);
}

std::vector<uint8_t> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw IoError("cannot open '" + path + "'");
  const std::streamsize size = in.tellg();
  if (size < 0) throw IoError("cannot read '" + path + "'");
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size))
    throw IoError("cannot read '" + path + "'");
  return bytes;
}

void write_file_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw IoError("cannot write '" + path + "'");
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out) throw IoError("cannot write '" + path + "'");
}

}  // namespace polylab
