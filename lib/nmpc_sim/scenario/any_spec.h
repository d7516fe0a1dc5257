#pragma once
// A value of any spec type, with value semantics (copied deeply): the
// selected controller's own scenario keys in ControllerSpec, whose type only
// that controller's registration knows (scenario/controller_registry.h).

#include <memory>
#include <stdexcept>
#include <typeinfo>

namespace nmpc {

class AnySpec {
 public:
  AnySpec() = default;
  AnySpec(const AnySpec& o) : p_(o.p_ ? o.p_->Clone() : nullptr) {}
  AnySpec& operator=(const AnySpec& o) {
    if (this != &o) p_ = o.p_ ? o.p_->Clone() : nullptr;
    return *this;
  }
  AnySpec(AnySpec&&) noexcept = default;
  AnySpec& operator=(AnySpec&&) noexcept = default;

  /// Replaces the value by a default-constructed T.
  template <class T>
  T& emplace() {
    auto h = std::make_unique<Holder<T>>();
    T& value = h->value;
    p_ = std::move(h);
    return value;
  }
  bool has_value() const { return p_ != nullptr; }
  /// The held T, or nullptr when empty or of another type.
  template <class T>
  T* get_if() {
    auto* h = dynamic_cast<Holder<T>*>(p_.get());
    return h ? &h->value : nullptr;
  }
  template <class T>
  const T* get_if() const {
    const auto* h = dynamic_cast<const Holder<T>*>(p_.get());
    return h ? &h->value : nullptr;
  }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual std::unique_ptr<Base> Clone() const = 0;
  };
  template <class T>
  struct Holder final : Base {
    T value;
    std::unique_ptr<Base> Clone() const override { return std::make_unique<Holder>(*this); }
  };
  std::unique_ptr<Base> p_;
};

}  // namespace nmpc
