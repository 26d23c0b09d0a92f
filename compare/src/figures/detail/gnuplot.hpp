#pragma once
// Figures drawn by gnuplot from data the project wrote, the command that made them at the
// head of each script. Private to compare/.
#include <filesystem>
#include <string>
#include <vector>

namespace addedmass::compare::detail {

// True if a gnuplot executable is on PATH.
bool gnuplot_available();

// Runs gnuplot on script (in its directory). The script must write its pictures under
// temporary names listed in outputs, each "<final>.tmp"; they are renamed into place only
// when gnuplot succeeded. Throws core::OutputError with gnuplot's message otherwise.
void run_gnuplot(const std::filesystem::path& script, const std::vector<std::filesystem::path>& outputs);

// The project's one gnuplot writer: DATA_DIR/STEM.gp, a script that draws `plot` (gnuplot
// commands reading data files in DATA_DIR, multiplot allowed) into OUT_DIR/STEM.png and
// OUT_DIR/STEM.svg (OUT_DIR the parent of DATA_DIR), headed by `provenance`, the command
// that made it; then runs it. Throws core::OutputError as run_gnuplot does.
void draw_with_gnuplot(const std::filesystem::path& data_dir, const std::string& stem, const std::string& plot,
                       const std::string& size, int font_size, const std::string& provenance);

}  // namespace addedmass::compare::detail
