// Files: atomic writes (nothing half-written survives a crash) and whole-file reads.
#pragma once

#include <filesystem>
#include <string>

namespace manta {

/// Writes text to a file atomically: a temporary file in the same folder, then a rename, so a
/// reader sees the old file or the new one, never a part. Creates the folder if needed. Throws
/// InputError naming the file when it cannot be written.
void writeFileAtomic(const std::filesystem::path& file, const std::string& text);

/// The whole text of a file; throws InputError naming the file when it cannot be read.
std::string readTextFile(const std::filesystem::path& file);

}  // namespace manta
