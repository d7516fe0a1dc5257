#include "nmpc_sim/io/atomic_output.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

namespace nmpc {
namespace fs = std::filesystem;

AtomicOutputDirectory::AtomicOutputDirectory(std::string target, bool force)
    : target_(std::move(target)), force_(force) {
  if (target_.empty() || target_ == "-")
    throw std::runtime_error("output directory '" + target_ +
                             "' is not allowed: results are files in a directory (give -o DIR)");
  fs::path t = fs::path(target_).lexically_normal();
  if (t.filename().empty()) t = t.parent_path();
  // The target must name a folder of its own: never ".", "..", or "/",
  // which would put the staging folder and the replacement outside it.
  if (t.empty() || t.filename().empty() || t.filename() == "." || t.filename() == ".." ||
      t == t.root_path())
    throw std::runtime_error("output directory '" + target_ +
                             "' is not allowed: name a results folder (e.g. -o results/run1)");
  std::error_code ec;
  if (fs::exists(t, ec)) {
    if (!fs::is_directory(t, ec))
      throw std::runtime_error("output path '" + t.string() + "' exists and is not a directory");
    if (!fs::is_empty(t, ec)) {
      if (!force_)
        throw std::runtime_error("output directory '" + t.string() +
                                 "' exists and is not empty (use --force to replace it)");
      // --force replaces the folder as a whole: only a previous results
      // folder, and never one that holds the working directory.
      const fs::path abs_t = fs::weakly_canonical(t, ec);
      const fs::path cwd = fs::current_path(ec);
      const auto [mismatch, unused] =
          std::mismatch(abs_t.begin(), abs_t.end(), cwd.begin(), cwd.end());
      (void)unused;
      if (!abs_t.empty() && mismatch == abs_t.end())
        throw std::runtime_error("output directory '" + t.string() +
                                 "' contains the working directory; --force will not replace it");
      if (!fs::exists(t / "summary.json", ec))
        throw std::runtime_error("output directory '" + t.string() +
                                 "' is not a previous results folder (no summary.json); --force "
                                 "replaces only results folders: remove it yourself or choose "
                                 "another -o");
    }
  }
  const fs::path parent = t.has_parent_path() ? t.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create '" + parent.string() + "': " + ec.message());
  staging_ = (parent / ("." + t.filename().string() + ".staging-" + std::to_string(::getpid()))).string();
  fs::remove_all(staging_, ec);
  fs::create_directory(staging_, ec);
  if (ec) throw std::runtime_error("cannot create '" + staging_ + "': " + ec.message());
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
  if (fs::exists(target_, ec)) {
    // Replace as a whole: move the old folder aside, move the new one in.
    const std::string old = staging_ + ".old";
    fs::remove_all(old, ec);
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
