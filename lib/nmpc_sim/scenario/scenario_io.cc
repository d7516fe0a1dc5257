#include "nmpc_sim/scenario/scenario_io.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <type_traits>
#include <cctype>
#include <filesystem>
#include <sstream>

#include "nmpc_sim/io/regular_file.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/scenario/scenario_names.h"
#include "nmpc_sim/scenario/scenario_serialize.h"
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

Eigen::VectorXd VectorSpec::Resolve(int n, double default_value) const {
  if (!is_set) return Eigen::VectorXd::Constant(n, default_value);
  if (values.size() == 1) return Eigen::VectorXd::Constant(n, values(0));
  return values;
}

Eigen::MatrixXd MatrixSpec::Resolve(int n) const {
  switch (form) {
    case Form::kScalar:
      return values.size() ? Eigen::MatrixXd(values(0, 0) * Eigen::MatrixXd::Identity(n, n))
                           : Eigen::MatrixXd::Zero(n, n);
    case Form::kDiagonal:
      return Eigen::MatrixXd(values.col(0).asDiagonal());
    case Form::kFull:
      return values;
  }
  return values;
}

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

namespace {

// ---------------------------------------------------------------- reading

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
bool CheckText(const std::string& text, const std::string& file,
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

std::string Describe(const YAML::Node& n) {
  if (!n || n.IsNull()) return "nothing (null)";
  if (n.IsScalar()) return fmt::format("'{}'", ShownText(n.Scalar()));
  if (n.IsSequence()) return fmt::format("a list of {} item{}", n.size(), n.size() == 1 ? "" : "s");
  if (n.IsMap()) return "a map";
  return "an unknown node";
}

class Reader {
 public:
  Reader(std::string file, std::vector<ScenarioIssue>* issues, ScenarioMarks* marks)
      : file_(std::move(file)), issues_(issues), marks_(marks) {}

  bool documenting() const { return false; }

  void Begin(const YAML::Node& root) {
    if (!root.IsMap()) {
      Error(root, "", fmt::format("expected a map of scenario keys, found {}", Describe(root)));
      frames_.push_back({root, "", {}, false, true, YAML::Node(), {}, false});
      return;
    }
    CheckDuplicates(root, "");
    frames_.push_back({root, "", {}, true, true, YAML::Node(), {}, false});
  }
  void End() {
    CheckUnknown(frames_.back());
    frames_.pop_back();
  }

  template <class T>
  void Field(const char* key, T* value, const char* /*doc*/, bool required = false) {
    Frame& f = frames_.back();
    f.visited.push_back(key);
    if (!f.valid || f.names_only) return;
    const std::string path = Join(f.path, key);
    const YAML::Node n = Get(f, key);
    if (!n || n.IsNull()) {
      if (required) Error(f.node, path, "required key is missing");
      return;
    }
    Mark(path, n);
    Parse(n, path, value);
    if constexpr (std::is_same_v<T, std::string>) {
      // A required text (e.g. `name: !!str`, a tag with no content) must say something.
      if (required && value->empty()) Error(n, path, "expected a non-empty string, found ''");
    }
  }

  void Choice(const char* key, std::string* value, const std::vector<std::string>& choices,
              const char* doc, bool required = false) {
    Frame& f = frames_.back();
    if (f.names_only) {
      f.visited.push_back(key);
      return;
    }
    const size_t before = issues_->size();
    Field(key, value, doc, required);
    if (issues_->size() != before || !f.valid) {
      // The keys of every variant are then known keys (see Variants).
      f.failed_choices = choices;
      value->clear();
      return;
    }
    const YAML::Node n = Get(f, key);
    if (!n || n.IsNull()) return;
    if (std::find(choices.begin(), choices.end(), *value) == choices.end()) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : " | ") + c;
      Error(n, Join(f.path, key),
            fmt::format("expected one of {}, found '{}'{}", list, ShownText(*value),
                        DidYouMean(*value, choices)));
      value->clear();
      f.failed_choices = choices;
    }
  }

  /// The variants whose keys to read: the chosen one. When the choice itself
  /// was wrong (misspelt, missing), every variant's keys are visited by name
  /// only — not read, no errors — so that a key no variant knows is still
  /// reported as unknown beside the wrong choice.
  class VariantRange {
   public:
    VariantRange(Reader* r, std::vector<std::string> names, bool names_only)
        : r_(r), names_(std::move(names)), names_only_(names_only) {}
    class Iterator {
     public:
      Iterator(VariantRange* range, size_t i) : range_(range), i_(i) {}
      const std::string& operator*() const {
        if (range_->names_only_) range_->r_->frames_.back().names_only = true;
        return range_->names_[i_];
      }
      Iterator& operator++() {
        if (range_->names_only_) range_->r_->frames_.back().names_only = false;
        ++i_;
        return *this;
      }
      bool operator!=(const Iterator& o) const { return i_ != o.i_; }

     private:
      VariantRange* range_;
      size_t i_;
    };
    Iterator begin() { return Iterator(this, 0); }
    Iterator end() { return Iterator(this, names_.size()); }

   private:
    Reader* r_;
    std::vector<std::string> names_;
    bool names_only_;
  };
  VariantRange Variants(const std::string& type) {
    if (!type.empty()) return VariantRange(this, {type}, false);
    Frame& f = frames_.back();
    return VariantRange(this, f.names_only ? std::vector<std::string>() : f.failed_choices, true);
  }

  /// A key the current choice does not use: an error if written.
  void NotApplicable(const char* key, const std::string& why) {
    Frame& f = frames_.back();
    f.visited.push_back(key);
    // An absent section holds no keys (Get gives a null node, not "none").
    if (!f.valid || f.names_only || !f.node_present) return;
    const YAML::Node n = Get(f, key);
    if (!n) return;
    const std::string path = Join(f.path, key);
    Mark(path, n);
    Error(n, path, "not used here: " + why + "; remove it");
  }

