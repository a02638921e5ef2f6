#pragma once
// Whole-file reads and writes. Writes go to a temporary file beside the target and are renamed
// over it, so a reader never sees a half-written file.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fingerbench::io {

// A malformed or unreadable data file; the message starts with "FILE:LINE:COLUMN: " (or "FILE: ").
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws FileError("FILE: cannot read ...").
std::string read_text_file(const std::filesystem::path& path);
// Writes `content` to PATH.tmp-XXXX, flushes it and renames it to `path`; on failure the target
// is untouched, the temporary is removed and FileError is thrown.
void write_text_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace fingerbench::io
