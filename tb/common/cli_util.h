// Files and a fresh temporary directory per test; in system tests, running the raycross
// executable with its arguments, capturing stdout/stderr and the exit code.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace raycross::tb {

namespace fs = std::filesystem;

struct Outcome {
  int status = -1;
  std::string out, err;
};

inline std::string slurp(const fs::path& path) {
  std::ifstream is(path, std::ios::binary);
  std::ostringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

inline void write_file(const fs::path& path, const std::string& content) {
  std::ofstream os(path, std::ios::binary);
  os << content;
}

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class TempDir {
 public:
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "raycross-test-XXXXXX").string();
    m_path = mkdtemp(templ.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(m_path, ec);
  }
  const fs::path& path() const { return m_path; }
  fs::path operator/(const std::string& name) const { return m_path / name; }

 private:
  fs::path m_path;
};

#ifdef RAYCROSS_BINARY  // system tests only: unit tests run without the executable
inline Outcome run_raycross(const std::vector<std::string>& args, const TempDir& tmp) {
  std::string cmd = quote(RAYCROSS_BINARY);
  for (const std::string& a : args) cmd += " " + quote(a);
  const fs::path out = tmp / "stdout.txt", err = tmp / "stderr.txt";
  cmd += " >" + quote(out.string()) + " 2>" + quote(err.string()) + " </dev/null";
  const int raw = std::system(cmd.c_str());
  Outcome o;
  o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  o.out = slurp(out);
  o.err = slurp(err);
  return o;
}
#endif

inline std::string source_path(const std::string& relative) {
  return (fs::path(RAYCROSS_SOURCE_DIR) / relative).string();
}

}  // namespace raycross::tb

// A command refused its input: exit 2, stderr opening with `error: WHERE: ` (a file, or
// FILE:LINE) and giving the reason, and `not_made` (its output) not written.
#define EXPECT_REFUSED(outcome, where, fragment, not_made)                           \
  do {                                                                               \
    const ::raycross::tb::Outcome& o_ = (outcome);                                   \
    EXPECT_EQ(o_.status, 2) << o_.err;                                               \
    EXPECT_EQ(o_.err.rfind("error: " + std::string(where) + ": ", 0), 0u) << o_.err; \
    EXPECT_NE(o_.err.find(fragment), std::string::npos) << o_.err;                   \
    EXPECT_FALSE(::raycross::tb::fs::exists(not_made)) << (not_made);                \
  } while (0)