  template <class F>
  void Section(const char* key, const char* /*doc*/, F&& body) {
    Frame& f = frames_.back();
    f.visited.push_back(key);
    if (f.names_only) return;
    const std::string path = Join(f.path, key);
    YAML::Node n = f.valid ? Get(f, key) : YAML::Node();
    Frame child{YAML::Node(YAML::NodeType::Map), path, {}, f.valid, true, YAML::Node(), {}, false};
    if (f.valid && n && !n.IsNull()) {
      Mark(path, n);
      if (!n.IsMap()) {
        Error(n, path, fmt::format("expected a map, found {}", Describe(n)));
        child.valid = false;
      } else {
        CheckDuplicates(n, path);
        child.node = n;
      }
    } else {
      child.node_present = false;
      child.missing_mark = f.node;
    }
    frames_.push_back(child);
    body();
    CheckUnknown(frames_.back());
    frames_.pop_back();
  }

  template <class T, class F>
  void OptionalSection(const char* key, const char* doc, std::optional<T>* value, F&& body) {
    Frame& f = frames_.back();
    if (!f.valid || f.names_only) {
      f.visited.push_back(key);
      return;
    }
    const YAML::Node n = Get(f, key);
    if (!n || n.IsNull()) {
      f.visited.push_back(key);
      return;
    }
    value->emplace();
    Section(key, doc, [&] { body(&**value); });
  }

