#pragma once
// Output files: written whole or not at all, headed by the command that made them.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace addedmass::core {

// An output that could not be written (disk full, no permission): not the user's input.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes content to a temporary file next to path, flushes it to disk, then renames it
// over path: a reader sees the old file or the new one, never a part. Creates parent
// directories. Throws OutputError naming the file.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// The same for several files that belong together: every one written and flushed first,
// then all renamed in the order given, within microseconds, so the last one can mark the
// set as complete (a finished run's summary.json). A failure before the renames leaves
// none of them.
void write_files_atomically(const std::vector<std::pair<std::filesystem::path, std::string>>& files);

// Throws OutputError unless directory exists (or can be created) and accepts a file.
void require_writable_directory(const std::filesystem::path& directory);

// The comment lines a CSV written by the project starts with: what it holds, and the
// command that wrote it (`provenance`, the caller's: a library does not guess it).
std::string csv_header(std::string_view what, std::string_view provenance);

}  // namespace addedmass::core
