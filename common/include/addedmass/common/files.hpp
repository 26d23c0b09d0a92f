#pragma once
// Output files: written whole or not at all, and figures drawn by gnuplot from data the
// project wrote, with the command that made them recorded beside the data.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace addedmass::common {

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

// True if a gnuplot executable is on PATH.
bool gnuplot_available();

// Runs gnuplot on script (in its directory). The script must write its pictures under
// temporary names listed in outputs, each "<final>.tmp"; they are renamed into place only
// when gnuplot succeeded. Throws OutputError with gnuplot's message otherwise.
void run_gnuplot(const std::filesystem::path& script,
                 const std::vector<std::filesystem::path>& outputs);

// The project's one gnuplot writer: DATA_DIR/STEM.gp, a script that draws `plot` (gnuplot
// commands reading data files in DATA_DIR, multiplot allowed) into OUT_DIR/STEM.png and
// OUT_DIR/STEM.svg (OUT_DIR the parent of DATA_DIR), headed by the command that made it;
// then runs it. Throws OutputError as run_gnuplot does.
void draw_with_gnuplot(const std::filesystem::path& data_dir, const std::string& stem, const std::string& plot,
                       const std::string& size = "900,650", int font_size = 11);

// The command line that produced an output, to write next to it.
void set_invocation(std::string command_line);
const std::string& invocation();
// The comment lines a CSV written by the project starts with: what it holds, and the
// command that wrote it.
std::string csv_header(std::string_view what);

}  // namespace addedmass::common