  /// A list of maps, each read by `body` with the path key[i].
  template <class T, class F>
  void List(const char* key, const char* /*doc*/, std::vector<T>* values, F&& body) {
    Frame& f = frames_.back();
    f.visited.push_back(key);
    if (!f.valid || f.names_only) return;
    const std::string path = Join(f.path, key);
    const YAML::Node n = Get(f, key);
    if (!n || n.IsNull()) return;
    Mark(path, n);
    if (!n.IsSequence()) {
      Error(n, path, fmt::format("expected a list of maps, found {}", Describe(n)));
      return;
    }
    if (!CheckListLength(n, path, ScenarioLimits::kMaxListLength)) return;
    values->assign(n.size(), T());
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string item = fmt::format("{}[{}]", path, i);
      const YAML::Node e = n[i];
      Mark(item, e);
      Frame child{YAML::Node(YAML::NodeType::Map), item, {}, true, true, YAML::Node(), {}, false};
      if (!e.IsMap()) {
        Error(e, item, fmt::format("expected a map, found {}", Describe(e)));
        child.valid = false;
      } else {
        CheckDuplicates(e, item);
        child.node = e;
      }
      frames_.push_back(child);
      body(&(*values)[i]);
      CheckUnknown(frames_.back());
      frames_.pop_back();
    }
  }

 private:
  struct Frame {
    YAML::Node node;
    std::string path;
    std::vector<std::string> visited;
    bool valid = true;
    bool node_present = true;
    YAML::Node missing_mark;
    std::vector<std::string> failed_choices;  ///< of a wrong choice: visit every variant's keys
    bool names_only = false;                  ///< inside such a visit: record keys, read nothing
  };

  static std::string Join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }
  static YAML::Node Get(const Frame& f, const char* key) {
    if (!f.node_present || !f.node.IsMap()) return YAML::Node();
    const YAML::Node& cn = f.node;
    return cn[key];
  }

  void Mark(const std::string& path, const YAML::Node& n) {
    const YAML::Mark m = n.Mark();
    (*marks_)[path] = {m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0};
  }

  void Error(const YAML::Node& at, const std::string& path, const std::string& message) {
    ScenarioIssue issue;
    issue.file = file_;
    YAML::Node where = at;
    if (!frames_.empty() && !frames_.back().node_present && frames_.back().missing_mark)
      where = frames_.back().missing_mark;
    if (where) {
      const YAML::Mark m = where.Mark();
      issue.line = m.line >= 0 ? m.line + 1 : 0;
      issue.column = m.column >= 0 ? m.column + 1 : 0;
    }
    issue.path = path.empty() ? "(top level)" : path;
    issue.message = message;
    issues_->push_back(issue);
  }

  void CheckUnknown(const Frame& f) {
    if (!f.valid || !f.node_present || !f.node.IsMap()) return;
    for (const auto& kv : f.node) {
      const std::string key = kv.first.Scalar();
      if (std::find(f.visited.begin(), f.visited.end(), key) != f.visited.end()) continue;
      Error(kv.first, Join(f.path, ShownText(key)),
            fmt::format("unknown key '{}'{}", ShownText(key), DidYouMean(key, f.visited)));
    }
  }

  // yaml-cpp keeps every pair of a map but indexing finds only the first, so
  // a repeated key would be ignored without a word: report each repetition
  // where it is written.
  void CheckDuplicates(const YAML::Node& map, const std::string& path) {
    std::map<std::string, YAML::Mark> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) continue;
      const std::string& key = kv.first.Scalar();
      const auto [it, inserted] = seen.emplace(key, kv.first.Mark());
      if (inserted) continue;
      Error(kv.first, Join(path, ShownText(key)),
            fmt::format("duplicate key '{}' (first written at line {}, column {}); a key may "
                        "appear once in a map",
                        ShownText(key), it->second.line + 1, it->second.column + 1));
    }
  }

  // Scalars -------------------------------------------------------------
  bool ParseNumber(const YAML::Node& n, const std::string& path, double* v, bool allow_inf) {
    if (!n.IsScalar()) {
      Error(n, path, fmt::format("expected a number, found {}", Describe(n)));
      return false;
    }
    const std::string& text = n.Scalar();
    double value = 0.0;
    try {
      value = n.as<double>();
    } catch (const YAML::Exception&) {
      Error(n, path, fmt::format("expected a number, found '{}'", ShownText(text)));
      return false;
    }
    if (std::isnan(value) || (!allow_inf && std::isinf(value))) {
      Error(n, path, fmt::format("expected a finite number, found '{}'", ShownText(text)));
      return false;
    }
    *v = value;
    return true;
  }
  void Parse(const YAML::Node& n, const std::string& path, double* v) {
    ParseNumber(n, path, v, false);
  }
  // An optional bound: +-.inf reads as given (and means none).
  void Parse(const YAML::Node& n, const std::string& path, std::optional<double>* v) {
    double value = 0.0;
    if (ParseNumber(n, path, &value, true)) *v = value;
  }
  void Parse(const YAML::Node& n, const std::string& path, int* v) {
    if (!n.IsScalar()) {
      Error(n, path, fmt::format("expected an integer, found {}", Describe(n)));
      return;
    }
    try {
      const long long value = n.as<long long>();
      if (value > std::numeric_limits<int>::max() || value < std::numeric_limits<int>::min()) {
        Error(n, path, fmt::format("expected an integer in range, found '{}'", ShownText(n.Scalar())));
        return;
      }
      *v = static_cast<int>(value);
    } catch (const YAML::Exception&) {
      Error(n, path, fmt::format("expected an integer, found '{}'", ShownText(n.Scalar())));
    }
  }
  void Parse(const YAML::Node& n, const std::string& path, bool* v) {
    try {
      if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
      *v = n.as<bool>();
    } catch (const YAML::Exception&) {
      Error(n, path, fmt::format("expected true or false, found {}", Describe(n)));
    }
  }
  void Parse(const YAML::Node& n, const std::string& path, std::string* v) {
    if (!n.IsScalar()) {
      Error(n, path, fmt::format("expected a string, found {}", Describe(n)));
      return;
    }
    if (!CheckString(n, path, path == "description")) return;
    *v = n.Scalar();
  }
  // A string may hold no control character (a YAML escape such as "\0" or
  // "\e" makes one without a raw byte in the file): names and paths end up
  // in one-line reports, file names and Ipopt's options. Only the free-text
  // description may span lines.
  bool CheckString(const YAML::Node& n, const std::string& path, bool allow_newline) {
    const std::string& text = n.Scalar();
    for (size_t i = 0; i < text.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(text[i]);
      if (c >= 0x20 && c != 0x7f) continue;
      if (c == '\t' || (c == '\n' && allow_newline)) continue;
      Error(n, path,
            fmt::format("expected printable text, found the control character \\x{:02x} at "
                        "character {} of '{}'",
                        c, i + 1, ShownText(text)));
      return false;
    }
    if (FirstInvalidUtf8(text) != std::string::npos) {
      Error(n, path, fmt::format("expected UTF-8 text, found '{}'", ShownText(text)));
      return false;
    }
    return true;
  }
  // Vectors and matrices ------------------------------------------------
  bool ParseList(const YAML::Node& n, const std::string& path, bool allow_inf,
                 Eigen::VectorXd* out) {
    if (!n.IsSequence()) {
      Error(n, path, fmt::format("expected a list of numbers, found {}", Describe(n)));
      return false;
    }
    if (!CheckListLength(n, path, ScenarioLimits::kMaxListLength)) return false;
    out->resize(static_cast<Eigen::Index>(n.size()));
    bool ok = true;
    for (size_t i = 0; i < n.size(); ++i) {
      double v = 0.0;
      if (!ParseNumber(n[i], fmt::format("{}[{}]", path, i), &v, allow_inf)) ok = false;
      (*out)(static_cast<Eigen::Index>(i)) = v;
    }
    if (ok && n.size() == 0) {
      Error(n, path, "expected a non-empty list of numbers, found an empty list");
      return false;
    }
    return ok;
  }
  // Sizes are checked before anything is allocated for them.
  bool CheckListLength(const YAML::Node& n, const std::string& path, long max) {
    if (static_cast<long>(n.size()) <= max) return true;
    Error(n, path, fmt::format("expected a list of at most {} items, found {}", max, n.size()));
    return false;
  }
  // {name: number, ...}: the by-name form of a per-state or per-control
  // vector; every entry is marked (an unknown name is reported where it is
  // written), names are resolved once the plant is known (scenario_names.h).
  bool ParseNamed(const YAML::Node& n, const std::string& path, bool allow_inf,
                  std::vector<NamedValue>* out) {
    if (!CheckListLength(n, path, ScenarioLimits::kMaxListLength)) return false;
    if (n.size() == 0) {
      Error(n, path, "expected a non-empty map of name: number, found an empty map");
      return false;
    }
    const size_t before = issues_->size();
    CheckDuplicates(n, path);
    bool ok = issues_->size() == before;
    out->clear();
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) {
        Error(kv.first, path, fmt::format("expected a state or control name, found {}",
                                          Describe(kv.first)));
        ok = false;
        continue;
      }
      const std::string key = kv.first.Scalar();
      const std::string entry = path + "." + ShownText(key);
      Mark(entry, kv.first);
      double value = 0.0;
      if (!ParseNumber(kv.second, entry, &value, allow_inf)) {
        ok = false;
        continue;
      }
      out->push_back({key, value});
    }
    if (!ok) out->clear();
    return ok;
  }
  void Parse(const YAML::Node& n, const std::string& path, VectorSpec* v) {
    if (n.IsMap()) {
      if (ParseNamed(n, path, true, &v->by_name)) v->is_set = true;
      return;
    }
    if (n.IsScalar()) {
      double value = 0.0;
      if (!ParseNumber(n, path, &value, true)) return;
      v->values = Eigen::VectorXd::Constant(1, value);
      v->is_set = true;
      return;
    }
    if (ParseList(n, path, true, &v->values)) v->is_set = true;
  }
  void Parse(const YAML::Node& n, const std::string& path, MatrixSpec* m) {
    if (n.IsScalar()) {
      double value = 0.0;
      if (!ParseNumber(n, path, &value, false)) return;
      m->form = MatrixSpec::Form::kScalar;
      m->values = Eigen::MatrixXd::Constant(1, 1, value);
      m->is_set = true;
      return;
    }
    if (n.IsMap()) {
      if (!ParseNamed(n, path, false, &m->by_name)) return;
      m->form = MatrixSpec::Form::kDiagonal;
      m->is_set = true;
      return;
    }
    if (!n.IsSequence() || n.size() == 0) {
      Error(n, path,
            fmt::format("expected a scalar, a diagonal list, a map {{name: weight}} or a list "
                        "of rows, found {}",
                        Describe(n)));
      return;
    }
    if (n[0].IsSequence()) {
      const size_t rows = n.size();
      if (!CheckListLength(n, path, ScenarioLimits::kMaxMatrixDimension)) return;
      Eigen::MatrixXd full(rows, rows);
      bool ok = true;
      for (size_t r = 0; r < rows; ++r) {
        Eigen::VectorXd row;
        if (!ParseList(n[r], fmt::format("{}[{}]", path, r), false, &row)) {
          ok = false;
          continue;
        }
        if (row.size() != static_cast<Eigen::Index>(rows)) {
          Error(n[r], fmt::format("{}[{}]", path, r),
                fmt::format("expected a row of {} numbers (a square matrix), found {}", rows,
                            row.size()));
          ok = false;
          continue;
        }
        full.row(r) = row.transpose();
      }
      if (!ok) return;
      m->form = MatrixSpec::Form::kFull;
      m->values = full;
      m->is_set = true;
      return;
    }
    Eigen::VectorXd diag;
    if (!CheckListLength(n, path, ScenarioLimits::kMaxMatrixDimension)) return;
    if (!ParseList(n, path, false, &diag)) return;
    m->form = MatrixSpec::Form::kDiagonal;
    m->values = diag;
    m->is_set = true;
  }
  void Parse(const YAML::Node& n, const std::string& path, InitialStateSpec* x0) {
    if (n.IsScalar() && n.Scalar() == "reference") {
      x0->from_reference = true;
      return;
    }
    if (n.IsMap()) {
      ParseNamed(n, path, false, &x0->by_name);
      return;
    }
    if (!n.IsSequence()) {
      Error(n, path,
            fmt::format("expected a list of numbers, a map {{state: number}} or 'reference', "
                        "found {}",
                        Describe(n)));
      return;
    }
    ParseList(n, path, false, &x0->values);
  }
  void Parse(const YAML::Node& n, const std::string& path, std::vector<double>* v) {
    Eigen::VectorXd values;
    if (!ParseList(n, path, false, &values)) return;
    v->assign(values.data(), values.data() + values.size());
  }
  void Parse(const YAML::Node& n, const std::string& path, std::vector<Eigen::VectorXd>* v) {
    if (!n.IsSequence()) {
      Error(n, path, fmt::format("expected a list of vectors, found {}", Describe(n)));
      return;
    }
    if (!CheckListLength(n, path, ScenarioLimits::kMaxListLength)) return;
    v->clear();
    for (size_t i = 0; i < n.size(); ++i) {
      Eigen::VectorXd row;
      if (ParseList(n[i], fmt::format("{}[{}]", path, i), false, &row))
        v->push_back(row);
      else
        v->push_back(Eigen::VectorXd());
    }
  }
  void Parse(const YAML::Node& n, const std::string& path, std::map<std::string, double>* m) {
    if (!n.IsMap()) {
      Error(n, path, fmt::format("expected a map of name: number, found {}", Describe(n)));
      return;
    }
    CheckDuplicates(n, path);
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      double value = 0.0;
      Mark(path + "." + key, kv.first);
      if (ParseNumber(kv.second, path + "." + key, &value, false)) (*m)[key] = value;
    }
  }
  void Parse(const YAML::Node& n, const std::string& path, std::map<std::string, std::string>* m) {
    if (!n.IsMap()) {
      Error(n, path, fmt::format("expected a map of option: value, found {}", Describe(n)));
      return;
    }
    CheckDuplicates(n, path);
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      Mark(path + "." + key, kv.first);
      if (!kv.second.IsScalar()) {
        Error(kv.second, path + "." + key,
              fmt::format("expected a number or a string, found {}", Describe(kv.second)));
        continue;
      }
      if (!CheckString(kv.second, path + "." + key, false)) continue;
      (*m)[key] = kv.second.Scalar();
    }
  }

  void Parse(const YAML::Node& n, const std::string& path, std::vector<std::string>* v) {
    if (!n.IsSequence()) {
      Error(n, path, fmt::format("expected a list of names, found {}", Describe(n)));
      return;
    }
    v->clear();
    for (size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsScalar()) {
        Error(n[i], fmt::format("{}[{}]", path, i),
              fmt::format("expected a name, found {}", Describe(n[i])));
        continue;
      }
      Mark(fmt::format("{}[{}]", path, i), n[i]);
      v->push_back(n[i].Scalar());
    }
  }
  // {name: expression} in the order written; a repeated name is kept (the
  // consumer reports it) and every entry's text is marked.
  void Parse(const YAML::Node& n, const std::string& path, std::vector<NamedExpression>* v) {
    if (!n.IsMap()) {
      Error(n, path, fmt::format("expected a map of name: expression, found {}", Describe(n)));
      return;
    }
    v->clear();
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
      const std::string entry = path + "." + key;
      if (!kv.second.IsScalar()) {
        // In {a: f(x, y)} the comma ends the entry: the usual cause here.
        const bool flow = n.Style() == YAML::EmitterStyle::Flow;
        Error(kv.second ? kv.second : kv.first, entry,
              fmt::format("expected an expression, found {}{}", Describe(kv.second),
                          flow ? " (inside {...} a comma ends the entry: quote an expression "
                                 "that contains one, or write the map one entry per line)"
                               : ""));
        continue;
      }
      const YAML::Mark m = kv.second.Mark();
      Mark(entry, kv.second);
      v->push_back({key, kv.second.Scalar(), m.line >= 0 ? m.line + 1 : 0,
                    m.column >= 0 ? m.column + 1 : 0});
    }
  }

  std::string file_;
  std::vector<ScenarioIssue>* issues_;
  ScenarioMarks* marks_;
  std::vector<Frame> frames_;
};

