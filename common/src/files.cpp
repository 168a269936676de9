#include "manta/common/files.hpp"

#include <unistd.h>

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
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "(file)", "cannot be opened");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace manta
