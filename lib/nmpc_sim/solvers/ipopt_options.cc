#include "nmpc_sim/solvers/ipopt_options.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <type_traits>

#include <fmt/format.h>
#include <IpIpoptApplication.hpp>

namespace nmpc {

using Ipopt::Index;

namespace {

// The whole of `text` as a double or a long (std::stod / std::stol: no
// trailing characters); false when it is not one or is out of range.
template <typename T>
bool ParseWhole(const std::string& text, T* v) {
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, long>);
  std::size_t used = 0;
  try {
    if constexpr (std::is_same_v<T, double>) *v = std::stod(text, &used);
    else *v = std::stol(text, &used);
  } catch (...) {
    return false;
  }
  return used == text.size();
}

}  // namespace

// Sets one option through Ipopt's registry; on failure writes a message.
bool SetIpoptOption(Ipopt::IpoptApplication* app, const std::string& name,
                    const IpoptOptionValue& value, std::string* error) {
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> reg = app->RegOptions()->GetOption(name);
  if (!Ipopt::IsValid(reg)) {
    *error = fmt::format("unknown Ipopt option '{}'", name);
    return false;
  }
  const Ipopt::RegisteredOptionType type = reg->Type();
  const char* type_name = type == Ipopt::OT_Number    ? "number"
                          : type == Ipopt::OT_Integer ? "integer"
                                                      : "string";
  auto bad = [&](const std::string& shown) {
    *error = fmt::format("invalid value {} for Ipopt option '{}' ({})", shown, name, type_name);
    return false;
  };
  Ipopt::OptionsList* list = Ipopt::GetRawPtr(app->Options());
  if (type == Ipopt::OT_Number) {
    double v = 0.0;
    if (const auto* s = std::get_if<std::string>(&value)) {
      if (!ParseWhole(*s, &v)) return bad("'" + *s + "'");
    } else if (const auto* i = std::get_if<int>(&value)) {
      v = *i;
    } else {
      v = std::get<double>(value);
    }
    if (!list->SetNumericValue(name, v, true, true)) return bad(fmt::format("{}", v));
    return true;
  }
  if (type == Ipopt::OT_Integer) {
    long v = 0;
    if (const auto* s = std::get_if<std::string>(&value)) {
      if (!ParseWhole(*s, &v)) return bad("'" + *s + "'");
    } else if (const auto* i = std::get_if<int>(&value)) {
      v = *i;
    } else {
      const double d = std::get<double>(value);
      if (d != std::floor(d) || std::abs(d) > 2e9) return bad(fmt::format("{}", d));
      v = static_cast<long>(d);
    }
    if (!list->SetIntegerValue(name, static_cast<Index>(v), true, true))
      return bad(fmt::format("{}", v));
    return true;
  }
  const auto* s = std::get_if<std::string>(&value);
  if (!s) return bad("(not a string)");
  if (!list->SetStringValue(name, *s, true, true)) return bad("'" + *s + "'");
  return true;
}

IpoptOptionValue IpoptOptionValueFromText(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long as_int = std::strtol(text.c_str(), &end, 10);
  if (!text.empty() && *end == '\0' && errno == 0 && as_int >= INT_MIN && as_int <= INT_MAX)
    return static_cast<int>(as_int);
  const double as_double = std::strtod(text.c_str(), &end);
  if (!text.empty() && *end == '\0') return as_double;
  return text;
}

namespace {

// One silent application whose registry answers option checks.
Ipopt::IpoptApplication* RegistryApplication() {
  static Ipopt::SmartPtr<Ipopt::IpoptApplication> app = [] {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> a = new Ipopt::IpoptApplication(false);
    a->Initialize("");
    return a;
  }();
  return Ipopt::GetRawPtr(app);
}
std::mutex registry_mutex;

}  // namespace

bool CheckIpoptOption(const std::string& name, const IpoptOptionValue& value, std::string* error) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  Ipopt::IpoptApplication* app = RegistryApplication();
  std::string message;
  if (SetIpoptOption(app, name, value, &message)) return true;
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> reg = app->RegOptions()->GetOption(name);
  if (Ipopt::IsValid(reg) && reg->Type() == Ipopt::OT_String) {
    std::string valid;
    for (const auto& entry : reg->GetValidStrings())
      if (entry.value_ != "*") valid += (valid.empty() ? "" : " | ") + entry.value_;
    if (!valid.empty()) message += "; expected " + valid;
  }
  if (error) *error = message;
  return false;
}

std::vector<std::string> IpoptOptionNames() {
  std::lock_guard<std::mutex> lock(registry_mutex);
  std::vector<std::string> names;
  for (const auto& [name, option] : RegistryApplication()->RegOptions()->RegisteredOptionsList())
    names.push_back(name);
  return names;
}

}  // namespace nmpc