// ---------------------------------------------------------------- writing

std::string Number(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  std::string s = fmt::format("{}", v);
  return s;
}

YAML::Node FlowSeq() {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

class Writer {
 public:
  template <class T>
  static std::string Text(const T& value) {
    YAML::Emitter e;
    e << YAML::Flow << Encode(value);
    return e.c_str();
  }
  explicit Writer(YAML::Node root) { stack_.push_back(root); }
  bool documenting() const { return false; }
  template <class T>
  void Field(const char* key, const T* value, const char*, bool = false) {
    YAML::Node n = Encode(*value);
    if (n && !n.IsNull()) stack_.back()[key] = n;
  }
  void Choice(const char* key, const std::string* value, const std::vector<std::string>&,
              const char*, bool = false) {
    if (!value->empty()) stack_.back()[key] = *value;
  }
  std::vector<std::string> Variants(const std::string& type) {
    return type.empty() ? std::vector<std::string>{} : std::vector<std::string>{type};
  }
  void NotApplicable(const char*, const std::string&) {}
  template <class F>
  void Section(const char* key, const char*, F&& body) {
    YAML::Node child(YAML::NodeType::Map);
    stack_.push_back(child);
    body();
    stack_.pop_back();
    if (child.size() > 0) stack_.back()[key] = child;
  }
  template <class T, class F>
  void OptionalSection(const char* key, const char* doc, std::optional<T>* value, F&& body) {
    if (!value->has_value()) return;
    Section(key, doc, [&] { body(&**value); });
  }
  template <class T, class F>
  void List(const char* key, const char*, std::vector<T>* values, F&& body) {
    if (values->empty()) return;
    YAML::Node items(YAML::NodeType::Sequence);
    for (T& v : *values) {
      YAML::Node child(YAML::NodeType::Map);
      stack_.push_back(child);
      body(&v);
      stack_.pop_back();
      items.push_back(child);
    }
    stack_.back()[key] = items;
  }

 private:
  static YAML::Node Scalar(const std::string& s) { return YAML::Node(s); }
  static YAML::Node Encode(double v) { return Scalar(Number(v)); }
  static YAML::Node Encode(const std::optional<double>& v) {
    return v ? Scalar(Number(*v)) : YAML::Node();
  }
  static YAML::Node Encode(int v) { return YAML::Node(v); }
  static YAML::Node Encode(bool v) { return YAML::Node(v); }
  static YAML::Node Encode(const std::string& v) {
    return v.empty() ? YAML::Node() : YAML::Node(v);
  }
  static YAML::Node Encode(const Eigen::VectorXd& v) {
    YAML::Node n = FlowSeq();
    for (Eigen::Index i = 0; i < v.size(); ++i) n.push_back(Number(v(i)));
    return n;
  }
  static YAML::Node Encode(const std::vector<NamedValue>& named) {
    YAML::Node n(YAML::NodeType::Map);
    n.SetStyle(YAML::EmitterStyle::Flow);
    for (const NamedValue& e : named) n[e.name] = Number(e.value);
    return n;
  }
  static YAML::Node Encode(const VectorSpec& v) {
    if (!v.is_set) return YAML::Node();
    if (!v.by_name.empty()) return Encode(v.by_name);  // not resolved (no plant)
    if (v.values.size() == 1) return Scalar(Number(v.values(0)));
    return Encode(v.values);
  }
  static YAML::Node Encode(const MatrixSpec& m) {
    if (!m.is_set) return YAML::Node();
    if (!m.by_name.empty()) return Encode(m.by_name);
    switch (m.form) {
      case MatrixSpec::Form::kScalar:
        return Scalar(Number(m.values(0, 0)));
      case MatrixSpec::Form::kDiagonal:
        return Encode(Eigen::VectorXd(m.values.col(0)));
      case MatrixSpec::Form::kFull: {
        YAML::Node rows(YAML::NodeType::Sequence);
        for (Eigen::Index r = 0; r < m.values.rows(); ++r)
          rows.push_back(Encode(Eigen::VectorXd(m.values.row(r).transpose())));
        return rows;
      }
    }
    return YAML::Node();
  }
  static YAML::Node Encode(const InitialStateSpec& x0) {
    if (x0.from_reference) return Scalar("reference");
    if (!x0.by_name.empty()) return Encode(x0.by_name);
    return Encode(x0.values);
  }
  static YAML::Node Encode(const std::vector<double>& v) {
    if (v.empty()) return YAML::Node();
    return Encode(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), v.size())));
  }
  static YAML::Node Encode(const std::vector<Eigen::VectorXd>& v) {
    if (v.empty()) return YAML::Node();
    YAML::Node rows(YAML::NodeType::Sequence);
    for (const auto& r : v) rows.push_back(Encode(r));
    return rows;
  }
  static YAML::Node Encode(const std::map<std::string, double>& m) {
    if (m.empty()) return YAML::Node();
    YAML::Node n(YAML::NodeType::Map);
    for (const auto& [k, v] : m) n[k] = Number(v);
    return n;
  }
  static YAML::Node Encode(const std::map<std::string, std::string>& m) {
    if (m.empty()) return YAML::Node();
    YAML::Node n(YAML::NodeType::Map);
    for (const auto& [k, v] : m) n[k] = v;
    return n;
  }
  static YAML::Node Encode(const std::vector<std::string>& v) {
    if (v.empty()) return YAML::Node();
    YAML::Node n = FlowSeq();
    for (const auto& name : v) n.push_back(name);
    return n;
  }
  static YAML::Node Encode(const std::vector<NamedExpression>& v) {
    if (v.empty()) return YAML::Node();
    YAML::Node n(YAML::NodeType::Map);
    for (const auto& e : v) n.force_insert(e.name, e.text);
    return n;
  }
  std::vector<YAML::Node> stack_;
};

