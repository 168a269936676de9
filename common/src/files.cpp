#include "manta/common/files.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <iterator>

#include "manta/common/input_error.hpp"

namespace manta {

void writeFileAtomic(const std::filesystem::path& file, const std::string& text) {
  namespace fs = std::filesystem;
  fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  fs::create_directories(dir);
  std::string name = ".";  // appended piecewise: GCC 12 misreports "." + string (-Wrestrict)
  name += file.filename().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  const fs::path tmp = dir / name;
  // Temporaries of this file left by writers that were killed (their process is gone) are removed.
  const std::string prefix = name.substr(0, name.size() - std::to_string(::getpid()).size());
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() <= prefix.size() || n.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string pid = n.substr(prefix.size());
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
    if (::kill(pid_t(std::stol(pid)), 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
  }
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(tmp.string(), "(file)", "cannot open for writing");
    out << text;
    out.flush();
    if (!out) throw InputError(tmp.string(), "(file)", "write failed");
  }
  fs::rename(tmp, file);
}

std::string readTextFile(const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  // An input file named in another (a case's coefficient_set, a vehicle's base_set) could be a
  // device or a folder: /dev/zero would be read forever. Only regular files of sane size are read.
  std::error_code ec;
  const auto status = fs::status(file, ec);
  if (ec || !fs::exists(status)) throw InputError(file.string(), "(file)", "cannot be opened (no such file)");
  if (!fs::is_regular_file(status)) throw InputError(file.string(), "(file)", "is not a regular file");
  if (fs::file_size(file, ec) > kMaxInputFileBytes)
    throw InputError(file.string(), "(file)",
                     "is larger than " + std::to_string(kMaxInputFileBytes >> 20) + " MiB: not an input file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "(file)", "cannot be opened");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace manta
