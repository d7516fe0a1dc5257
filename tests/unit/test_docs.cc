// docs/scenarios.md stays in step with the parser: its key tables are the
// parser's own description, every key the parser accepts is listed, and every
// example in it validates.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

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
  for (size_t pos = doc.find("```yaml\n"); pos != std::string::npos; pos = doc.find("```yaml\n", pos)) {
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
