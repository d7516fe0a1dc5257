// Documenting the scenario format (DescribeScenarioKeys, ScenarioKeysMarkdown:
// scenario_io.h): the Documenter visitor over Serialize (scenario_serialize.h)
// lists every key with its type, default and meaning, each variant's keys under
// its condition; the Markdown tables add every plant's states, controls and
// parameters (the generated part of docs/scenarios.md, nmpc-sim keys).
#include <fmt/format.h>

#include <optional>
#include <string>
#include <vector>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/scenario/scenario_serialize.h"
#include "nmpc_sim/scenario/scenario_writer.h"

namespace nmpc {

namespace {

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
  static std::string Default(double v) { return ScenarioNumberText(v); }
  static std::string Default(const std::optional<double>& v) {
    return v ? ScenarioNumberText(*v) : "none";
  }
  static std::string Default(int v) { return std::to_string(v); }
  static std::string Default(bool v) { return v ? "true" : "false"; }
  static std::string Default(const std::string& v) { return v.empty() ? "\"\"" : v; }
  static std::string Default(const VectorSpec& v) {
    return v.is_set ? ScenarioValueText(v) : "unset";
  }
  static std::string Default(const MatrixSpec& m) {
    return m.is_set ? ScenarioValueText(m) : "unset";
  }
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

}  // namespace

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
    const auto list = [](const std::vector<std::string>& names,
                         const std::vector<std::string>& units) {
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
  out += TranscriptionTableMarkdown();
  return out;
}

}  // namespace nmpc
