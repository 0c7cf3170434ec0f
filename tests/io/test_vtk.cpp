// VTK files: well-formed XML (checked by a small strict parser below), the counts VTK reads,
// and every number written reads back exactly.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>

#include "io/vtk_writer.hpp"
#include "temp_dir.hpp"

namespace afloc::io {
namespace {

// Minimal XML element tree: enough to prove the files are well-formed (every tag closed in
// order, attributes quoted, one root) and to read DataArray contents.
struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<std::unique_ptr<Element>> children;

  std::vector<const Element*> all(const std::string& tag) const {
    std::vector<const Element*> out;
    if (name == tag) out.push_back(this);
    for (const auto& c : children)
      for (const Element* e : c->all(tag)) out.push_back(e);
    return out;
  }
  const Element& only(const std::string& tag) const {
    const auto v = all(tag);
    if (v.size() != 1) throw std::runtime_error("expected one <" + tag + ">, found " + std::to_string(v.size()));
    return *v[0];
  }
  const Element* array(const std::string& array_name) const {
    for (const Element* e : all("DataArray"))
      if (e->attributes.count("Name") && e->attributes.at("Name") == array_name) return e;
    return nullptr;
  }
};

class XmlParser {
 public:
  explicit XmlParser(std::string text) : s_(std::move(text)) {}
  std::unique_ptr<Element> parse() {
    if (s_.compare(0, 5, "<?xml") == 0) pos_ = s_.find("?>") + 2;
    skip_space();
    auto root = element();
    skip_space();
    if (pos_ != s_.size()) throw std::runtime_error("content after the root element");
    return root;
  }

 private:
  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  void expect(char c) {
    if (pos_ >= s_.size() || s_[pos_] != c)
      throw std::runtime_error(std::string("expected '") + c + "' at offset " + std::to_string(pos_));
    ++pos_;
  }
  std::string name() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) ++pos_;
    if (pos_ == start) throw std::runtime_error("expected a name at offset " + std::to_string(pos_));
    return s_.substr(start, pos_ - start);
  }
  std::unique_ptr<Element> element() {
    auto e = std::make_unique<Element>();
    expect('<');
    e->name = name();
    while (true) {
      skip_space();
      if (s_[pos_] == '/') {
        ++pos_;
        expect('>');
        return e;
      }
      if (s_[pos_] == '>') {
        ++pos_;
        break;
      }
      const std::string key = name();
      expect('=');
      expect('"');
      const std::size_t end = s_.find('"', pos_);
      if (end == std::string::npos) throw std::runtime_error("unclosed attribute");
      const std::string value = s_.substr(pos_, end - pos_);
      if (value.find('<') != std::string::npos) throw std::runtime_error("'<' in an attribute");
      if (!e->attributes.emplace(key, value).second) throw std::runtime_error("duplicate attribute " + key);
      pos_ = end + 1;
    }
    while (true) {
      const std::size_t lt = s_.find('<', pos_);
      if (lt == std::string::npos) throw std::runtime_error("<" + e->name + "> not closed");
      e->text += s_.substr(pos_, lt - pos_);
      pos_ = lt;
      if (s_.compare(pos_, 2, "</") == 0) {
        pos_ += 2;
        if (name() != e->name) throw std::runtime_error("</...> does not match <" + e->name + ">");
        skip_space();
        expect('>');
        return e;
      }
      e->children.push_back(element());
    }
  }
  std::string s_;
  std::size_t pos_ = 0;
};

std::unique_ptr<Element> parse_file(const std::string& path) { return XmlParser(test::read_text(path)).parse(); }

std::vector<double> numbers(const Element& e) {
  std::istringstream in(e.text);
  std::vector<double> out;
  std::string word;
  while (in >> word) {
    char* end = nullptr;
    out.push_back(std::strtod(word.c_str(), &end));
    if (*end != '\0') throw std::runtime_error("not a number: " + word);
  }
  return out;
}

