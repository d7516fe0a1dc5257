#pragma once
// Atomic result directories and files, and the rule for replacing one.
//
// A command writes every file into a fresh staging folder beside the target
// (".<name>.staging-<host>-<pid>") and, only when all files are complete, renames it
// into place. An existing non-empty target is refused unless `force`, in
// which case it is replaced as a whole -- but only if nmpc-sim wrote it (it
// holds the marker file of its kind, a JSON object with that kind's keys:
// summary.json for a run, sweep.json for a sweep) and it is none of: a
// symbolic link, `/`, the working directory or a folder holding it, the home
// directory or a folder holding it (compared as canonical paths, so a
// symbolic link or `..` cannot disguise them). "-", ".", ".." and "/" are
// refused as targets, and so is a path with a control character. A failed,
// refused or interrupted command leaves the target as it was: the old folder
// is moved aside and deleted only after the new one is complete. A staging
// folder left by a command that was killed (on this host; its process no
// longer exists) is removed by the next command for the same target, and
// previous results that a killed replacement had moved aside are moved back,
// never deleted.

#include <string>
#include <vector>

namespace nmpc {

/// What marks a folder nmpc-sim wrote: a file of it that holds a JSON object
/// with every one of `keys` at its top level.
struct OutputMarker {
  std::string file;               ///< e.g. "summary.json"
  std::vector<std::string> keys;  ///< e.g. {"nmpc_sim_version", "status"}
  std::string kind;               ///< in messages: "results folder", "sweep directory"
};
OutputMarker ResultsMarker();  ///< a `run` or `trajopt` results folder
OutputMarker SweepMarker();    ///< a `sweep` directory

/// Empty if `dir` holds `marker` (the file parses and has every key), else why not.
std::string MarkerProblem(const std::string& dir, const OutputMarker& marker);

/// Throws std::runtime_error saying why when `--force` must not replace the
/// existing folder `dir` (see the rule above); returns if it may.
void CheckReplaceable(const std::string& dir, const OutputMarker& marker);

class AtomicOutputDirectory {
 public:
  /// Throws std::runtime_error if `target` is not allowed, or exists, is not
  /// empty, and !force (or force but CheckReplaceable refuses), or if the
  /// staging folder cannot be created.
  AtomicOutputDirectory(std::string target, bool force, OutputMarker marker = ResultsMarker());
  ~AtomicOutputDirectory();  ///< removes the staging folder if not committed
  AtomicOutputDirectory(const AtomicOutputDirectory&) = delete;
  AtomicOutputDirectory& operator=(const AtomicOutputDirectory&) = delete;

  /// Writes `name` (a plain file name, no folders) with `contents`.
  void WriteFile(const std::string& name, const std::string& contents);
  /// Moves the staging folder into place (checking the target again: a
  /// folder that appeared meanwhile is replaced only under the same rule).
  void Commit();
  /// Leaves the staging folder in place (the destructor will not remove it):
  /// for results too costly to lose when Commit fails.
  void Keep() { committed_ = true; }
  const std::string& target() const { return target_; }
  /// The staging folder, for writers that need sub-folders (a sweep's points).
  const std::string& staging() const { return staging_; }

 private:
  std::string target_;
  std::string staging_;
  bool force_;
  OutputMarker marker_;
  bool committed_ = false;
};

}  // namespace nmpc
