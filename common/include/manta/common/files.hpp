// Files: atomic writes (nothing half-written survives a crash) and whole-file reads.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace manta {

/// Writes text to a file atomically: a temporary file in the same folder, then a rename, so a
/// reader sees the old file or the new one, never a part. Creates the folder if needed. Throws
/// InputError naming the file when it cannot be written.
void writeFileAtomic(const std::filesystem::path& file, const std::string& text);

/// Input files larger than this are refused (the largest shipped input is a few kB).
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t(256) << 20;

/// The whole text of a file; throws InputError naming the file when it cannot be read, is not a
/// regular file (a folder, /dev/zero) or is larger than kMaxInputFileBytes.
std::string readTextFile(const std::filesystem::path& file);

}  // namespace manta
