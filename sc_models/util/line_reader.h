// A text file read line by line in fixed blocks, so that a file of hundreds of megabytes never
// sits in memory whole: an object table of 5 million rows is 600 MB of text but 280 MB of
// objects. Lines end at LF, CRLF or a lone CR (old Mac files), as normalise_line_ends has it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace raycross {

class LineReader {
 public:
  // Opens `path`; a folder, a device or a file that cannot be opened is an InputError (line 0).
  // Pipes are read too (once: count_lines needs a regular file).
  explicit LineReader(const std::string& path);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  // The next line without its ending; false at the end of the file. The view lives until the
  // next call. A read error is an InputError.
  bool next(std::string_view& line);
  // 1-based number of the line next() returned last.
  std::uint64_t line_number() const { return m_line; }

 private:
  bool fill();  // moves the unread tail to the front and reads more; false at the end

  std::string m_path;
  std::FILE* m_file = nullptr;
  std::vector<char> m_buffer;
  std::size_t m_begin = 0, m_end = 0;  // unread bytes are [m_begin, m_end)
  bool m_eof = false;
  bool m_skip_lf = false;  // the last line ended at a CR that ended a block: drop a LF after it
  std::uint64_t m_line = 0;
};

// Lines of a regular file as LineReader counts them (a last line without its ending counts).
std::uint64_t count_lines(const std::string& path);

}  // namespace raycross
