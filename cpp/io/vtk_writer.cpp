#include "io/vtk_writer.hpp"

#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/number_format.hpp"

namespace afloc::io {

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

constexpr const char* kHeader = "<?xml version=\"1.0\"?>\n";
// Values per text line inside a DataArray: keeps lines short for editors, no meaning to VTK.
constexpr std::size_t kPerLine = 6;

void append_real(std::string& out, Real v) {
  char buffer[kMaxRealChars];
  out.append(buffer, format_real_to(buffer, v));
}

template <class Get>
void append_values(std::string& out, std::size_t count, Get get) {
  for (std::size_t i = 0; i < count; ++i) {
    out += (i % kPerLine == 0) ? "\n          " : " ";
    get(out, i);
  }
  out += "\n        ";
}

void open_array(std::string& out, const char* type, const std::string& name, int components) {
  out += "        <DataArray type=\"";
  out += type;
  out += "\"";
  if (!name.empty()) out += " Name=\"" + xml_escape(name) + "\"";
  out += " NumberOfComponents=\"" + std::to_string(components) + "\" format=\"ascii\">";
}

void check_array(const std::string& path, const std::string& name, int components, const void* data,
                 std::size_t tuples) {
  if (name.empty()) throw std::invalid_argument(path + ": a data array without a name");
  if (components < 1) throw std::invalid_argument(path + ": array '" + name + "' with components < 1");
  if (tuples > 0 && data == nullptr) throw std::invalid_argument(path + ": array '" + name + "' has no data");
}

void append_real_array(std::string& out, const PointArray& a, std::size_t tuples) {
  open_array(out, "Float64", a.name, a.components);
  append_values(out, tuples * static_cast<std::size_t>(a.components),
                [&](std::string& o, std::size_t i) { append_real(o, a.data[i]); });
  out += "</DataArray>\n";
}

}  // namespace

void write_vtp_points(const std::string& path, std::size_t n, const Real* x, const Real* y, Real z,
                      const std::vector<PointArray>& arrays,
                      const std::vector<std::pair<std::string, const int*>>& int_arrays) {
  if (n > 0 && (x == nullptr || y == nullptr)) throw std::invalid_argument(path + ": no coordinates");
  for (const PointArray& a : arrays) check_array(path, a.name, a.components, a.data, n);
  for (const auto& [name, data] : int_arrays) check_array(path, name, 1, data, n);

  const std::string count = std::to_string(n);
  std::string out = kHeader;
  out += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <PolyData>\n"
         "    <Piece NumberOfPoints=\"" + count + "\" NumberOfVerts=\"" + count +
         "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
         "      <PointData>\n";
  for (const PointArray& a : arrays) append_real_array(out, a, n);
  for (const auto& [name, data] : int_arrays) {
    open_array(out, "Int32", name, 1);
    append_values(out, n, [&, d = data](std::string& o, std::size_t i) { o += std::to_string(d[i]); });
    out += "</DataArray>\n";
  }
  out += "      </PointData>\n      <Points>\n";
  open_array(out, "Float64", "", 3);
  append_values(out, 3 * n, [&](std::string& o, std::size_t k) {
    const std::size_t i = k / 3;
    append_real(o, k % 3 == 0 ? x[i] : (k % 3 == 1 ? y[i] : z));
  });
  out += "</DataArray>\n      </Points>\n      <Verts>\n";
  // One vertex cell per point: connectivity 0..n-1, offsets 1..n.
  open_array(out, "Int64", "connectivity", 1);
  append_values(out, n, [](std::string& o, std::size_t i) { o += std::to_string(i); });
  out += "</DataArray>\n";
  open_array(out, "Int64", "offsets", 1);
  append_values(out, n, [](std::string& o, std::size_t i) { o += std::to_string(i + 1); });
  out += "</DataArray>\n      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  write_file_atomic(path, out);
}

void write_vtr_cells(const std::string& path, const std::vector<Real>& x_nodes, const std::vector<Real>& y_nodes,
                     const std::vector<PointArray>& cell_arrays) {
  if (x_nodes.size() < 2 || y_nodes.size() < 2)
    throw std::invalid_argument(path + ": a rectilinear grid needs at least 2 nodes per axis");
  for (const auto* nodes : {&x_nodes, &y_nodes})
    for (std::size_t i = 1; i < nodes->size(); ++i)
      if (!((*nodes)[i] > (*nodes)[i - 1]))
        throw std::invalid_argument(path + ": grid node coordinates must increase");
  const std::size_t nx = x_nodes.size() - 1, ny = y_nodes.size() - 1, cells = nx * ny;
  for (const PointArray& a : cell_arrays) check_array(path, a.name, a.components, a.data, cells);

  // z extent 0..0: a single layer of nx * ny quadrilateral cells, numbered i + nx * j by VTK.
  const std::string extent = "0 " + std::to_string(nx) + " 0 " + std::to_string(ny) + " 0 0";
  std::string out = kHeader;
  out += "<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <RectilinearGrid WholeExtent=\"" + extent + "\">\n"
         "    <Piece Extent=\"" + extent + "\">\n"
         "      <CellData>\n";
  for (const PointArray& a : cell_arrays) append_real_array(out, a, cells);
  out += "      </CellData>\n      <Coordinates>\n";
  const std::vector<Real> z_nodes{0.0};
  const std::pair<const char*, const std::vector<Real>*> axes[] = {{"x", &x_nodes}, {"y", &y_nodes}, {"z", &z_nodes}};
  for (const auto& [name, nodes] : axes)
    append_real_array(out, PointArray{name, 1, nodes->data()}, nodes->size());
  out += "      </Coordinates>\n    </Piece>\n  </RectilinearGrid>\n</VTKFile>\n";
  write_file_atomic(path, out);
}

PvdCollection::PvdCollection(const std::string& path) : path_(path) { write(); }

void PvdCollection::add(Real time_s, const std::string& relative_file) {
  entries_.emplace_back(time_s, relative_file);
  write();
}

void PvdCollection::write() const {
  std::string out = kHeader;
  out += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const auto& [time, file] : entries_) {
    out += "    <DataSet timestep=\"";
    append_real(out, time);
    out += "\" group=\"\" part=\"0\" file=\"" + xml_escape(file) + "\"/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  write_file_atomic(path_, out);
}

}  // namespace afloc::io