// ------------------------------------------------------------ documenting

class Documenter {
 public:
  explicit Documenter(std::vector<ScenarioKeyDoc>* docs) : docs_(docs) {}
  bool documenting() const { return true; }

  template <class T>
  void Field(const char* key, const T* value, const char* doc, bool required = false) {
    docs_->push_back(
        {Path(key), TypeName(*value), required ? "(required)" : Default(*value), doc, required});
  }
  void Choice(const char* key, const std::string* value, const std::vector<std::string>& choices,
              const char* doc, bool required = false) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : " | ") + c;
    docs_->push_back({Path(key), "one of " + list,
                      required || value->empty() ? "(required)" : *value, doc, required});
    last_choice_path_ = RawPath(key);
    last_choices_ = choices;
  }

  // Visits every variant; the iterator records which one is current.
  class VariantRange {
   public:
    VariantRange(Documenter* d, std::vector<std::string> names, std::string path)
        : d_(d), names_(std::move(names)), path_(std::move(path)) {}
    class Iterator {
     public:
      Iterator(VariantRange* r, size_t i) : r_(r), i_(i) {}
      const std::string& operator*() const {
        r_->d_->condition_.push_back(r_->path_ + " = " + r_->names_[i_]);
        return r_->names_[i_];
      }
      Iterator& operator++() {
        r_->d_->condition_.pop_back();
        ++i_;
        return *this;
      }
      bool operator!=(const Iterator& o) const { return i_ != o.i_; }

     private:
      VariantRange* r_;
      size_t i_;
    };
    Iterator begin() { return Iterator(this, 0); }
    Iterator end() { return Iterator(this, names_.size()); }

   private:
    friend class Iterator;
    Documenter* d_;
    std::vector<std::string> names_;
    std::string path_;
  };
  VariantRange Variants(const std::string&) {
    return VariantRange(this, last_choices_, last_choice_path_);
  }
  void NotApplicable(const char*, const std::string&) {}

  template <class F>
  void Section(const char* key, const char* doc, F&& body) {
    docs_->push_back({Path(key), "map", "", doc, false});
    prefix_.push_back(key);
    body();
    prefix_.pop_back();
  }
  template <class T, class F>
  void OptionalSection(const char* key, const char* doc, std::optional<T>*, F&& body) {
    T value;
    Section(key, doc, [&] { body(&value); });
  }
  template <class T, class F>
  void List(const char* key, const char* doc, std::vector<T>*, F&& body) {
    docs_->push_back({Path(key), "list of maps", "empty", doc, false});
    prefix_.push_back(std::string(key) + "[]");
    T value;
    body(&value);
    prefix_.pop_back();
  }

 private:
  std::string RawPath(const char* key) const {
    std::string p;
    for (const auto& s : prefix_) p += s + ".";
    return p + key;
  }
  std::string Path(const char* key) const {
    std::string p = RawPath(key);
    if (!condition_.empty()) p += " (when " + condition_.back() + ")";
    return p;
  }
  static std::string TypeName(double) { return "number"; }
  static std::string TypeName(const std::optional<double>&) { return "number"; }
  static std::string TypeName(int) { return "integer"; }
  static std::string TypeName(bool) { return "bool"; }
  static std::string TypeName(const std::string&) { return "string"; }
  static std::string TypeName(const VectorSpec&) {
    return "number, list of numbers, or map name: number";
  }
  static std::string TypeName(const MatrixSpec&) {
    return "scalar, diagonal list, map name: weight, or list of rows";
  }
  static std::string TypeName(const InitialStateSpec&) {
    return "list of numbers, map state: number, or 'reference'";
  }
  static std::string TypeName(const std::vector<double>&) { return "list of numbers"; }
  static std::string TypeName(const std::vector<Eigen::VectorXd>&) {
    return "list of lists of numbers";
  }
  static std::string TypeName(const std::map<std::string, double>&) { return "map name: number"; }
  static std::string TypeName(const std::map<std::string, std::string>&) {
    return "map name: value";
  }
  static std::string TypeName(const std::vector<std::string>&) { return "list of names"; }
  static std::string TypeName(const std::vector<NamedExpression>&) {
    return "map name: expression";
  }
  static std::string Default(double v) { return Number(v); }
  static std::string Default(const std::optional<double>& v) { return v ? Number(*v) : "none"; }
  static std::string Default(int v) { return std::to_string(v); }
  static std::string Default(bool v) { return v ? "true" : "false"; }
  static std::string Default(const std::string& v) { return v.empty() ? "\"\"" : v; }
  static std::string Default(const VectorSpec& v) { return v.is_set ? Writer::Text(v) : "unset"; }
  static std::string Default(const MatrixSpec& m) { return m.is_set ? Writer::Text(m) : "unset"; }
  template <class T>
  static std::string Default(const T&) {
    return "empty";
  }

  std::vector<ScenarioKeyDoc>* docs_;
  std::vector<std::string> prefix_;
  std::vector<std::string> condition_;
  std::string last_choice_path_;
  std::vector<std::string> last_choices_;
};

