// Output files that appear whole or not at all: written under a temporary name (".partial")
// and renamed into place, so a failed or killed writer never leaves a half-written file.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace raycross {

class PendingFile {
 public:
  // `per_process`: the temporary name carries the process id, for a file that several processes
  // may write at once (a sweep's shared results): each writes its own, and each rename is whole.
  explicit PendingFile(std::filesystem::path path, bool per_process = false)
      : m_path(std::move(path)), m_tmp(m_path) {
    if (per_process) m_tmp += "." + std::to_string(getpid());
    m_tmp += ".partial";
  }
  ~PendingFile() {
    std::error_code ec;
    if (!m_published) std::filesystem::remove(m_tmp, ec);
  }
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;

  // Throws std::runtime_error when the file cannot be written.
  void write(const std::string& content) {
    std::ofstream os(m_tmp, std::ios::binary | std::ios::trunc);
    os << content;
    os.close();
    if (!os) throw std::runtime_error("cannot write " + m_tmp.string());
  }
  // Where the content goes until publish(), for a writer that streams it there itself.
  const std::filesystem::path& temporary() const { return m_tmp; }
  void publish() {
    std::filesystem::rename(m_tmp, m_path);
    m_published = true;
  }

 private:
  std::filesystem::path m_path, m_tmp;
  bool m_published = false;
};

// write + publish in one step.
inline void write_atomically(const std::filesystem::path& path, const std::string& content,
                             bool per_process = false) {
  PendingFile file(path, per_process);
  file.write(content);
  file.publish();
}

}  // namespace raycross
