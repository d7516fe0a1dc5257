// Writing a scenario (WriteScenarioYaml, scenario_io.h): the Writer visitor
// over Serialize (scenario_serialize.h) emits every key that is set, in the
// format's own forms, so that the resolved scenario reads back to the same
// values.
#include "nmpc_sim/scenario/scenario_writer.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/scenario/scenario_serialize.h"

namespace nmpc {

namespace {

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
  explicit Writer(const YAML::Node& root) { stack_.push_back(root); }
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

}  // namespace

std::string ScenarioNumberText(double v) { return Number(v); }
std::string ScenarioValueText(const VectorSpec& v) { return Writer::Text(v); }
std::string ScenarioValueText(const MatrixSpec& m) { return Writer::Text(m); }

std::string WriteScenarioYaml(const Scenario& scenario) {
  YAML::Node root(YAML::NodeType::Map);
  Writer writer(root);
  Serialize(&writer, const_cast<Scenario*>(&scenario));
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace nmpc
