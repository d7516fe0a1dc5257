#include "nmpc_sim/io/atomic_output.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <dirent.h>
#include <pwd.h>
#include <signal.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

namespace nmpc {
namespace fs = std::filesystem;

namespace {

// True if `a` is `b` or one of its ancestors (both canonical).
bool IsSameOrAncestor(const fs::path& a, const fs::path& b) {
  if (a.empty() || b.empty()) return false;
  return std::mismatch(a.begin(), a.end(), b.begin(), b.end()).first == a.end();
}

// This host's name, as staging folders carry it (a folder shared over NFS
// may hold the staging folder of a live run on another host, whose process
// id means nothing here).
std::string HostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return "localhost";
  std::string out(name);
  for (char& c : out)
    if (c == '/' || static_cast<unsigned char>(c) < 0x20) c = '_';
  return out;
}

// A run killed by a signal (or by an abort inside the linear solver) cannot
// remove its staging folder ".<name>.staging-<host>-<pid>". The next run for
// the same target, on the same host, removes those whose process no longer
// exists. The ".old" folder of a replacement that died half-way holds the
// previous results: if the target is missing it is moved back, never
// deleted; only when the target exists (the replacement had committed) is
// it removed.
void RemoveStaleStaging(const fs::path& parent, const std::string& name) {
  const std::string prefix = "." + name + ".staging-" + HostName() + "-";
  const fs::path target = parent / name;
  std::vector<fs::path> stale, stale_old;
  // The entries' names straight from readdir: the parent may be a busy
  // folder (/tmp: thousands of entries), and a directory_iterator builds a
  // path object for every one of them.
  DIR* dir = ::opendir(parent.c_str());
  if (!dir) return;
  while (const dirent* entry = ::readdir(dir)) {
    const char* file = entry->d_name;
    if (std::strncmp(file, prefix.c_str(), prefix.size()) != 0) continue;
    std::string rest = file + prefix.size();
    const bool old = rest.size() > 4 && rest.compare(rest.size() - 4, 4, ".old") == 0;
    if (old) rest.resize(rest.size() - 4);
    if (rest.empty() || rest.size() > 9 ||
        rest.find_first_not_of("0123456789") != std::string::npos)
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(rest));
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    const fs::path path = parent / file;
    std::error_code ignored;
    if (!fs::is_directory(fs::symlink_status(path, ignored))) continue;
    (old ? stale_old : stale).push_back(path);
  }
  ::closedir(dir);
  std::error_code ignored;
  for (const auto& p : stale_old) {
    if (!fs::exists(target, ignored)) fs::rename(p, target, ignored);  // the user's results back
    else fs::remove_all(p, ignored);
  }
  for (const auto& p : stale) fs::remove_all(p, ignored);
}

}  // namespace

OutputMarker ResultsMarker() {
  return {"summary.json", {"nmpc_sim_version", "status"}, "results folder"};
}

OutputMarker SweepMarker() {
  return {"sweep.json", {"scenario", "grids", "points"}, "sweep directory"};
}

std::string MarkerProblem(const std::string& dir, const OutputMarker& marker) {
  const fs::path file = fs::path(dir) / marker.file;
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(file, ec))) return "no " + marker.file;
  if (fs::file_size(file, ec) > (256u << 20))  // nmpc-sim's are far smaller
    return marker.file + " is not one nmpc-sim wrote (larger than 256 MiB)";
  std::ifstream in(file, std::ios::binary);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return marker.file + " is not one nmpc-sim wrote (not a JSON object)";
  for (const auto& key : marker.keys)
    if (!j.contains(key))
      return marker.file + " is not one nmpc-sim wrote (it has no '" + key + "')";
  return {};
}

void CheckReplaceable(const std::string& dir, const OutputMarker& marker) {
  std::error_code ec;
  const std::string quoted = "'" + dir + "'";
  if (fs::is_symlink(fs::symlink_status(dir, ec)))
    throw std::runtime_error(quoted + " is a symbolic link; --force replaces only a " +
                             marker.kind +
                             " itself: remove the link yourself or choose another -o");
  const fs::path target = fs::canonical(dir, ec);
  if (ec) throw std::runtime_error("cannot resolve " + quoted + ": " + ec.message());
  if (target == target.root_path())
    throw std::runtime_error(quoted + " is the root directory; --force will not replace it");
  const fs::path cwd = fs::canonical(fs::current_path(ec), ec);
  if (!ec && IsSameOrAncestor(target, cwd))
    throw std::runtime_error(quoted + (target == cwd ? " is" : " contains") +
                             " the working directory; --force will not replace it");
  const char* home = std::getenv("HOME");
  if (!home || !*home) {  // no $HOME: the account's home directory
    const passwd* pw = ::getpwuid(::getuid());
    home = pw ? pw->pw_dir : nullptr;
  }
  if (home && *home) {
    const fs::path h = fs::canonical(home, ec);
    if (!ec && IsSameOrAncestor(target, h))
      throw std::runtime_error(quoted + (target == h ? " is" : " contains") +
                               " the home directory; --force will not replace it");
  }
  const std::string problem = MarkerProblem(target.string(), marker);
  if (!problem.empty())
    throw std::runtime_error(quoted + " is not a previous " + marker.kind + " (" + problem +
                             "); --force replaces only a " + marker.kind +
                             " that nmpc-sim wrote: remove it yourself or choose another -o");
}

