// Progress line: content, terminal vs log form, rate limiting.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "io/progress.hpp"

namespace afloc::io {
namespace {

std::size_t count(const std::string& s, char c) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), c)); }

TEST(Progress, LogStyleOneLinePerReport) {
  std::ostringstream os;
  {
    Progress p(2.0, os, ProgressStyle::log, std::chrono::milliseconds(0));
    EXPECT_FALSE(p.terminal());
    p.update(0.0, 0);
    p.update(0.5, 1000);
    p.finish();
    p.finish();  // idempotent
  }
  const std::string s = os.str();
  EXPECT_EQ(count(s, '\r'), 0u);
  EXPECT_EQ(count(s, '\n'), 3u) << s;  // two updates + finish
  EXPECT_NE(s.find("[progress] t = 0.5 s of 2 s ( 25.0%)"), std::string::npos) << s;
  EXPECT_NE(s.find("left"), std::string::npos) << s;
  EXPECT_NE(s.find("finished"), std::string::npos) << s;
}

TEST(Progress, DetailIsAppendedToLaterReports) {
  std::ostringstream os;
  Progress p(2.0, os, ProgressStyle::log, std::chrono::milliseconds(0));
  p.update(0.5, 10);
  p.set_detail("bodies that may touch 1.50 %");
  p.update(1.0, 20);
  p.finish();
  const std::string s = os.str();
  const auto second = s.find("t = 1 s of 2 s");
  ASSERT_NE(second, std::string::npos) << s;
  EXPECT_EQ(s.find("bodies that may touch"), s.find(", bodies that may touch 1.50 %\n") + 2) << s;
  EXPECT_GT(s.find("bodies that may touch"), second) << s;  // not on the report before it
  EXPECT_NE(s.find("finished, bodies that may touch 1.50 %"), std::string::npos) << s;
}

TEST(Progress, TerminalStyleRewritesOneLine) {
  std::ostringstream os;
  Progress p(1.0, os, ProgressStyle::terminal, std::chrono::milliseconds(0));
  p.update(0.0, 0);
  p.update(0.25, 10);
  p.finish();
  const std::string s = os.str();
  EXPECT_EQ(count(s, '\r'), 3u) << s;
  EXPECT_EQ(count(s, '\n'), 1u) << s;  // only after finish
  EXPECT_NE(s.find("t = 0.25 s of 1 s ( 25.0%)"), std::string::npos) << s;
  EXPECT_NE(s.find("finished"), std::string::npos) << s;
  EXPECT_EQ(s.back(), '\n');
}

TEST(Progress, RateLimited) {
  std::ostringstream os;
  Progress p(1.0, os, ProgressStyle::log, std::chrono::milliseconds(60000));
  for (int i = 0; i < 100000; ++i) p.update(i * 1e-5, static_cast<std::uint64_t>(i));
  EXPECT_TRUE(os.str().empty()) << os.str();  // nothing within the first minute
  p.finish();
  EXPECT_EQ(count(os.str(), '\n'), 1u);
}

TEST(Progress, StringStreamIsNeverATerminal) {
  std::ostringstream os;
  Progress p(1.0, os);
  EXPECT_FALSE(p.terminal());
}

}  // namespace
}  // namespace afloc::io
