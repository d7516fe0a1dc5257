// A scenario's problems as located messages (ScenarioIssue, ScenarioError:
// scenario_io.h), and how a message quotes the user's text: escaped and cut
// (ShownText), with a suggestion for a misspelt word (DidYouMean)
// (scenario_validate.h).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <limits>
#include <string>
#include <vector>

#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/scenario/scenario_validate.h"

namespace nmpc {

std::string ScenarioIssue::ToString() const {
  if (line > 0) return fmt::format("{}:{}:{}: {}: {}", file, line, column, path, message);
  return fmt::format("{}: {}: {}", file, path, message);
}

namespace {
std::string JoinIssues(const std::vector<ScenarioIssue>& issues) {
  std::string out;
  for (const auto& i : issues) out += i.ToString() + "\n";
  return out;
}
}  // namespace

ScenarioError::ScenarioError(std::vector<ScenarioIssue> issues)
    : std::runtime_error(JoinIssues(issues)), issues_(std::move(issues)) {}

// A user's text as a message quotes it: control characters escaped, and at
// most 64 bytes of it (a megabyte-long key is named, not repeated).
std::string ShownText(const std::string& text) {
  constexpr size_t kMaxShown = 64;
  size_t end = std::min(text.size(), kMaxShown);
  while (end < text.size() && end > 0 && (static_cast<unsigned char>(text[end]) & 0xc0) == 0x80)
    --end;  // never cut a UTF-8 sequence
  std::string out;
  for (size_t i = 0; i < end; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
    else out += static_cast<char>(c);
  }
  if (end < text.size()) out += fmt::format("... ({} bytes)", text.size());
  return out;
}

std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  // The edit distance costs |word| x |candidate|: a key longer than any real
  // one gets no suggestion (a megabyte-long key would take minutes).
  constexpr size_t kMaxSuggestedLength = 64;
  if (word.size() > kMaxSuggestedLength) return "";
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (size_t j = 1; j <= b.size(); ++j)
        cur[j] =
            std::min({prev[j] + 1, cur[j - 1] + 1,
                      prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1)});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  size_t best_d = std::numeric_limits<size_t>::max();
  for (const auto& c : candidates) {
    if (c.size() > kMaxSuggestedLength) continue;
    const size_t d = distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  if (!best.empty() && best_d <= std::max<size_t>(2, word.size() / 3))
    return fmt::format(" (did you mean '{}'?)", best);
  return "";
}

}  // namespace nmpc
