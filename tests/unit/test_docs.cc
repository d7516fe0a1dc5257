// docs/scenarios.md stays in step with the parser: its key tables are the
// parser's own description, every key the parser accepts is listed, and every
// example in it validates.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/scenario/scenario_io.h"

namespace {
std::string ReadDoc() {
  std::ifstream in(std::filesystem::path(NMPC_SIM_SOURCE_DIR) / "docs/scenarios.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("docs/scenarios.md lists exactly the keys the parser accepts", "[docs]") {
  const std::string doc = ReadDoc();
  const std::string begin = "<!-- keys:begin -->\n", end = "<!-- keys:end -->";
  const auto b = doc.find(begin), e = doc.find(end);
  REQUIRE(b != std::string::npos);
  REQUIRE(e != std::string::npos);
  INFO("regenerate with scripts/update_docs.sh");
  CHECK(doc.substr(b + begin.size(), e - b - begin.size()) == nmpc::ScenarioKeysMarkdown());
  for (const auto& key : nmpc::DescribeScenarioKeys()) {
    if (key.type == "map") continue;
    const std::string path = key.path.substr(0, key.path.find(" (when "));
    CHECK(doc.find("`" + path + "`") != std::string::npos);
  }
}

TEST_CASE("every example in docs/scenarios.md validates", "[docs]") {
  const std::string doc = ReadDoc();
  int examples = 0;
  for (size_t pos = doc.find("```yaml\n"); pos != std::string::npos;
       pos = doc.find("```yaml\n", pos)) {
    const size_t start = pos + 8, stop = doc.find("```", start);
    REQUIRE(stop != std::string::npos);
    const std::string example = doc.substr(start, stop - start);
    INFO(example);
    CHECK_NOTHROW(nmpc::LoadScenarioFromString(example, "docs/scenarios.md"));
    ++examples;
    pos = stop + 3;
  }
  CHECK(examples >= 3);
}

TEST_CASE(
    "the README names every shipped scenario and plant, and points at nothing outside the "
    "repository",
    "[docs]") {
  namespace fs = std::filesystem;
  const fs::path root(NMPC_SIM_SOURCE_DIR);
  std::ifstream in(root / "README.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string readme = ss.str();
  CHECK(readme.find("../") == std::string::npos);
  CHECK(readme.find("| 3 |") != std::string::npos);  // the exit-code table lists "degraded"
  for (const char* command : {"bash scripts/setup.sh", "bash scripts/test.sh"})
    CHECK(readme.find(command) != std::string::npos);
  for (const auto& entry : fs::directory_iterator(root / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string stem = entry.path().stem().string();
    INFO(stem);
    // Listed by name, or inside a {a,b,c} group of its family.
    bool listed = readme.find(stem + ".yaml") != std::string::npos;
    for (size_t cut = stem.rfind('_'); !listed && cut != std::string::npos;
         cut = cut ? stem.rfind('_', cut - 1) : std::string::npos) {
      const std::string family = stem.substr(0, cut + 1) + "{";
      for (size_t at = readme.find(family); at != std::string::npos && !listed;
           at = readme.find(family, at + 1)) {
        const std::string group = readme.substr(at, readme.find('}', at) - at);
        listed = group.find(stem.substr(cut + 1)) != std::string::npos;
      }
      if (cut == 0) break;
    }
    CHECK(listed);
  }
  for (const std::string& plant : nmpc::PlantTypeNames())
    CHECK(readme.find("| `" + plant + "` |") != std::string::npos);
}
