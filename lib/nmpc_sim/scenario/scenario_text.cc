// The scenario's text before it is read as YAML (scenario_text.h): UTF-8
// and NUL checks located at line and column, and the one-document rule.
#include "nmpc_sim/scenario/scenario_text.h"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <sstream>

namespace nmpc {

// The offset of the first byte of `text` that is not well-formed UTF-8
// (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF), or
// npos.
size_t FirstInvalidUtf8(const std::string& text) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = b[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t len = 0;
    unsigned lo = 0x80, hi = 0xbf;  // the allowed range of the second byte
    if (c >= 0xc2 && c <= 0xdf) len = 2;
    else if (c >= 0xe0 && c <= 0xef) {
      len = 3;
      if (c == 0xe0) lo = 0xa0;
      if (c == 0xed) hi = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      len = 4;
      if (c == 0xf0) lo = 0x90;
      if (c == 0xf4) hi = 0x8f;
    } else {
      return i;
    }
    if (i + len > n || b[i + 1] < lo || b[i + 1] > hi) return i;
    for (size_t k = 2; k < len; ++k)
      if (b[i + k] < 0x80 || b[i + k] > 0xbf) return i;
    i += len;
  }
  return std::string::npos;
}

// Rejects a NUL byte or ill-formed UTF-8 anywhere in the file, located at its
// line and column (the YAML parser would otherwise cut a string or read
// garbage without a word).
bool CheckScenarioText(const std::string& text, const std::string& file,
                       std::vector<ScenarioIssue>* issues) {
  auto locate = [&](size_t offset, const std::string& message) {
    const size_t newline = offset == 0 ? std::string::npos : text.rfind('\n', offset - 1);
    const size_t column = newline == std::string::npos ? offset + 1 : offset - newline;
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
    issues->push_back({file, line, static_cast<int>(column), "(text)", message});
  };
  const size_t nul = text.find('\0');
  const size_t bad = FirstInvalidUtf8(text);
  if (nul != std::string::npos && (bad == std::string::npos || nul < bad)) {
    locate(nul, "a NUL byte: expected UTF-8 text");
    return false;
  }
  if (bad != std::string::npos) {
    locate(bad, fmt::format("invalid UTF-8 (byte 0x{:02x}): expected UTF-8 text",
                            static_cast<unsigned char>(text[bad])));
    return false;
  }
  return true;
}

namespace {

// Records where each document of a YAML stream starts.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

// YAML::Load reads the first document and ignores the rest: a second one
// (after a '---' line) is refused where it starts.
void CheckSingleDocument(const std::string& yaml, const std::string& file,
                         std::vector<ScenarioIssue>* issues) {
  std::istringstream in(yaml);
  YAML::Parser parser(in);
  DocumentStarts starts;
  try {
    while (starts.starts.size() < 2 && parser.HandleNextDocument(starts)) {
    }
  } catch (const YAML::Exception&) {
    // A syntax error after the first document: a second one has started.
  }
  if (starts.starts.size() < 2) return;
  const YAML::Mark m = starts.starts[1];
  issues->push_back({file, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0,
                     "(document)",
                     "a second YAML document: a scenario file holds exactly one (remove the "
                     "'---' line and what follows, or merge the documents)"});
}

}  // namespace nmpc
