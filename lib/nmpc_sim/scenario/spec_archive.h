#pragma once
// The scenario archive seen through one abstract type: a section registered
// at run time (a controller's own keys, scenario/controller_registry.h) is
// read, written and documented by the same three archives as the templates
// of scenario_serialize.h, through the same calls
//
//   a->Field(key, &value, doc, required = false)
//   a->Choice(key, &string_value, {choices}, doc, required = false)
//   a->Section(key, doc, [&] { ... })
//   a->OptionalSection(key, doc, &std::optional<T>, [&](T*) { ... })
//   a->List(key, doc, &std::vector<T>, [&](T*) { ... })
//   a->ForEachVariant(type_value, [&](const std::string& v) { ... })
//   a->NotApplicable(key, why)
//
// so one function over a SpecArchive serves all three (and the templates of
// scenario_serialize.h take a SpecArchive as their archive). SpecArchiveOf<A>
// forwards every call to the archive A it wraps.

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

// The value types a registered section's Field may hold (the maps by an
// alias: a macro argument holds no comma).
using SpecNumberMap = std::map<std::string, double>;
using SpecTextMap = std::map<std::string, std::string>;
#define NMPC_SPEC_ARCHIVE_TYPES(X) \
  X(double)                        \
  X(int)                           \
  X(bool)                          \
  X(std::string)                   \
  X(std::optional<double>)         \
  X(VectorSpec)                    \
  X(MatrixSpec)                    \
  X(std::vector<double>)           \
  X(std::vector<Eigen::VectorXd>)  \
  X(std::vector<std::string>)      \
  X(SpecNumberMap)                 \
  X(SpecTextMap)

class SpecArchive {
 public:
  virtual ~SpecArchive() = default;
  virtual bool documenting() const = 0;
  // NOLINTBEGIN(bugprone-macro-parentheses): T is a type (T* value); (T)* would not parse.
#define NMPC_SPEC_ARCHIVE_FIELD(T) \
  virtual void Field(const char* key, T* value, const char* doc, bool required = false) = 0;
  NMPC_SPEC_ARCHIVE_TYPES(NMPC_SPEC_ARCHIVE_FIELD)
#undef NMPC_SPEC_ARCHIVE_FIELD
  // NOLINTEND(bugprone-macro-parentheses)
  virtual void Choice(const char* key, std::string* value, const std::vector<std::string>& choices,
                      const char* doc, bool required = false) = 0;
  virtual void NotApplicable(const char* key, const std::string& why) = 0;
  virtual void Section(const char* key, const char* doc, const std::function<void()>& body) = 0;
  /// body(v) for each variant of a choice whose keys the archive visits
  /// (the chosen one; while documenting, every one).
  virtual void ForEachVariant(const std::string& type,
                              const std::function<void(const std::string&)>& body) = 0;

  template <class T, class F>
  void OptionalSection(const char* key, const char* doc, std::optional<T>* value, F&& body) {
    ErasedOptionalSection(key, doc, value->has_value(), [&](bool scratch) {
      if (scratch) {  // documenting: the defaults of a fresh T
        T fresh;
        body(&fresh);
        return;
      }
      if (!value->has_value()) value->emplace();
      body(&**value);
    });
  }
  template <class T, class F>
  void List(const char* key, const char* doc, std::vector<T>* values, F&& body) {
    ErasedList(key, doc, values->size(), [&](std::size_t size, std::size_t i, bool scratch) {
      if (scratch) {
        T fresh;
        body(&fresh);
        return;
      }
      if (values->size() != size) values->assign(size, T());
      body(&(*values)[i]);
    });
  }

 protected:
  /// body(scratch): scratch = visit a fresh value (documenting), else the
  /// optional (emplaced if empty).
  virtual void ErasedOptionalSection(const char* key, const char* doc, bool has_value,
                                     const std::function<void(bool scratch)>& body) = 0;
  /// body(size, i, scratch): item i of a list of `size` items (resized to it
  /// if needed), or a fresh item (documenting).
  virtual void ErasedList(const char* key, const char* doc, std::size_t size,
                          const std::function<void(std::size_t, std::size_t, bool)>& body) = 0;
};

template <class A>
class SpecArchiveOf final : public SpecArchive {
 public:
  explicit SpecArchiveOf(A* a) : a_(a) {}
  bool documenting() const override { return a_->documenting(); }
  // NOLINTBEGIN(bugprone-macro-parentheses): T is a type (T* value); (T)* would not parse.
#define NMPC_SPEC_ARCHIVE_FIELD(T)                                                 \
  void Field(const char* key, T* value, const char* doc, bool required) override { \
    a_->Field(key, value, doc, required);                                          \
  }
  NMPC_SPEC_ARCHIVE_TYPES(NMPC_SPEC_ARCHIVE_FIELD)
#undef NMPC_SPEC_ARCHIVE_FIELD
  // NOLINTEND(bugprone-macro-parentheses)
  void Choice(const char* key, std::string* value, const std::vector<std::string>& choices,
              const char* doc, bool required) override {
    a_->Choice(key, value, choices, doc, required);
  }
  void NotApplicable(const char* key, const std::string& why) override {
    a_->NotApplicable(key, why);
  }
  void Section(const char* key, const char* doc, const std::function<void()>& body) override {
    a_->Section(key, doc, body);
  }
  void ForEachVariant(const std::string& type,
                      const std::function<void(const std::string&)>& body) override {
    for (const std::string& v : a_->Variants(type)) body(v);
  }

 protected:
  struct Token {};
  void ErasedOptionalSection(const char* key, const char* doc, bool has_value,
                             const std::function<void(bool)>& body) override {
    std::optional<Token> proxy;
    if (has_value) proxy.emplace();
    a_->OptionalSection(key, doc, &proxy, [&](Token*) { body(a_->documenting()); });
  }
  void ErasedList(const char* key, const char* doc, std::size_t size,
                  const std::function<void(std::size_t, std::size_t, bool)>& body) override {
    std::vector<Token> proxy(size);
    a_->List(key, doc, &proxy, [&](Token* item) {
      if (a_->documenting()) return body(0, 0, true);
      body(proxy.size(), static_cast<std::size_t>(item - proxy.data()), false);
    });
  }

 private:
  A* a_;
};

}  // namespace nmpc