// An override's text is checked as the file's is: an empty value would set
// the key to null, which reads as "not given" and silently restores the
// default; control characters and ill-formed UTF-8 are refused.
bool CheckOverrideText(const ScenarioOverride& o, const std::string& file,
                       std::vector<ScenarioIssue>* issues) {
  if (o.value.find_first_not_of(" \t") == std::string::npos) {
    issues->push_back({file, 0, 0, o.path,
                       "expected a value after '=' (to restore the default, remove the --set)"});
    return false;
  }
  for (const std::string* text : {&o.path, &o.value}) {
    for (const char ch : *text) {
      const unsigned char c = static_cast<unsigned char>(ch);
      if (c < 0x20 || c == 0x7f) {
        issues->push_back({file, 0, 0, o.path,
                           fmt::format("expected printable text, found the control character "
                                       "\\x{:02x} in '{}'",
                                       c, ShownText(*text))});
        return false;
      }
    }
    if (FirstInvalidUtf8(*text) != std::string::npos) {
      issues->push_back(
          {file, 0, 0, o.path, fmt::format("expected UTF-8 text, found '{}'", ShownText(*text))});
      return false;
    }
  }
  return true;
}

// Applies key.path=value to the tree (creating maps as needed). A path
// component may index into a list the scenario already holds: name[i] (or
// name[i][j] for a list of lists); an index into a missing list, a value that
// is not a list, or past its end is an issue, with the list's place in the file.
void ApplyOverride(YAML::Node root, const ScenarioOverride& o, const std::string& file,
                   std::vector<ScenarioIssue>* issues) {
  auto fail = [&](const std::string& message) {
    issues->push_back({file, 0, 0, o.path, "--set: " + message});
  };
  struct Step {
    std::string key;
    std::vector<std::size_t> indices;
  };
  std::vector<Step> steps;
  std::stringstream ss(o.path);
  if (!CheckOverrideText(o, file, issues)) return;
  for (std::string k; std::getline(ss, k, '.');) {
    Step step;
    const auto open = k.find('[');
    step.key = k.substr(0, open);
    for (auto pos = open; pos != std::string::npos && pos < k.size();) {
      const auto close = k.find(']', pos);
      const std::string digits = close == std::string::npos ? "" : k.substr(pos + 1, close - pos - 1);
      if (k[pos] != '[' || digits.empty() || digits.size() > 9 ||
          !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        fail(fmt::format("malformed key path '{}': expected name or name[index] (index 0, 1, ...)",
                         o.path));
        return;
      }
      step.indices.push_back(std::stoul(digits));
      pos = close + 1;
    }
    if (step.key.empty()) {
      fail(fmt::format("malformed key path '{}'", o.path));
      return;
    }
    steps.push_back(step);
  }
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception&) {
    issues->push_back(
        {file, 0, 0, o.path, fmt::format("--set value '{}' is not valid YAML", ShownText(o.value))});
    return;
  }
  auto where = [](const YAML::Node& n) {
    return n.Mark().is_null() ? std::string()
                              : fmt::format(" (line {}:{})", n.Mark().line + 1, n.Mark().column + 1);
  };
  // Handles, never reassigned: assigning one yaml-cpp node to another would
  // rewrite the tree.
  std::vector<YAML::Node> chain{root};
  std::string walked;
  for (size_t i = 0; i < steps.size(); ++i) {
    const Step& step = steps[i];
    const bool last = i + 1 == steps.size();
    if (!chain.back().IsMap()) {
      fail(fmt::format("'{}' is not a map{}", walked, where(chain.back())));
      return;
    }
    walked += (walked.empty() ? "" : ".") + step.key;
    if (step.indices.empty() && last) {
      chain.back()[step.key] = value;
      return;
    }
    YAML::Node next = chain.back()[step.key];
    if (step.indices.empty()) {
      if (next && !next.IsNull() && !next.IsMap()) {
        fail(fmt::format("'{}' is not a map{}", step.key, where(next)));
        return;
      }
      if (!next || next.IsNull()) {
        chain.back()[step.key] = YAML::Node(YAML::NodeType::Map);
        next = chain.back()[step.key];
      }
      chain.push_back(next);
      continue;
    }
    if (!next || next.IsNull()) {
      fail(fmt::format("'{}' is not set in the scenario, so it has no element [{}]; set the whole "
                       "list instead (--set {}=[...])",
                       walked, step.indices.front(), walked));
      return;
    }
    chain.push_back(next);
    for (size_t j = 0; j < step.indices.size(); ++j) {
      const YAML::Node seq = chain.back();
      const std::size_t index = step.indices[j];
      if (!seq.IsSequence()) {
        fail(fmt::format("'{}' is not a list{}, so it has no element [{}]", walked, where(seq), index));
        return;
      }
      if (index >= seq.size()) {
        fail(fmt::format("index [{}] is out of range: '{}'{} has {} element{}", index, walked,
                         where(seq), seq.size(), seq.size() == 1 ? "" : "s"));
        return;
      }
      walked += fmt::format("[{}]", index);
      if (last && j + 1 == step.indices.size()) {
        chain.back()[index] = value;
        return;
      }
      chain.push_back(chain.back()[index]);
    }
  }
}

}  // namespace