TEST(Vtk, PolyDataPointsWithArrays) {
  test::TempDir dir;
  const std::string path = dir.file("particles_000000.vtp");
  const std::vector<Real> x{0.0, 1.0 / 3.0, 2e-6}, y{-1e-9, 0.1, 5.0}, radius{1e-6, 2e-6, 3.5e-7};
  const std::vector<Real> velocity{1, 2, 0, 4, 5, 0, 7, 8.125, 0};
  const std::vector<int> body_id{0, 0, 7};
  write_vtp_points(path, 3, x.data(), y.data(), 0.0,
                   {{"radius", 1, radius.data()}, {"velocity", 3, velocity.data()}}, {{"body_id", body_id.data()}});

  const auto root = parse_file(path);
  EXPECT_EQ(root->name, "VTKFile");
  EXPECT_EQ(root->attributes.at("type"), "PolyData");
  const Element& piece = root->only("Piece");
  EXPECT_EQ(piece.attributes.at("NumberOfPoints"), "3");
  EXPECT_EQ(piece.attributes.at("NumberOfVerts"), "3");

  const Element& points = root->only("Points").only("DataArray");
  EXPECT_EQ(points.attributes.at("NumberOfComponents"), "3");
  const std::vector<double> xyz = numbers(points);
  ASSERT_EQ(xyz.size(), 9u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(xyz[3 * i], x[i]);
    EXPECT_EQ(xyz[3 * i + 1], y[i]);
    EXPECT_EQ(xyz[3 * i + 2], 0.0);
  }
  const Element* r = root->only("PointData").array("radius");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(numbers(*r), radius);
  const Element* v = root->array("velocity");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->attributes.at("NumberOfComponents"), "3");
  EXPECT_EQ(numbers(*v), velocity);
  const Element* b = root->array("body_id");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->attributes.at("type"), "Int32");
  EXPECT_EQ(numbers(*b), (std::vector<double>{0, 0, 7}));
  // One vertex per point, so ParaView draws them.
  EXPECT_EQ(numbers(*root->only("Verts").array("connectivity")), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(numbers(*root->only("Verts").array("offsets")), (std::vector<double>{1, 2, 3}));
}

TEST(Vtk, PolyDataWithNoPoints) {
  test::TempDir dir;
  write_vtp_points(dir.file("empty.vtp"), 0, nullptr, nullptr, 0.0, {}, {});
  const auto root = parse_file(dir.file("empty.vtp"));
  EXPECT_EQ(root->only("Piece").attributes.at("NumberOfPoints"), "0");
}

TEST(Vtk, RectilinearGridCellData) {
  test::TempDir dir;
  const std::string path = dir.file("fluid_000000.vtr");
  const std::vector<Real> xn{0.0, 0.1, 0.25, 0.5}, yn{0.0, 1e-3, 2e-3};  // 3 x 2 cells
  std::vector<Real> porosity(6), velocity(18);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) {
      porosity[i + 3 * j] = 0.9 + 0.01 * i + 0.001 * j;  // value encodes (i, j)
      velocity[3 * (i + 3 * j)] = i;
      velocity[3 * (i + 3 * j) + 1] = j;
    }
  write_vtr_cells(path, xn, yn, {{"porosity", 1, porosity.data()}, {"velocity", 3, velocity.data()}});
  const auto root = parse_file(path);
  EXPECT_EQ(root->attributes.at("type"), "RectilinearGrid");
  EXPECT_EQ(root->only("RectilinearGrid").attributes.at("WholeExtent"), "0 3 0 2 0 0");
  EXPECT_EQ(root->only("Piece").attributes.at("Extent"), "0 3 0 2 0 0");
  const Element& coords = root->only("Coordinates");
  EXPECT_EQ(numbers(*coords.array("x")), xn);
  EXPECT_EQ(numbers(*coords.array("y")), yn);
  EXPECT_EQ(numbers(*coords.array("z")), std::vector<double>{0.0});
  EXPECT_EQ(numbers(*root->only("CellData").array("porosity")), porosity);  // i fastest, as written
  EXPECT_EQ(numbers(*root->array("velocity")), velocity);
  EXPECT_THROW(write_vtr_cells(path, {0.0}, yn, {}), std::invalid_argument);
  EXPECT_THROW(write_vtr_cells(path, {0.0, 0.0}, yn, {}), std::invalid_argument);
}

TEST(Vtk, PvdValidAfterEveryAdd) {
  test::TempDir dir;
  const std::string path = dir.file("particles.pvd");
  PvdCollection pvd(path);
  EXPECT_TRUE(parse_file(path)->only("Collection").children.empty());
  pvd.add(0.0, "particles/particles_000000.vtp");
  pvd.add(1.0 / 3.0, "particles/particles_000001.vtp");
  const auto root = parse_file(path);
  EXPECT_EQ(root->attributes.at("type"), "Collection");
  const auto sets = root->all("DataSet");
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(std::strtod(sets[1]->attributes.at("timestep").c_str(), nullptr), 1.0 / 3.0);
  EXPECT_EQ(sets[1]->attributes.at("file"), "particles/particles_000001.vtp");
  EXPECT_EQ(pvd.size(), 2u);
}

TEST(Vtk, NamesAreEscaped) {
  test::TempDir dir;
  const std::vector<Real> x{0.0}, v{1.0};
  write_vtp_points(dir.file("e.vtp"), 1, x.data(), x.data(), 0.0, {{"a<b&\"c\"", 1, v.data()}}, {});
  const auto root = parse_file(dir.file("e.vtp"));  // would throw on a raw '<' or '"'
  EXPECT_NE(root->array("a&lt;b&amp;&quot;c&quot;"), nullptr);
}

}  // namespace
}  // namespace afloc::io