AtomicOutputDirectory::AtomicOutputDirectory(std::string target, bool force, OutputMarker marker)
    : target_(std::move(target)), force_(force), marker_(std::move(marker)) {
  if (target_.empty() || target_ == "-")
    throw std::runtime_error("output directory '" + target_ +
                             "' is not allowed: results are files in a directory (give -o DIR)");
  if (std::any_of(target_.begin(), target_.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    throw std::runtime_error(
        "output directory is not allowed: its name holds a control character "
        "(a newline?)");
  fs::path t = fs::path(target_).lexically_normal();
  if (t.filename().empty()) t = t.parent_path();
  // The target must name a folder of its own: never ".", "..", or "/",
  // which would put the staging folder and the replacement outside it.
  if (t.empty() || t.filename().empty() || t.filename() == "." || t.filename() == ".." ||
      t == t.root_path())
    throw std::runtime_error("output directory '" + target_ +
                             "' is not allowed: name a results folder (e.g. -o results/run1)");
  // First, what killed runs left (it may move previous results back into
  // place, which the checks below then see).
  RemoveStaleStaging(t.has_parent_path() ? t.parent_path() : fs::path("."), t.filename().string());
  std::error_code ec;
  if (fs::exists(fs::symlink_status(t, ec))) {
    // Replacing a link would move the link itself aside and delete it.
    if (fs::is_symlink(fs::symlink_status(t, ec)))
      throw std::runtime_error("output directory '" + t.string() +
                               "' is a symbolic link; name the folder itself or choose another -o");
    if (!fs::is_directory(t, ec))
      throw std::runtime_error("output path '" + t.string() + "' exists and is not a directory");
    if (!fs::is_empty(t, ec)) {
      if (!force_)
        throw std::runtime_error("output directory '" + t.string() +
                                 "' exists and is not empty (use --force to replace it)");
      CheckReplaceable(t.string(), marker_);
    }
  }
  const fs::path parent = t.has_parent_path() ? t.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create '" + parent.string() + "': " + ec.message());
  // A fresh name: never delete something that happens to be there already.
  const std::string base = (parent / ("." + t.filename().string() + ".staging-" + HostName() + "-" +
                                      std::to_string(::getpid())))
                               .string();
  for (int n = 0; staging_.empty(); ++n) {
    const std::string candidate = n == 0 ? base : base + "-" + std::to_string(n);
    if (fs::create_directory(candidate, ec)) staging_ = candidate;
    else if (ec || n > 100)
      throw std::runtime_error("cannot create '" + candidate +
                               "': " + (ec ? ec.message() : std::string("it exists")));
  }
  target_ = t.string();
}

AtomicOutputDirectory::~AtomicOutputDirectory() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void AtomicOutputDirectory::WriteFile(const std::string& name, const std::string& contents) {
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
    throw std::logic_error("WriteFile: '" + name + "' is not a plain file name");
  const fs::path path = fs::path(staging_) / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << contents;
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

void AtomicOutputDirectory::Commit() {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(target_, ec))) {
    // It may have appeared or filled since the constructor checked it.
    const fs::file_status st = fs::symlink_status(target_, ec);
    if (!fs::is_directory(st))
      throw std::runtime_error("output path '" + target_ +
                               "' appeared meanwhile and is not a directory; nothing replaced");
    if (!fs::is_empty(target_, ec)) {
      if (!force_)
        throw std::runtime_error(
            "output directory '" + target_ +
            "' appeared meanwhile and is not empty (use --force to replace it)");
      CheckReplaceable(target_, marker_);
    }
    // Replace as a whole: move the old folder aside, move the new one in.
    const std::string old = staging_ + ".old";
    fs::rename(target_, old, ec);
    if (ec) throw std::runtime_error("cannot replace '" + target_ + "': " + ec.message());
    fs::rename(staging_, target_, ec);
    if (ec) {
      std::error_code ignored;
      fs::rename(old, target_, ignored);
      throw std::runtime_error("cannot move results into '" + target_ + "': " + ec.message());
    }
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_, target_, ec);
    if (ec) throw std::runtime_error("cannot move results into '" + target_ + "': " + ec.message());
  }
  committed_ = true;
}

}  // namespace nmpc