ScenarioOverride ParseOverride(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--set expects key.path=value, found '" + text + "'");
  ScenarioOverride o{text.substr(0, eq), text.substr(eq + 1)};
  if (o.value.find_first_not_of(" \t") == std::string::npos)
    throw std::invalid_argument("--set " + o.path + "=: empty value (give a YAML value, e.g. " +
                                o.path + "='' for an empty string)");
  if (o.path.front() == '.' || o.path.back() == '.' || o.path.find("..") != std::string::npos)
    throw std::invalid_argument("--set: malformed key path '" + o.path + "'");
  return o;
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

// The one message for a scenario over the size limit, read or not.
[[noreturn]] void ThrowTooLarge(const std::string& file, unsigned long long bytes) {
  throw ScenarioError({{file, 0, 0, "(file)",
                        fmt::format("the scenario has {} bytes, more than the limit of {} MiB",
                                    bytes, ScenarioLimits::kMaxFileBytes >> 20)}});
}

}  // namespace

Scenario LoadScenarioFromString(const std::string& yaml, const std::string& file_label,
                                const std::vector<ScenarioOverride>& overrides) {
  std::vector<ScenarioIssue> issues;
  if (yaml.size() > ScenarioLimits::kMaxFileBytes) ThrowTooLarge(file_label, yaml.size());
  if (!CheckText(yaml, file_label, &issues)) throw ScenarioError(issues);
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    issues.push_back({file_label, e.mark.line + 1, e.mark.column + 1, "(syntax)",
                      "YAML syntax error: " + e.msg});
    throw ScenarioError(issues);
  }
  CheckSingleDocument(yaml, file_label, &issues);
  if (!root || root.IsNull()) {
    issues.push_back(
        {file_label, 1, 1, "(top level)", "expected a map of scenario keys, found an empty file"});
    throw ScenarioError(issues);
  }
  for (const auto& o : overrides) {
    if (root.IsMap()) ApplyOverride(root, o, file_label, &issues);
  }
  Scenario scenario;
  scenario.source_file = file_label;
  ScenarioMarks marks;
  Reader reader(file_label, &issues, &marks);
  reader.Begin(root);
  Serialize(&reader, &scenario);
  reader.End();
  ResolveNamedVectors(&scenario, marks, &issues);
  ValidateScenario(scenario, marks, &issues);
  // Issues about overridden keys point at the command line, not the file.
  for (auto& issue : issues) {
    for (const auto& o : overrides) {
      const std::string base = o.path.substr(0, o.path.find('['));  // plant.x0 of plant.x0[1]
      const bool inside = issue.path == o.path || issue.path.rfind(o.path + ".", 0) == 0 ||
                          issue.path.rfind(o.path + "[", 0) == 0 || issue.path == base;
      if (!inside) continue;
      issue.line = issue.column = 0;
      issue.message += fmt::format(" (from --set {}={})", o.path, o.value);
    }
  }
  // A key path or message that quotes a huge user text is cut to its start.
  for (auto& issue : issues) {
    if (issue.path.size() > 256) issue.path = ShownText(issue.path);
    if (issue.message.size() > 1024)
      issue.message = issue.message.substr(0, 512) +
                      fmt::format("... ({} bytes)", issue.message.size());
  }
  if (issues.size() > ScenarioLimits::kMaxIssues) {
    const size_t more = issues.size() - ScenarioLimits::kMaxIssues;
    issues.resize(ScenarioLimits::kMaxIssues);
    issues.push_back({file_label, 0, 0, "(more)",
                      fmt::format("{} more error{} not shown", more, more == 1 ? "" : "s")});
  }
  if (!issues.empty()) throw ScenarioError(issues);
  return scenario;
}

