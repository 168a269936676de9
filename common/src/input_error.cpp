#include "manta/common/input_error.hpp"

namespace manta {

namespace {
// Built piecewise: GCC 12 misreports chained string + (-Wrestrict).
std::string message(const std::string& file, const std::string& key, const std::string& reason) {
  std::string m = file;
  m += ": ";
  m += key;
  m += ": ";
  m += reason;
  return m;
}
}  // namespace

InputError::InputError(std::string file, std::string key, const std::string& reason)
    : std::runtime_error(message(file, key, reason)), file_(std::move(file)), key_(std::move(key)) {}

}  // namespace manta
