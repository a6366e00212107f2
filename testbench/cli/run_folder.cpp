// Staging and atomic replacement of run folders, the checks that keep -o from replacing what is not
// ours, and the manifest written into each.
#include "testbench/cli/run_folder.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <pwd.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "model/config/quoting.hpp"
#include "testbench/cli/build_info.hpp"

namespace we::cli {
namespace fs = std::filesystem;

namespace {

// A path as a message shows it: one line whatever it holds (config::shown).
std::string shown(const fs::path& p) { return config::shown(p.string(), config::kShownPath); }

[[noreturn]] void refuse(const fs::path& p, const std::string& why) {
  throw OutputRefused(fmt::format("-o {}: {}", shown(p), why));
}

const char* kind_of(fs::file_type t) {
  switch (t) {
    case fs::file_type::regular:
      return "a file";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::fifo:
      return "a FIFO";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a folder";
  }
}

fs::path home_folder() {
  if (const char* h = std::getenv("HOME"); h && *h) return h;
  if (const passwd* pw = ::getpwuid(::getuid()); pw && pw->pw_dir) return pw->pw_dir;
  return {};
}

bool same_or_inside(const fs::path& inner, const fs::path& outer) {
  auto o = outer.begin();
  for (auto i = inner.begin(); o != outer.end(); ++i, ++o)
    if (i == inner.end() || *i != *o) return false;
  return true;
}

// Why the folder at `p` (not a symlink) may not be replaced, or empty when it may: ours, or empty;
// never home, the root, or one holding the current folder.
std::string folder_problem(const fs::path& p) {
  std::error_code ec;
  const fs::path real = fs::canonical(p, ec);
  if (ec) return "cannot be read: " + ec.message();
  if (real == real.root_path()) return "is the root folder";
  if (const fs::path home = home_folder(); !home.empty() && fs::equivalent(real, home, ec))
    return "is the home folder; expected a folder of its own for the results, e.g. " + shown(real / "results");
  if (const fs::path cwd = fs::current_path(ec); !ec && same_or_inside(cwd, real))
    return "holds the current folder; expected a folder beside or below it";
  if (fs::is_empty(real, ec) || is_our_output(real)) return {};
  return "is a folder that warpengine-sim did not write (no manifest.json of ours in it); refusing to replace it: "
         "choose a new path, or remove it yourself";
}

void check_folder(const fs::path& p) {
  if (const std::string why = folder_problem(p); !why.empty()) refuse(p, why);
}

std::string slurp_small(const fs::path& p, std::size_t max = 4096) {
  std::error_code ec;
  if (fs::symlink_status(p, ec).type() != fs::file_type::regular) return {};
  std::ifstream in(p, std::ios::binary);
  std::string s(max, '\0');
  in.read(s.data(), static_cast<std::streamsize>(max));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

std::string process_start(pid_t pid) {
  // /proc/PID/stat: field 22 is the start time in clock ticks since boot; the command name
  // (field 2, in parentheses) may hold spaces, so count from its closing parenthesis.
  const std::string stat = slurp_small(fmt::format("/proc/{}/stat", pid));
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return {};
  std::istringstream in(stat.substr(close + 1));
  std::string field;
  for (int i = 3; i <= 22 && in >> field; ++i) {
  }
  return field;
}

// Who staged a folder: host, boot and the process (its pid and start time, so a reused pid is
// not taken for the run). Written beside the staging folder, so it outlives the folder's rename.
std::string owner_line(pid_t pid) {
  char host[256] = "unknown";
  ::gethostname(host, sizeof host - 1);
  return fmt::format("warpengine-sim staging host={} boot={} pid={} start={}", host,
                     first_line(slurp_small("/proc/sys/kernel/random/boot_id")), pid, process_start(pid));
}

// A staging folder whose owner file says it was this host's, and whose process is gone.
bool abandoned(const fs::path& owner_file, pid_t pid) {
  const std::string was = first_line(slurp_small(owner_file));
  if (was.rfind("warpengine-sim staging host=", 0) != 0) return false;
  const std::string now = owner_line(pid);
  const auto host_of = [](const std::string& l) { return l.substr(0, l.find(' ', 28)); };
  if (host_of(was) != host_of(now)) return false;  // another machine's (a shared file system): cannot tell
  return was != now;  // its process has ended, or the pid now belongs to another process or boot
}

void remove_abandoned_staging(const fs::path& parent) {
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto at = name.rfind(".partial-");
    if (at == std::string::npos || at == 0) continue;
    const std::string digits = name.substr(at + 9);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const auto pid = static_cast<pid_t>(std::stol(digits));
    const fs::path owner = it->path().string() + ".owner";
    if (pid == ::getpid() || !abandoned(owner, pid)) continue;
    std::error_code rm;
    if (fs::symlink_status(it->path(), rm).type() == fs::file_type::directory) fs::remove_all(it->path(), rm);
    if (!rm) fs::remove(owner, rm);
  }
}

// The staging folder and target of the RunFolder alive, for the signal handler.
char g_staging[4096];
char g_target[4096];
volatile std::sig_atomic_t g_registered = 0;

void copy_bounded(char* to, const std::string& from) {
  const std::size_t n = std::min(from.size(), sizeof g_staging - 1);
  std::memcpy(to, from.data(), n);
  to[n] = '\0';
}

// Removes `name` under the folder `parent`, recursively, with system calls only (no allocation):
// one buffer a depth, the depth bounded (a staging folder is a few levels deep). Passes again when
// another thread wrote into a folder while it was being emptied.
void remove_tree_at(int parent, const char* name, int depth) {
  static char buffers[8][4096];
  if (::unlinkat(parent, name, 0) == 0 || errno == ENOENT || depth >= 8) return;
  for (int pass = 0; pass < 4; ++pass) {
    const int fd = ::openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return;
    for (long n; (n = ::getdents64(fd, buffers[depth], sizeof buffers[depth])) > 0;) {
      for (long off = 0; off < n;) {
        const auto* d = reinterpret_cast<const dirent64*>(buffers[depth] + off);
        off += d->d_reclen;
        if (std::strcmp(d->d_name, ".") != 0 && std::strcmp(d->d_name, "..") != 0)
          remove_tree_at(fd, d->d_name, depth + 1);
      }
    }
    ::close(fd);
    if (::unlinkat(parent, name, AT_REMOVEDIR) == 0 || errno == ENOENT) return;
  }
}

}  // namespace

bool is_our_output(const fs::path& dir) {
  return slurp_small(dir / "manifest.json").find("\"program\": \"warpengine-sim\"") != std::string::npos;
}

fs::path checked_output(const std::string& out) {
  if (out.empty()) throw OutputRefused("-o '': expected a folder path");
  std::error_code ec;
  fs::path p = fs::absolute(out, ec).lexically_normal();
  if (ec) refuse(out, ec.message());
  if (p.filename().empty()) p = p.parent_path();
  if (p == p.root_path()) refuse(p, "is the root folder");
  const auto st = fs::symlink_status(p, ec);
  if (st.type() == fs::file_type::symlink) {
    const fs::path to = fs::read_symlink(p, ec);
    if (!fs::exists(p, ec)) refuse(p, "is a dangling symlink (to " + shown(to) + ")");
    const fs::path real = fs::canonical(p, ec);
    if (fs::status(real, ec).type() != fs::file_type::directory)
      refuse(p, fmt::format("is a symlink to {} ({}), not to an output folder of warpengine-sim", shown(to),
                            kind_of(fs::status(real, ec).type())));
    if (const std::string why = folder_problem(real); !why.empty())
      refuse(p, fmt::format("is a symlink to {}, which {}", shown(real), why));  // named as typed, then where it leads
    return real;  // written through the link, which stays
  }
  if (st.type() == fs::file_type::directory) {
    check_folder(p);
    return p;
  }
  if (fs::exists(st))
    refuse(p, fmt::format("is {}, not an output folder of warpengine-sim; refusing to replace it", kind_of(st.type())));
  // Free: its nearest existing ancestor must be a folder (the rest is made).
  for (fs::path a = p.parent_path();; a = a.parent_path()) {
    const auto t = fs::status(a, ec).type();
    if (t == fs::file_type::directory) break;
    if (t != fs::file_type::not_found)
      refuse(p, fmt::format("its parent {} is {}, not a folder", shown(a), kind_of(t)));
    if (a == a.root_path()) break;
  }
  return p;
}

RunFolder::RunFolder(const std::string& out) : target_(checked_output(out)) {
  staging_ = target_;
  staging_ += fmt::format(".partial-{}", ::getpid());
  std::error_code ec;
  fs::create_directories(target_.parent_path(), ec);
  if (ec) refuse(target_, fmt::format("cannot create its parent folder: {}", ec.message()));
  remove_abandoned_staging(target_.parent_path());
  const fs::path owner = staging_.string() + ".owner";
  {
    std::ofstream o(owner, std::ios::trunc);
    o << owner_line(::getpid()) << '\n';
    if (!o) refuse(target_, fmt::format("cannot write in {}: {}", shown(target_.parent_path()), std::strerror(errno)));
  }
  if (!fs::create_directory(staging_, ec) || ec) {
    fs::remove(owner, ec);
    refuse(target_, fmt::format("cannot create {}: {}", shown(staging_), ec ? ec.message() : "it exists"));
  }
  copy_bounded(g_staging, staging_.string());
  copy_bounded(g_target, target_.string());
  g_registered = 1;
}

RunFolder::~RunFolder() {
  g_registered = 0;
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
  fs::remove(staging_.string() + ".owner", ec);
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
  if (!is_our_output(staging_)) throw std::logic_error("RunFolder::commit: manifest.json not written");
  // The path is checked again: something may have been put there while the run went on.
  std::error_code ec;
  const auto st = fs::symlink_status(target_, ec);
  const bool had_old = fs::exists(st);
  if (had_old && st.type() != fs::file_type::directory) checked_output(target_.string());
  if (had_old) check_folder(target_);
  // Swapped in one step, so the earlier folder or the new one stands there at every instant; the
  // earlier one, now under the staging name, is removed after (or by the next run, if killed).
  const int flags = had_old ? RENAME_EXCHANGE : RENAME_NOREPLACE;
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), flags) != 0)
    throw std::runtime_error(
        fmt::format("{}: cannot move results into place: {}", shown(target_), std::strerror(errno)));
  committed_ = true;
  if (had_old) fs::remove_all(staging_, ec);
  return target_;
}

