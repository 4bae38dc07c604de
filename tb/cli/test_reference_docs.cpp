// The reference tables in docs/ are what the executable prints from its one declaration of the
// keys (tools/update-reference-docs.sh rewrites them).
#include <gtest/gtest.h>

#include "common/cli_util.h"

namespace raycross::tb {
namespace {

// The text between `begin` and `end` in a docs file.
std::string generated_block(const std::string& doc_file, const std::string& begin,
                            const std::string& end) {
  const std::string doc = slurp(source_path(doc_file));
  const std::size_t a = doc.find(begin), b = doc.find(end);
  if (a == std::string::npos || b == std::string::npos || b < a) return "(markers missing)";
  return doc.substr(a + begin.size() + 1, b - a - begin.size() - 1);
}

TEST(ReferenceDocs, ConfigurationKeysAreWhatRaycrossKeysPrints) {
  TempDir tmp;
  const Outcome r = run_raycross({"keys"}, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(generated_block("docs/configuration.md", "<!-- begin: raycross keys -->",
                            "<!-- end: raycross keys -->"),
            r.out)
      << "run tools/update-reference-docs.sh";
}

TEST(ReferenceDocs, StatsKeysAreWhatRaycrossKeysStatsPrints) {
  TempDir tmp;
  const Outcome r = run_raycross({"keys", "--stats"}, tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(generated_block("docs/format.md", "<!-- begin: raycross keys --stats -->",
                            "<!-- end: raycross keys --stats -->"),
            r.out)
      << "run tools/update-reference-docs.sh";
}

}  // namespace
}  // namespace raycross::tb
