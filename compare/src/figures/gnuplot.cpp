#include "detail/gnuplot.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>

#include "addedmass/core/files.hpp"

namespace addedmass::compare::detail {
namespace fs = std::filesystem;

bool gnuplot_available() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

void run_gnuplot(const fs::path& script, const std::vector<fs::path>& outputs) {
  if (!gnuplot_available()) throw core::OutputError("gnuplot not found on PATH (apt-get install gnuplot-nox)");
  const fs::path directory = script.has_parent_path() ? script.parent_path() : fs::path(".");
  const std::string command = "cd '" + directory.string() + "' && gnuplot '" +
                              script.filename().string() + "' 2>&1";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw core::OutputError("cannot start gnuplot");
  std::string messages;
  std::array<char, 512> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe)) messages += buffer.data();
  const int status = ::pclose(pipe);
  if (status != 0) {
    for (const auto& out : outputs) std::remove((out.string() + ".tmp").c_str());
    throw core::OutputError("gnuplot failed on " + script.string() + ":\n" + messages);
  }
  for (const auto& out : outputs) {
    const fs::path temporary = out.string() + ".tmp";
    if (std::rename(temporary.c_str(), out.c_str()) != 0) throw core::OutputError(out.string() + ": gnuplot did not write it");
  }
}

void draw_with_gnuplot(const std::filesystem::path& data_dir, const std::string& stem, const std::string& plot, const std::string& size,
                       int font_size, const std::string& provenance) {
  const std::string script = "# " + stem + ": " + provenance + "\nset terminal pngcairo size " + size + " font 'DejaVu Sans," +
                             std::to_string(font_size) + "'\nset output '../" + stem + ".png.tmp'\n" + plot +
                             "unset multiplot\nset terminal svg size " + size + " dynamic\nset output '../" + stem + ".svg.tmp'\n" + plot +
                             "unset multiplot\n";
  const std::filesystem::path file = data_dir / (stem + ".gp");
  core::write_file_atomically(file, script);
  const std::filesystem::path out_dir = data_dir.parent_path();
  run_gnuplot(file, {out_dir / (stem + ".png"), out_dir / (stem + ".svg")});
}

}  // namespace addedmass::compare::detail
