// CSV: exact round trip of every double through CsvWriter and read_csv.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>

#include "core/error.hpp"
#include "io/csv_reader.hpp"
#include "io/csv_writer.hpp"
#include "io/number_format.hpp"
#include "temp_dir.hpp"

namespace afloc::io {
namespace {

TEST(NumberFormat, ShortestAndExact) {
  EXPECT_EQ(format_real(0.1), "0.1");
  EXPECT_EQ(format_real(1500.0), "1500");
  EXPECT_EQ(format_real(1e-6), "1e-06");
  // Round trip of awkward values, bit for bit.
  std::mt19937_64 rng(42);
  for (int i = 0; i < 10000; ++i) {
    const std::uint64_t bits = rng();
    Real x;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    EXPECT_EQ(std::strtod(format_real(x).c_str(), nullptr), x) << format_real(x);
  }
}

TEST(Csv, RoundTripIsExact) {
  test::TempDir dir;
  const std::string path = dir.file("timeseries.csv");
  const std::vector<std::vector<Real>> rows = {
      {0.0, 1.0 / 3.0, -2.5e-310, 42},
      {std::numeric_limits<Real>::max(), std::numeric_limits<Real>::min(), 0.1 + 0.2, -0.0},
      {1e22, 123456789012345678.0, std::nextafter(1.0, 2.0), 7},
  };
  {
    CsvWriter w(path, {"time_s", "kinetic_energy_J", "contacts", "floc_count"});
    for (const auto& r : rows) w.row(r);
    w.flush();
    // After flush a reader sees every row written so far, with the writer still open.
    EXPECT_EQ(read_csv(path).rows.size(), rows.size());
  }
  const CsvTable t = read_csv(path);
  ASSERT_EQ(t.columns, (std::vector<std::string>{"time_s", "kinetic_energy_J", "contacts", "floc_count"}));
  ASSERT_EQ(t.rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j) EXPECT_EQ(t.rows[i][j], rows[i][j]) << i << "," << j;
  EXPECT_EQ(t.values("kinetic_energy_J")[0], 1.0 / 3.0);
  EXPECT_THROW(t.column("nope"), afloc::InputError);
  // The header is the first line, plain names.
  EXPECT_EQ(test::read_text(path).substr(0, 42), "time_s,kinetic_energy_J,contacts,floc_coun");
}

TEST(Csv, CommentLinesFirst) {
  test::TempDir dir;
  const std::string path = dir.file("psd_000001.csv");
  {
    CsvWriter w(path, {"floc_id", "primaries"}, {"time_s = 0.5"});
    const Real r[] = {1, 12};
    w.row(r);
  }
  EXPECT_EQ(test::read_text(path), "# time_s = 0.5\nfloc_id,primaries\n1,12\n");
  const CsvTable t = read_csv(path);
  EXPECT_EQ(t.comments, std::vector<std::string>{"time_s = 0.5"});
  EXPECT_EQ(t.values("primaries"), std::vector<Real>{12});
}

TEST(Csv, RowLengthChecked) {
  test::TempDir dir;
  CsvWriter w(dir.file("a.csv"), {"a", "b"});
  const Real three[] = {1, 2, 3};
  EXPECT_THROW(w.row(three), std::invalid_argument);
}

TEST(Csv, BadColumnNameRefused) {
  test::TempDir dir;
  EXPECT_THROW(CsvWriter(dir.file("a.csv"), {"a,b"}), std::invalid_argument);
}

TEST(Csv, UnopenableFileIsIoError) {
  try {
    CsvWriter w("/nonexistent/folder/x.csv", {"a"});
    FAIL();
  } catch (const afloc::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/folder/x.csv"), std::string::npos);
  }
}

TEST(Csv, ReaderReportsShortRowWithLine) {
  test::TempDir dir;
  test::write_text(dir.file("bad.csv"), "a,b\n1,2\n3\n");
  try {
    read_csv(dir.file("bad.csv"));
    FAIL();
  } catch (const afloc::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3:"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace afloc::io
