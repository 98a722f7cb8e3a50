// The VTK XML unstructured grid with appended data (VTK's file-formats manual, "XML File
// Formats"): the XML header names each array and its byte offset into one block of binary data
// after "<AppendedData encoding="raw">_". Each array there is a UInt64 byte count and the bytes
// (raw), or a UInt64 block table [blocks, block size, last block size, compressed sizes...] and
// the zlib streams of the blocks (compressor="vtkZLibDataCompressor").
#include "ovallab/files/vtk_xml.h"

#include <zlib.h>

#include <bit>
#include <cstring>
#include <sstream>

#include "ovallab/engine/error.h"

namespace ovallab {
namespace {

static_assert(std::endian::native == std::endian::little, "the VTK files are written little-endian from memory");

template <class T> std::string bytes_of(const T* v, std::size_t n) {
  return std::string(reinterpret_cast<const char*>(v), n * sizeof(T));
}

template <class T> void put(std::string& out, T v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }

// what the appended section holds for one array
constexpr std::size_t kBlock = std::size_t{1} << 20;
std::string appended(const std::string& data, bool zlib) {
  std::string out;
  if (!zlib) {
    out.reserve(8 + data.size());
    put<std::uint64_t>(out, data.size());
    out += data;
    return out;
  }
  const std::size_t blocks = (data.size() + kBlock - 1) / kBlock;
  std::vector<std::string> z(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t n = std::min(kBlock, data.size() - b * kBlock);
    uLongf size = compressBound(static_cast<uLong>(n));
    z[b].resize(size);
    // level 1: doubles' mantissas barely compress, so a higher level buys little for its time
    if (compress2(reinterpret_cast<Bytef*>(z[b].data()), &size, reinterpret_cast<const Bytef*>(data.data() + b * kBlock),
                  static_cast<uLong>(n), 1) != Z_OK)
      throw Error("VTK file: zlib could not compress an array");
    z[b].resize(size);
  }
  put<std::uint64_t>(out, blocks);
  put<std::uint64_t>(out, kBlock);
  put<std::uint64_t>(out, blocks == 0 || data.size() % kBlock == 0 ? (blocks ? kBlock : 0) : data.size() % kBlock);
  for (const auto& s : z) put<std::uint64_t>(out, s.size());
  for (const auto& s : z) out += s;
  return out;
}

std::string xml_name(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"') o += "&quot;";
    else if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else o += c;
  }
  return o;
}

}  // namespace

VtkArray vtk_float64(std::string name, const std::vector<double>& v, int components) {
  return {std::move(name), "Float64", components, bytes_of(v.data(), v.size())};
}
VtkArray vtk_float32(std::string name, const std::vector<double>& v, int components) {
  std::vector<float> f(v.begin(), v.end());
  return {std::move(name), "Float32", components, bytes_of(f.data(), f.size())};
}
VtkArray vtk_int32(std::string name, const std::vector<std::int32_t>& v, int components) {
  return {std::move(name), "Int32", components, bytes_of(v.data(), v.size())};
}
VtkArray vtk_int64(std::string name, const std::vector<std::int64_t>& v) {
  return {std::move(name), "Int64", 1, bytes_of(v.data(), v.size())};
}
VtkArray vtk_uint8(std::string name, const std::vector<std::uint8_t>& v) {
  return {std::move(name), "UInt8", 1, bytes_of(v.data(), v.size())};
}

void VtuPiece::set_points(const std::vector<double>& xy) {
  n_points_ = xy.size() / 2;
  std::vector<double> xyz(3 * n_points_, 0.0);
  for (std::size_t p = 0; p < n_points_; ++p) {
    xyz[3 * p] = xy[2 * p];
    xyz[3 * p + 1] = xy[2 * p + 1];
  }
  points_ = vtk_float64("Points", xyz, 3);
}

