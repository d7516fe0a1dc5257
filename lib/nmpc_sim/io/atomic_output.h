#pragma once
// Atomic result directories and files.
//
// A run writes every file into a fresh staging folder beside the target
// (".<name>.staging-<pid>") and, only when all files are complete, renames it
// into place. An existing non-empty target is refused unless `force`, in
// which case it is replaced as a whole -- but only if it is a previous
// results folder (it holds summary.json) and does not contain the working
// directory. "-", ".", ".." and "/" are refused as targets. A failed or
// interrupted run leaves no half-written file in the target.

#include <string>

namespace nmpc {

class AtomicOutputDirectory {
 public:
  /// Throws std::runtime_error if `target` exists, is not empty, and !force
  /// (or force but it is not a results folder or holds the working
  /// directory), or if the staging folder cannot be created.
  AtomicOutputDirectory(std::string target, bool force);
  ~AtomicOutputDirectory();  ///< removes the staging folder if not committed
  AtomicOutputDirectory(const AtomicOutputDirectory&) = delete;
  AtomicOutputDirectory& operator=(const AtomicOutputDirectory&) = delete;

  /// Writes `name` (a plain file name, no folders) with `contents`.
  void WriteFile(const std::string& name, const std::string& contents);
  /// Moves the staging folder into place.
  void Commit();
  const std::string& target() const { return target_; }

 private:
  std::string target_;
  std::string staging_;
  bool force_;
  bool committed_ = false;
};

}  // namespace nmpc
