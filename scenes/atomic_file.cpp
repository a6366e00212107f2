// Atomic file writes: temporary name, then rename, so readers never see half a file.
#include "scenes/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <fstream>

#include "scenes/error.hpp"

namespace we::scenes {

std::filesystem::path temporary_beside(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  const auto parent = target.parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  // Process id and a counter: two processes (or threads) writing the same target never collide.
  return target.string() + fmt::format(".tmp-{}-{}", ::getpid(), counter++);
}

void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    throw SceneError(fmt::format("{}: cannot write: {}", target.string(), ec.message()));
  }
}

void write_file_atomically(const std::filesystem::path& target, const std::string& content) {
  const auto tmp = temporary_beside(target);
  {
    std::ofstream out(tmp, std::ios::binary);
    out << content;
    if (!out.flush()) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw SceneError(fmt::format("{}: cannot write", target.string()));
    }
  }
  commit_file(tmp, target);
}

}  // namespace we::scenes