void VtuPiece::set_cells(const std::vector<std::int32_t>& connectivity, const std::vector<std::int32_t>& offsets,
                         VtkCell type) {
  n_cells_ = offsets.size();
  connectivity_ = vtk_int32("connectivity", connectivity);
  offsets_ = vtk_int32("offsets", offsets);
  types_ = vtk_uint8("types", std::vector<std::uint8_t>(n_cells_, static_cast<std::uint8_t>(type)));
}

std::string VtuPiece::text(bool zlib) const {
  // the arrays in the order the header names them
  std::vector<const VtkArray*> order;
  for (const auto& a : field_data_) order.push_back(&a);
  for (const auto& a : point_data_) order.push_back(&a);
  for (const auto& a : cell_data_) order.push_back(&a);
  for (const VtkArray* a : {&points_, &connectivity_, &offsets_, &types_}) order.push_back(a);
  // Their data goes in the reverse order. meshio (7.0) reads raw appended data by looking up the
  // array at each offset in turn and renumbering it; in this order a renumbered array comes
  // after every array still to be looked up, so a new number equal to an old one is harmless.
  std::vector<std::string> blocks(order.size());
  std::vector<std::size_t> offset(order.size());
  std::size_t at = 0;
  for (std::size_t k = order.size(); k-- > 0;) {
    blocks[k] = appended(order[k]->bytes, zlib);
    offset[k] = at;
    at += blocks[k].size();
  }
  std::size_t next = 0;
  std::ostringstream x;
  const auto array = [&](const char* indent, bool field) {
    const VtkArray& a = *order[next];
    x << indent << "<DataArray type=\"" << a.type << "\"";
    if (&a != &points_) x << " Name=\"" << xml_name(a.name) << "\"";
    if (field) {  // a field array says its tuple count
      const std::size_t size = a.type == "Float64" || a.type == "Int64" ? 8 : a.type == "UInt8" ? 1 : 4;
      x << " NumberOfTuples=\"" << a.bytes.size() / size / static_cast<std::size_t>(a.components) << "\"";
    }
    if (a.components != 1) x << " NumberOfComponents=\"" << a.components << "\"";
    x << " format=\"appended\" offset=\"" << offset[next++] << "\"/>\n";
  };
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\""
       " header_type=\"UInt64\"";
  if (zlib) x << " compressor=\"vtkZLibDataCompressor\"";
  x << ">\n  <UnstructuredGrid>\n";
  if (!field_data_.empty()) {
    x << "    <FieldData>\n";
    for (std::size_t k = 0; k < field_data_.size(); ++k) array("      ", true);
    x << "    </FieldData>\n";
  }
  x << "    <Piece NumberOfPoints=\"" << n_points_ << "\" NumberOfCells=\"" << n_cells_ << "\">\n";
  x << "      <PointData>\n";
  for (std::size_t k = 0; k < point_data_.size(); ++k) array("        ", false);
  x << "      </PointData>\n      <CellData>\n";
  for (std::size_t k = 0; k < cell_data_.size(); ++k) array("        ", false);
  x << "      </CellData>\n      <Points>\n";
  array("        ", false);
  x << "      </Points>\n      <Cells>\n";
  for (int k = 0; k < 3; ++k) array("        ", false);
  x << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  std::string out = x.str();
  out.reserve(out.size() + at + 32);
  for (std::size_t k = order.size(); k-- > 0;) out += blocks[k];
  out += "\n  </AppendedData>\n</VTKFile>\n";
  return out;
}

std::string pvd_text(const std::vector<PvdEntry>& entries) {
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
       "  <Collection>\n";
  for (const auto& e : entries)
    for (std::size_t part = 0; part < e.files.size(); ++part)
      x << "    <DataSet timestep=\"" << e.time_s << "\" part=\"" << part << "\" file=\"" << xml_name(e.files[part])
        << "\"/>\n";
  x << "  </Collection>\n</VTKFile>\n";
  return x.str();
}

}  // namespace ovallab
