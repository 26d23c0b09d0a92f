#include <iomanip>
#include <sstream>

#include "addedmass/common/files.hpp"
#include "addedmass/core/error.hpp"
#include "detail/run_parts.hpp"

namespace addedmass::dem {
namespace detail {
namespace fs = std::filesystem;

std::string blocks_csv(const std::vector<ForceBlock>& blocks, const std::string& header) {
  std::ostringstream o;
  o << header << std::setprecision(17) << "time_s,x_m,speed_m_s,fx_N,fy_N,contacts,steps\n";
  for (const auto& b : blocks)
    o << b.time << "," << b.x << "," << b.speed << "," << b.fx << "," << b.fy << "," << b.contacts << "," << b.steps << "\n";
  return o.str();
}

StepFile::StepFile(const fs::path& file, bool resume, long steps_done) : file_(file) {
  const std::uintmax_t keep = 16 + static_cast<std::uintmax_t>(steps_done) * 48;
  if (resume && fs::exists(file) && fs::file_size(file) >= keep) {
    fs::resize_file(file, keep);
    out_.open(file, std::ios::binary | std::ios::app);
  } else {
    out_.open(file, std::ios::binary | std::ios::trunc);
    out_.write("AMSTEP0\n", 8);
    const std::uint32_t version = 1, fields = 6;
    out_.write(reinterpret_cast<const char*>(&version), 4);
    out_.write(reinterpret_cast<const char*>(&fields), 4);
  }
  if (!out_) throw common::OutputError(file.string() + ": cannot write");
}

void StepFile::write(double t, double x, double u, double fx, double fy, int contacts) {
  const double record[6] = {t, x, u, fx, fy, static_cast<double>(contacts)};
  out_.write(reinterpret_cast<const char*>(record), sizeof(record));
}

void StepFile::close() {
  out_.close();
  if (!out_) throw common::OutputError(file_.string() + ": write failed");
}

}  // namespace detail

std::vector<ForceBlock> read_force_blocks(const std::filesystem::path& file) {
  std::ifstream raw(file);
  if (!raw) throw core::InvalidParameter(file.string(), "cannot open the force record");
  std::istringstream in(core::unseal_text(std::string(std::istreambuf_iterator<char>(raw), {}), file.string()));
  std::vector<ForceBlock> blocks;
  std::string line;
  bool header = false;
  long number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != "time_s,x_m,speed_m_s,fx_N,fy_N,contacts,steps")
        throw core::InvalidParameter(file.string(), "line " + std::to_string(number) + ": not a force record header");
      header = true;
      continue;
    }
    ForceBlock b;
    char c[6];
    std::istringstream s(line);
    if (!(s >> b.time >> c[0] >> b.x >> c[1] >> b.speed >> c[2] >> b.fx >> c[3] >> b.fy >> c[4] >> b.contacts >> c[5] >> b.steps))
      throw core::InvalidParameter(file.string(), "line " + std::to_string(number) + ": malformed");
    blocks.push_back(b);
  }
  if (!header) throw core::InvalidParameter(file.string(), "no force record header");
  return blocks;
}

}  // namespace addedmass::dem