const char* remove_staging_in_signal_handler() {
  if (!g_registered) return nullptr;
  g_registered = 0;
  remove_tree_at(AT_FDCWD, g_staging, 0);
  const std::size_t n = std::strlen(g_staging);
  if (n + 7 < sizeof g_staging) {
    std::memcpy(g_staging + n, ".owner", 7);
    ::unlink(g_staging);
  }
  return g_target;
}

const fs::path& finish(RunFolder& folder, const std::string& command_line, std::chrono::steady_clock::time_point start,
                       const nlohmann::ordered_json& manifest_extra) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  folder.write("manifest.json", manifest_json(command_line, wall, manifest_extra));
  return folder.commit();
}

const fs::path& finish(RunFolder& folder, const config::Config& cfg, const std::string& command_line,
                       std::chrono::steady_clock::time_point start, const nlohmann::ordered_json& manifest_extra) {
  folder.write("config.yaml", cfg.to_yaml());
  return finish(folder, command_line, start, manifest_extra);
}

std::string json_text(const nlohmann::ordered_json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

const std::string& sim_hash() {
  static const std::string hash = [] {
    std::ifstream in("/proc/self/exe", std::ios::binary);
    if (!in) return std::string("unknown");
    std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64
    std::vector<char> buf(1 << 20);
    while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0)
      for (std::streamsize i = 0; i < in.gcount(); ++i) h = (h ^ static_cast<unsigned char>(buf[i])) * 1099511628211ull;
    return fmt::format("{:016x}", h);
  }();
  return hash;
}

nlohmann::ordered_json build_json() {
  const auto& b = build_info();
  return {{"program", "warpengine-sim"},          {"version", b.version},
          {"git_revision", b.git_revision},       {"sim_hash", sim_hash()},
          {"systemc_version", b.systemc_version}, {"compiler", b.compiler},
          {"cxx_standard", b.cxx_standard},       {"build_type", b.build_type}};
}

std::string manifest_json(const std::string& command_line, double wall_time_s, const nlohmann::ordered_json& extra) {
  const std::time_t now = std::time(nullptr);
  char started[32];
  std::strftime(started, sizeof started, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  char host[256] = "unknown";
  ::gethostname(host, sizeof host - 1);
  nlohmann::ordered_json j = build_json();
  j["command_line"] = command_line;
  j["finished_utc"] = started;
  j["host"] = host;
  for (const auto& [key, value] : extra.items()) j[key] = value;
  j["wall_time_s"] = std::round(wall_time_s * 1e3) / 1e3;  // ms
  return json_text(j);
}

}  // namespace we::cli
