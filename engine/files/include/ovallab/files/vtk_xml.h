// VTK XML files written by the project: an unstructured grid (.vtu) with its arrays as
// appended binary data (raw, or zlib blocks as vtkZLibDataCompressor writes them), UInt64
// headers, little-endian; and a ParaView collection (.pvd) over a run's snapshots. ParaView,
// VTK's Python and meshio read them; tests/python/test_vtk_files.py reads them back with meshio.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ovallab {

// one named array of a piece: its VTK type, components per tuple and little-endian bytes
struct VtkArray {
  std::string name;
  std::string type;  // "Float64", "Float32", "Int32", "Int64", "UInt8"
  int components = 1;
  std::string bytes;
};

// VTK cell types used here
enum class VtkCell : std::uint8_t { Vertex = 1, Line = 3, Polygon = 7 };

class VtuPiece {
 public:
  // points as (x, y) pairs; z is written as 0
  void set_points(const std::vector<double>& xy);
  // cells by their point lists: offsets[c] is one past the last point of cell c
  void set_cells(const std::vector<std::int32_t>& connectivity, const std::vector<std::int32_t>& offsets,
                 VtkCell type);
  void add_point_array(VtkArray a) { point_data_.push_back(std::move(a)); }
  void add_cell_array(VtkArray a) { cell_data_.push_back(std::move(a)); }
  void add_field_array(VtkArray a) { field_data_.push_back(std::move(a)); }
  std::size_t points() const { return n_points_; }
  std::size_t cells() const { return n_cells_; }
  // the whole .vtu file
  std::string text(bool zlib) const;

 private:
  std::size_t n_points_ = 0, n_cells_ = 0;
  VtkArray points_, connectivity_, offsets_, types_;
  std::vector<VtkArray> point_data_, cell_data_, field_data_;
};

// arrays from values (the two- and three-component forms take tuples laid out flat)
VtkArray vtk_float64(std::string name, const std::vector<double>& v, int components = 1);
VtkArray vtk_float32(std::string name, const std::vector<double>& v, int components = 1);
VtkArray vtk_int32(std::string name, const std::vector<std::int32_t>& v, int components = 1);
VtkArray vtk_int64(std::string name, const std::vector<std::int64_t>& v);
VtkArray vtk_uint8(std::string name, const std::vector<std::uint8_t>& v);

// one time step of a collection: its time and the files of its parts (relative to the .pvd)
struct PvdEntry {
  double time_s = 0;
  std::vector<std::string> files;  // part 0, 1, ...
};
std::string pvd_text(const std::vector<PvdEntry>& entries);

}  // namespace ovallab
