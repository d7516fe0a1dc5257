// No plant, transcription method or controller name is written as a string
// literal in lib/ outside its own files and its registry (issue 18): what
// exists is known from the registries, not from string comparisons. The
// source tree is read through NMPC_SIM_SOURCE_DIR; the string literals are
// found by a small C++ lexer (comments, character literals and raw strings
// are skipped or read as such), and a literal counts when its whole text is
// the name. The same spelling may serve another concept; those uses are
// listed below with their file, count and reason, and a count that no longer
// matches fails too, so the list stays exact.
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "nmpc_sim/models/equations_plant.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/scenario/controller_registry.h"

namespace {

namespace fs = std::filesystem;

// The string literals of C++ source `s`, in order.
std::vector<std::string> StringLiterals(const std::string& s) {
  std::vector<std::string> out;
  const std::size_t n = s.size();
  std::size_t i = 0;
  const auto ident = [&](std::size_t k) {
    return k < n && (std::isalnum(static_cast<unsigned char>(s[k])) || s[k] == '_');
  };
  while (i < n) {
    if (s.compare(i, 2, "//") == 0) {
      i = s.find('\n', i);
      if (i == std::string::npos) break;
    } else if (s.compare(i, 2, "/*") == 0) {
      i = s.find("*/", i + 2);
      if (i == std::string::npos) break;
      i += 2;
    } else if (s.compare(i, 2, "R\"") == 0 && (i == 0 || !ident(i - 1))) {
      const std::size_t open = s.find('(', i);
      const std::string close = ")" + s.substr(i + 2, open - i - 2) + "\"";
      const std::size_t end = s.find(close, open);
      if (open == std::string::npos || end == std::string::npos) break;
      out.push_back(s.substr(open + 1, end - open - 1));
      i = end + close.size();
    } else if (s[i] == '"') {
      std::string lit;
      std::size_t j = i + 1;
      for (; j < n && s[j] != '"'; ++j) {
        if (s[j] == '\\' && j + 1 < n) lit += s[j++];
        lit += s[j];
      }
      out.push_back(lit);
      i = j + 1;
    } else if (s[i] == '\'' && (i == 0 || !ident(i - 1))) {  // not a digit separator
      std::size_t j = i + 1;
      while (j < n && s[j] != '\'') j += s[j] == '\\' ? 2 : 1;
      i = j + 1;
    } else {
      ++i;
    }
  }
  return out;
}

struct Allowed {
  const char* name;
  const char* file;  // relative to lib/nmpc_sim
  int count;
  const char* reason;
};

// Uses of a name's spelling by another concept (or, for the controllers, the
// dispatch their registry replaces), per file, with their exact count.
const std::vector<Allowed> kAllowed = {
    {"equations", "scenario/scenario_serialize.h", 1, "the key plant.equations"},
    {"equations", "scenario/scenario_validate.cc", 1,
     "the keys of plant (the equations plant's keys)"},
    {"constant", "scenario/scenario_serialize.h", 6,
     "reference type, trajopt guess type and disturbance kind: choice lists and their variants"},
    {"constant", "scenario/scenario_validate.cc", 2, "reference type and trajopt guess type"},
    {"constant", "runner/scenario_objects.cc", 2, "disturbance kind and reference type"},
    {"constant", "runner/run_trajopt.cc", 1, "trajopt guess type"},
    {"open_loop", "runner/run_trajopt.cc", 4, "the open-loop replay's summary key"},
    {"open_loop", "scenario/scenario_serialize.h", 1, "the key replay.open_loop"},
    {"lqr", "scenario/scenario_serialize.h", 1, "the key replay.lqr (the trajopt replay's LQR)"},
};

// The files a name may appear in freely: its own and its registry's.
std::set<std::string> OwnFiles(const std::string& kind, const std::string& name) {
  if (kind == "plant" && name == nmpc::EquationsPlant::kTypeName)
    return {"models/equations_plant.h", "models/equations_plant.cc", "models/plant_registry.h",
            "models/plant_registry.cc"};
  if (kind == "plant")
    return {"models/" + name + ".h", "models/plant_registry.h", "models/plant_registry.cc"};
  if (kind == "method")
    return {"ocp/" + name + ".h", "ocp/" + name + ".cc", "ocp/transcription_registry.h",
            "ocp/transcription_registry.cc"};
  return {"controllers/" + name + "_controller.h",   "controllers/" + name + "_controller.cc",
          "runner/controllers/" + name + "_entry.h", "runner/controllers/" + name + "_entry.cc",
          "scenario/controller_registry.h",          "scenario/controller_registry.cc"};
}

}  // namespace

TEST_CASE(
    "no plant, method or controller name is a string literal in lib/ outside its files "
    "and registry",
    "[registry]") {
  const fs::path lib = fs::path(NMPC_SIM_SOURCE_DIR) / "lib" / "nmpc_sim";
  std::map<std::string, std::vector<std::string>> literals;  // file -> literals
  for (const auto& entry : fs::recursive_directory_iterator(lib)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".h" && ext != ".cc") continue;
    std::ifstream in(entry.path());
    std::stringstream ss;
    ss << in.rdbuf();
    literals[fs::relative(entry.path(), lib).generic_string()] = StringLiterals(ss.str());
  }
  REQUIRE(literals.size() > 50);

  std::vector<std::pair<std::string, std::string>> names;  // kind, name
  for (const std::string& p : nmpc::ScenarioPlantTypes()) names.emplace_back("plant", p);
  for (const std::string& m : nmpc::TranscriptionMethodNames()) names.emplace_back("method", m);
  for (const std::string& c : nmpc::ControllerTypeNames()) names.emplace_back("controller", c);
  REQUIRE(names.size() == 5 + 3 + 5);

  std::map<std::pair<std::string, std::string>, int> allowed;  // (name, file) -> count
  for (const Allowed& a : kAllowed) allowed[{a.name, a.file}] += a.count;
  std::map<std::pair<std::string, std::string>, int> found;
  for (const auto& [kind, name] : names) {
    const std::set<std::string> own = OwnFiles(kind, name);
    bool in_own = false;
    for (const auto& [file, lits] : literals) {
      const int count = static_cast<int>(std::count(lits.begin(), lits.end(), name));
      if (own.count(file)) {
        in_own = in_own || count > 0;
      } else if (count > 0) {
        found[{name, file}] += count;
      }
    }
    INFO(kind << " " << name);
    CHECK(in_own);  // the name is written somewhere: in its own files
  }
  for (const auto& [key, count] : found) {
    INFO("\"" << key.first << "\" in lib/nmpc_sim/" << key.second << ": " << count
              << " literal(s), allowed " << allowed[key]);
    CHECK(count == allowed[key]);
  }
  for (const auto& [key, count] : allowed) {
    INFO("allowed \"" << key.first << "\" in lib/nmpc_sim/" << key.second << " " << count
                      << " time(s): found " << found[key]);
    CHECK(found[key] == count);  // a stale entry fails, so the list stays exact
  }
}

TEST_CASE("the names test's lexer reads literals, not comments", "[registry]") {
  const std::vector<std::string> lits = StringLiterals(
      "// \"in_a_comment\"\n/* \"block\" */ f(\"a\", 'x', '\"', 1'000, \"b\\\"c\", "
      "R\"d(raw\")d\");");
  CHECK(lits == std::vector<std::string>{"a", "b\\\"c", "raw\""});
}
