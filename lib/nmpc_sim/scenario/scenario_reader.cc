// Reading a scenario (LoadScenario, LoadScenarioFromString: scenario_io.h):
// the text checked, parsed as YAML, the --set overrides applied, then read by
// the Reader visitor over Serialize (scenario_serialize.h), which reports every
// wrong, unknown or duplicate key where it is written; named vectors are then
// resolved and the whole validated.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <type_traits>

#include "nmpc_sim/common/regular_file.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/scenario/scenario_names.h"
#include "nmpc_sim/scenario/scenario_overrides.h"
#include "nmpc_sim/scenario/scenario_serialize.h"
#include "nmpc_sim/scenario/scenario_text.h"
#include "nmpc_sim/scenario/scenario_validate.h"

namespace nmpc {

namespace {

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
        Error(n, path,
              fmt::format("expected an integer in range, found '{}'", ShownText(n.Scalar())));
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
        Error(kv.first, path,
              fmt::format("expected a state or control name, found {}", Describe(kv.first)));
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
      if (ParseList(n[i], fmt::format("{}[{}]", path, i), false, &row)) v->push_back(row);
      else v->push_back(Eigen::VectorXd());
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
  if (!CheckScenarioText(yaml, file_label, &issues)) throw ScenarioError(issues);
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
      issue.message =
          issue.message.substr(0, 512) + fmt::format("... ({} bytes)", issue.message.size());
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

}  // namespace nmpc
