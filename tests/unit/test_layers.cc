// Includes in lib/ run downwards (issue 18, docs/architecture.md "Layers"):
// every `#include "nmpc_sim/<dir>/..."` in lib/nmpc_sim/<from>/ names a
// layer <dir> at or below <from> in the order below. The source tree is read
// through NMPC_SIM_SOURCE_DIR; comments are skipped, so a commented-out
// include does not count. A new folder under lib/nmpc_sim/ fails until it
// is given its place here and in docs/architecture.md.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace {

namespace fs = std::filesystem;

// Bottom to top: a layer may include itself and those before it, never
// one after it. The same order is docs/architecture.md's table, read
// upwards.
// clang-format off
const std::vector<std::string> kLayers = {
    "common", "expr", "models", "references", "ocp", "lqr", "solvers", "estimation",
    "controllers", "simulation", "io", "scenario", "runner",
};
// clang-format on

struct Include {
  int line;
  std::string layer;  ///< the <dir> of "nmpc_sim/<dir>/..."
};

// The project includes of C++ source `s` (outside comments), in order.
std::vector<Include> ProjectIncludes(const std::string& s) {
  std::vector<Include> out;
  std::istringstream in(s);
  std::string text;
  bool in_block = false;
  for (int line = 1; std::getline(in, text); ++line) {
    // Drop comments: what is left of the line is code (or nothing).
    std::string code;
    for (std::size_t i = 0; i < text.size();) {
      if (in_block) {
        const std::size_t end = text.find("*/", i);
        if (end == std::string::npos) break;
        in_block = false;
        i = end + 2;
      } else if (text.compare(i, 2, "/*") == 0) {
        in_block = true;
        i += 2;
      } else if (text.compare(i, 2, "//") == 0) {
        break;
      } else {
        code += text[i++];
      }
    }
    const std::size_t hash = code.find_first_not_of(" \t");
    if (hash == std::string::npos || code[hash] != '#') continue;
    const std::size_t word = code.find_first_not_of(" \t", hash + 1);
    if (word == std::string::npos || code.compare(word, 7, "include") != 0) continue;
    const std::string prefix = "\"nmpc_sim/";
    const std::size_t quote = code.find(prefix, word + 7);
    if (quote == std::string::npos) continue;
    const std::size_t dir = quote + prefix.size();
    const std::size_t slash = code.find('/', dir);
    if (slash == std::string::npos) continue;
    out.push_back({line, code.substr(dir, slash - dir)});
  }
  return out;
}

int Rank(const std::string& layer) {
  const auto it = std::find(kLayers.begin(), kLayers.end(), layer);
  return it == kLayers.end() ? -1 : static_cast<int>(it - kLayers.begin());
}

}  // namespace

TEST_CASE("no include in lib/ goes from a lower layer to a higher one", "[layers]") {
  const fs::path lib = fs::path(NMPC_SIM_SOURCE_DIR) / "lib" / "nmpc_sim";
  for (const auto& entry : fs::directory_iterator(lib)) {
    if (!entry.is_directory()) continue;
    const std::string layer = entry.path().filename().string();
    INFO("lib/nmpc_sim/" << layer << "/ is not in the layer order of this test");
    CHECK(Rank(layer) >= 0);
  }

  int files = 0, includes = 0;
  for (const auto& entry : fs::recursive_directory_iterator(lib)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".h" && ext != ".cc") continue;
    const std::string rel = fs::relative(entry.path(), lib).generic_string();
    const std::string from = rel.substr(0, rel.find('/'));
    std::ifstream in(entry.path());
    std::stringstream ss;
    ss << in.rdbuf();
    ++files;
    for (const Include& inc : ProjectIncludes(ss.str())) {
      ++includes;
      INFO("lib/nmpc_sim/" << rel << ":" << inc.line << " includes nmpc_sim/" << inc.layer
                           << "/: layer '" << from << "' may include only itself and the "
                           << "layers below it");
      CHECK(Rank(inc.layer) >= 0);
      CHECK(Rank(inc.layer) <= Rank(from));
    }
  }
  REQUIRE(files > 100);
  REQUIRE(includes > 300);
}

TEST_CASE("the layers test reads includes, not comments", "[layers]") {
  const std::vector<Include> found = ProjectIncludes(
      "#include \"nmpc_sim/common/checks.h\"\n"
      "// #include \"nmpc_sim/runner/sweep.h\"\n"
      "/* #include \"nmpc_sim/runner/sweep.h\"\n"
      "#include \"nmpc_sim/io/atomic_output.h\" */\n"
      "  #  include \"nmpc_sim/ocp/transcription.h\"  // trailing\n"
      "#include <vector>\n"
      "const char* s = \"nmpc_sim/runner/x.h\";\n");
  REQUIRE(found.size() == 2);
  CHECK(found[0].line == 1);
  CHECK(found[0].layer == "common");
  CHECK(found[1].line == 5);
  CHECK(found[1].layer == "ocp");
}
