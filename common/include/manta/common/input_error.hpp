// The error of malformed or unphysical input, for every module: what() reads
// "FILE: KEY: reason", so a user sees which file, which key and what is wrong. Commands exit
// with status 2 on it.
#pragma once

#include <stdexcept>
#include <string>

namespace manta {

/// Thrown for malformed or unphysical input. what() reads "FILE: KEY: reason".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string key, const std::string& reason);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

}  // namespace manta
