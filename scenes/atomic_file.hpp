// Writing a file atomically: into a temporary name beside it, renamed into place when complete.
#pragma once

#include <filesystem>
#include <string>

namespace we::scenes {

// A temporary path beside `target` (same folder, so the rename is atomic), parents created.
std::filesystem::path temporary_beside(const std::filesystem::path& target);

// Renames `temporary` onto `target`; removes `temporary` and throws SceneError if that fails.
void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& target);

// Writes `content` to `target` atomically. Throws SceneError.
void write_file_atomically(const std::filesystem::path& target, const std::string& content);

}  // namespace we::scenes
