// Staging and atomic replacement of run folders, and the manifest written into each.
#include "testbench/cli/run_folder.hpp"

#include <chrono>
#include <ctime>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>
#include <unistd.h>

#include "testbench/cli/build_info.hpp"

namespace we::cli {
namespace fs = std::filesystem;

RunFolder::RunFolder(fs::path target) : target_(std::move(target)) {
  if (target_.filename().empty()) target_ = target_.parent_path();
  staging_ = target_;
  staging_ += fmt::format(".partial-{}", ::getpid());
  std::error_code ec;
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create output folder: {}", staging_.string(), ec.message()));
}

RunFolder::~RunFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

fs::path RunFolder::path(const std::string& relative) const {
  fs::path p = staging_ / relative;
  fs::create_directories(p.parent_path());
  return p;
}

void RunFolder::write(const std::string& relative, const std::string& content) const {
  const fs::path p = path(relative);
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << content;
  out.close();
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", (target_ / relative).string()));
}

const fs::path& RunFolder::commit() {
  // rename() cannot replace a non-empty folder: move the old one aside first, then drop it.
  std::error_code ec;
  fs::path old = target_;
  old += fmt::format(".old-{}", ::getpid());
  const bool had_old = fs::exists(target_);
  if (had_old) {
    fs::rename(target_, old, ec);
    if (ec) throw std::runtime_error(fmt::format("{}: cannot replace: {}", target_.string(), ec.message()));
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    if (had_old) fs::rename(old, target_);
    throw std::runtime_error(fmt::format("{}: cannot move results into place: {}", target_.string(), ec.message()));
  }
  committed_ = true;
  if (had_old) fs::remove_all(old, ec);
  return target_;
}

const fs::path& finish(RunFolder& folder, const config::Config& cfg, const std::string& command_line,
                       std::chrono::steady_clock::time_point start, const std::string& manifest_extra) {
  folder.write("config.yaml", cfg.to_yaml());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  folder.write("manifest.json", manifest_json(command_line, wall, manifest_extra));
  return folder.commit();
}

std::string json_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) out += fmt::format("\\u{:04x}", c);
        else out += c;
    }
  }
  return out + "\"";
}

std::string manifest_json(const std::string& command_line, double wall_time_s, const std::string& extra) {
  const auto& b = build_info();
  const std::time_t now = std::time(nullptr);
  char started[32];
  std::strftime(started, sizeof started, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  char host[256] = "unknown";
  ::gethostname(host, sizeof host - 1);
  return fmt::format(
      "{{\n  \"program\": \"warpengine-sim\",\n  \"version\": {},\n  \"git_revision\": {},\n"
      "  \"systemc_version\": {},\n  \"compiler\": {},\n  \"cxx_standard\": {},\n  \"build_type\": {},\n"
      "  \"command_line\": {},\n  \"finished_utc\": {},\n  \"host\": {},\n{}  \"wall_time_s\": {:.3f}\n}}\n",
      json_quote(b.version), json_quote(b.git_revision), json_quote(b.systemc_version), json_quote(b.compiler),
      json_quote(b.cxx_standard), json_quote(b.build_type), json_quote(command_line), json_quote(started),
      json_quote(host), extra, wall_time_s);
}

}  // namespace we::cli