Scenario LoadScenario(const std::string& path, const std::vector<ScenarioOverride>& overrides) {
  const std::string type = DescribeFileType(path);
  if (type == "missing")
    throw ScenarioError({{path, 0, 0, "(file)", "cannot open the scenario file"}});
  if (type != "a regular file")
    throw ScenarioError(
        {{path, 0, 0, "(file)", "expected a regular file (the scenario), found " + type}});
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > ScenarioLimits::kMaxFileBytes) ThrowTooLarge(path, bytes);
  std::string text;
  try {
    text = ReadRegularFile(path, ScenarioLimits::kMaxFileBytes);  // bounded even if it grows
  } catch (const std::runtime_error& e) {
    std::string message = e.what();  // "<path>: <reason>", written by ReadRegularFile
    if (message.rfind(path + ": ", 0) == 0) message.erase(0, path.size() + 2);
    throw ScenarioError({{path, 0, 0, "(file)", message}});
  }
  return LoadScenarioFromString(text, path, overrides);
}

std::string WriteScenarioYaml(const Scenario& scenario) {
  YAML::Node root(YAML::NodeType::Map);
  Writer writer(root);
  Serialize(&writer, const_cast<Scenario*>(&scenario));
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::vector<ScenarioKeyDoc> DescribeScenarioKeys() {
  std::vector<ScenarioKeyDoc> docs;
  Documenter documenter(&docs);
  Scenario scenario;
  Serialize(&documenter, &scenario);
  return docs;
}

std::string ScenarioKeysMarkdown() {
  std::string out;
  out += "| key | type | default | meaning |\n|---|---|---|---|\n";
  for (const auto& k : DescribeScenarioKeys()) {
    if (k.type == "map") continue;
    auto escape = [](std::string text) {
      for (size_t pos = 0; (pos = text.find('|', pos)) != std::string::npos; pos += 2)
        text.replace(pos, 1, "\\|");
      return text;
    };
    std::string path = k.path, condition;
    if (const auto open = path.find(" (when "); open != std::string::npos) {
      condition = path.substr(open + 7, path.size() - open - 8);
      path = path.substr(0, open);
    }
    out += fmt::format("| `{}`{} | {} | {} | {} |\n", path,
                       condition.empty() ? "" : " (when `" + condition + "`)", escape(k.type),
                       escape(k.default_value), escape(k.doc));
  }
  out +=
      "\nPlant states and controls, in the order of every per-state or per-control "
      "vector (`x0`, bounds, weights, table columns by name):\n\n| plant | states [unit] | "
      "controls [unit] |\n|---|---|---|\n";
  for (const auto& type : PlantTypeNames()) {
    const auto plant = MakePlant(type);
    const auto list = [](const std::vector<std::string>& names, const std::vector<std::string>& units) {
      std::string text;
      for (size_t i = 0; i < names.size(); ++i)
        text += fmt::format("{}`{}` [{}]", i ? ", " : "", names[i], units[i]);
      return text;
    };
    out += fmt::format("| {} | {} | {} |\n", type, list(plant->state_names(), plant->state_units()),
                       list(plant->control_names(), plant->control_units()));
  }
  out +=
      "\nPlant parameters (`plant.params`):\n\n| plant | parameter | "
      "default | unit | range | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& type : PlantTypeNames())
    for (const auto& p : DefaultPlantParameters(type))
      out += fmt::format("| {} | `{}` | {} | {} | {} | {} |\n", type, p.name, p.value, p.unit,
                         p.RangeText(), p.description);
  return out;
}

}  // namespace nmpc
