#pragma once
// Helpers the end-to-end tests share: running the nmpc-sim binary, a fresh
// per-process temporary folder, reading a file's text and a results CSV.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace nmpc_test {

namespace fs = std::filesystem;

/// Runs `nmpc-sim ARGS` (output discarded); its exit code, -1 if it did not exit.
inline int RunBinary(const std::string& args) {
  const std::string cmd = std::string(NMPC_SIM_BINARY) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// What a run of the binary printed and how it ended.
struct CliOutcome {
  int exit_code = -1;  ///< -1: it did not exit (killed by a signal)
  std::string output;  ///< stdout + stderr
};

/// Runs `PREFIX nmpc-sim ARGS` (PREFIX e.g. "timeout 60 " or "VAR=value "),
/// capturing stdout and stderr through a per-process log file.
inline CliOutcome RunBinaryCaptured(const std::string& args, const std::string& prefix = "") {
  const std::string log =
      (std::filesystem::temp_directory_path() / ("nmpc_sim_cli_log_" + std::to_string(::getpid())))
          .string();
  const std::string cmd =
      prefix + std::string(NMPC_SIM_BINARY) + " " + args + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  CliOutcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  o.output = ss.str();
  std::filesystem::remove(log);
  return o;
}

/// <tmp>/<prefix><name>_<pid>, removed if it exists (not created). Per
/// process: other checkouts may run the suite at the same time.
inline fs::path FreshDir(const std::string& prefix, const std::string& name) {
  const fs::path p = fs::temp_directory_path() / (prefix + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

inline std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A results CSV: the header's names and every row's numbers.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  /// The column named `name`, -1 if there is none.
  int column(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
  /// The column named `name`; the test fails if there is none.
  int Column(const std::string& name) const {
    const int i = column(name);
    if (i < 0) FAIL("no column " << name);
    return i;
  }
};

/// The test fails if the file cannot be opened.
inline Csv ReadCsv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  REQUIRE(in);
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) csv.header.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> row;
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    csv.rows.push_back(row);
  }
  return csv;
}

}  // namespace nmpc_test
