// LineReader: a file read line by line in blocks gives the lines normalise_line_ends gives the
// whole text, whatever the line ends and wherever a block boundary falls.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "common/cli_util.h"
#include "common/expect_input_error.h"
#include "util/input_error.h"
#include "util/line_reader.h"
#include "util/yaml_input.h"

namespace raycross {
namespace {

// The lines of `text` as the whole-text loaders see them.
std::vector<std::string> expected_lines(const std::string& text) {
  const std::string normal = normalise_line_ends(text);
  std::vector<std::string> lines;
  std::size_t p = 0;
  while (p < normal.size()) {
    const std::size_t eol = std::min(normal.find('\n', p), normal.size());
    std::string line = normal.substr(p, eol - p);
    if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF
    lines.push_back(line);
    p = eol + 1;
  }
  return lines;
}

std::vector<std::string> read_lines(const std::string& path) {
  LineReader reader(path);
  std::vector<std::string> lines;
  std::string_view line;
  while (reader.next(line)) {
    lines.emplace_back(line);
    EXPECT_EQ(reader.line_number(), lines.size());
  }
  return lines;
}

void expect_same_lines(const tb::TempDir& tmp, const std::string& text, const char* what) {
  const std::string path = (tmp / "t.txt").string();
  tb::write_file(path, text);
  const std::vector<std::string> want = expected_lines(text);
  EXPECT_EQ(read_lines(path), want) << what;
  EXPECT_EQ(count_lines(path), want.size()) << what;
}

TEST(LineReader, EveryLineEndingReadsAsTheWholeTextLoadersReadIt) {
  tb::TempDir tmp;
  for (const char* text : {"", "a", "a\n", "a\nb", "a\r\nb\r\n", "a\rb\r", "a\r\rb", "\n\n",
                           "\r\n\r\n", "a\r\n\rb\n\r\n", " x ,y\t\n"})
    expect_same_lines(tmp, text, text);
}

TEST(LineReader, BlockBoundariesSplitNoLineAndNoCrlf) {
  tb::TempDir tmp;
  constexpr std::size_t kBlock = std::size_t{1} << 20;  // line_reader.cpp's block
  // A CRLF split exactly at the first block's end, and a lone CR there.
  for (const char* ending : {"\r\n", "\r", "\n"}) {
    std::string text(kBlock - 1, 'x');
    text += ending;
    text += "next\n";
    expect_same_lines(tmp, text, ending);
  }
  // A line longer than several blocks.
  expect_same_lines(tmp, "short\n" + std::string(3 * kBlock + 17, 'y') + "\nlast", "long line");
  // Random lines and endings over several blocks (seeded: the same text every run).
  std::mt19937_64 rng(11);
  for (int round = 0; round < 3; ++round) {
    std::string text;
    while (text.size() < 3 * kBlock) {
      text.append(rng() % 300, 'a' + static_cast<char>(rng() % 26));
      const char* endings[] = {"\n", "\r\n", "\r", "\n\n", "\r\r\n"};
      text += endings[rng() % 5];
    }
    if (round == 1) text.pop_back();  // the last line without its ending
    expect_same_lines(tmp, text, "random");
  }
}

TEST(LineReader, WhatCannotBeReadIsAnInputErrorWithoutALine) {
  tb::TempDir tmp;
  EXPECT_INPUT_ERROR(tb::input_error_of([&] { LineReader r(tmp.path().string()); }), "folder",
                     tmp.path().string(), 0, "is a folder, not a file");
  EXPECT_INPUT_ERROR(tb::input_error_of([&] { LineReader r("/dev/zero"); }), "device", "/dev/zero",
                     0, "is not a regular file");
  const std::string missing = (tmp / "missing.csv").string();
  EXPECT_INPUT_ERROR(tb::input_error_of([&] { count_lines(missing); }), "missing", missing, 0,
                     "cannot open");
}

}  // namespace
}  // namespace raycross
