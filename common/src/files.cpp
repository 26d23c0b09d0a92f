#include "addedmass/common/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

namespace addedmass::common {
namespace fs = std::filesystem;

namespace {
std::string unique_suffix() {
  static thread_local std::mt19937_64 generator{std::random_device{}()};
  return ".tmp." + std::to_string(::getpid()) + "." + std::to_string(generator() % 1000000007ULL);
}

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw OutputError(path.string() + ": " + what + ": " + std::strerror(errno));
}

std::string& invocation_storage() {
  static std::string value = "addedmass";
  return value;
}
}  // namespace

void write_file_atomically(const fs::path& path, std::string_view content) {
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw OutputError(path.parent_path().string() + ": cannot create directory: " + ec.message());
  }
  const fs::path temporary = path.string() + unique_suffix();
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail(temporary, "cannot create");
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      const int saved = errno;
      ::close(fd);
      ::unlink(temporary.c_str());
      errno = saved;
      fail(path, "write failed");
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int saved = errno;
    ::unlink(temporary.c_str());
    errno = saved;
    fail(path, "flush failed");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(temporary.c_str());
    errno = saved;
    fail(path, "rename failed");
  }
}

void require_writable_directory(const fs::path& directory) {
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw OutputError(directory.string() + ": cannot create directory: " + ec.message());
  if (::access(directory.c_str(), W_OK | X_OK) != 0) fail(directory, "not writable");
}

bool gnuplot_available() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

void run_gnuplot(const fs::path& script, const std::vector<fs::path>& outputs) {
  if (!gnuplot_available()) throw OutputError("gnuplot not found on PATH (apt-get install gnuplot-nox)");
  const fs::path directory = script.has_parent_path() ? script.parent_path() : fs::path(".");
  const std::string command = "cd '" + directory.string() + "' && gnuplot '" +
                              script.filename().string() + "' 2>&1";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw OutputError("cannot start gnuplot");
  std::string messages;
  std::array<char, 512> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe)) messages += buffer.data();
  const int status = ::pclose(pipe);
  if (status != 0) {
    for (const auto& out : outputs) std::remove((out.string() + ".tmp").c_str());
    throw OutputError("gnuplot failed on " + script.string() + ":\n" + messages);
  }
  for (const auto& out : outputs) {
    const fs::path temporary = out.string() + ".tmp";
    if (std::rename(temporary.c_str(), out.c_str()) != 0) fail(out, "gnuplot did not write it");
  }
}

void set_invocation(std::string command_line) { invocation_storage() = std::move(command_line); }
const std::string& invocation() { return invocation_storage(); }

}  // namespace addedmass::common
