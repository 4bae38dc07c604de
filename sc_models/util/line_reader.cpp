#include "util/line_reader.h"

#include <cerrno>
#include <cstring>

#include "util/input_error.h"
#include "util/yaml_input.h"

namespace raycross {

namespace {

constexpr std::size_t kBlock = std::size_t{1} << 20;

}  // namespace

LineReader::LineReader(const std::string& path)
    : m_path(path), m_file(open_text_file(path)), m_buffer(kBlock) {}

LineReader::~LineReader() { std::fclose(m_file); }

bool LineReader::fill() {
  if (m_eof) return false;
  const std::size_t tail = m_end - m_begin;
  if (m_begin > 0) std::memmove(m_buffer.data(), m_buffer.data() + m_begin, tail);
  m_begin = 0;
  m_end = tail;
  // A line longer than the buffer grows it: the file's longest line is the bound.
  if (m_buffer.size() - m_end < kBlock / 2) m_buffer.resize(m_buffer.size() * 2);
  const std::size_t n = std::fread(m_buffer.data() + m_end, 1, m_buffer.size() - m_end, m_file);
  if (std::ferror(m_file) != 0) throw InputError(m_path, 0, "cannot read " + m_path);
  if (n == 0) m_eof = true;
  m_end += n;
  return n > 0;
}

bool LineReader::next(std::string_view& line) {
  for (;;) {
    if (m_skip_lf) {
      if (m_begin == m_end && !fill()) return false;
      if (m_buffer[m_begin] == '\n') ++m_begin;
      m_skip_lf = false;
    }
    const char* const start = m_buffer.data() + m_begin;
    const std::size_t size = m_end - m_begin;
    // The first LF or CR; memchr on each is faster than a byte loop on long files.
    const char* lf = static_cast<const char*>(std::memchr(start, '\n', size));
    const std::size_t limit = lf != nullptr ? static_cast<std::size_t>(lf - start) : size;
    const char* cr = static_cast<const char*>(std::memchr(start, '\r', limit));
    const char* stop = cr != nullptr ? cr : lf;
    if (stop == nullptr) {
      if (fill()) continue;
      if (m_begin == m_end) return false;
      line = std::string_view(start, size);  // the last line, without an ending
      m_begin = m_end;
      ++m_line;
      return true;
    }
    line = std::string_view(start, static_cast<std::size_t>(stop - start));
    m_begin += line.size() + 1;
    if (*stop == '\r') {
      if (m_begin < m_end) {
        if (m_buffer[m_begin] == '\n') ++m_begin;
      } else {
        m_skip_lf = true;  // the LF, if any, is in the next block
      }
    }
    ++m_line;
    return true;
  }
}

std::uint64_t count_lines(const std::string& path) {
  std::FILE* f = open_text_file(path);
  std::vector<char> buffer(kBlock);
  std::uint64_t lines = 0;
  bool after_cr = false;  // the previous block ended with a CR
  char last = '\n';       // last byte read: a file not ending in a line end has one more line
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0) {
    const char* p = buffer.data();
    const char* const end = p + n;
    if (after_cr && *p == '\n') ++p;  // the LF of a CRLF split between blocks
    while (p < end) {
      const char* q = p;
      while (q < end && *q != '\n' && *q != '\r') {
        const void* hit = std::memchr(q, '\n', static_cast<std::size_t>(end - q));
        const char* lf = hit != nullptr ? static_cast<const char*>(hit) : end;
        const void* cr = std::memchr(q, '\r', static_cast<std::size_t>(lf - q));
        q = cr != nullptr ? static_cast<const char*>(cr) : lf;
      }
      if (q == end) break;
      ++lines;
      if (*q == '\r' && q + 1 < end && q[1] == '\n') ++q;
      p = q + 1;
    }
    after_cr = buffer[n - 1] == '\r';
    last = buffer[n - 1];
  }
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw InputError(path, 0, "cannot read " + path);
  if (last != '\n' && last != '\r') ++lines;
  return lines;
}

}  // namespace raycross
