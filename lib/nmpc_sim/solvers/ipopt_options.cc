#include "nmpc_sim/solvers/ipopt_options.h"

#include <cerrno>
#include <climits>
#include <cstdlib>

#include "nmpc_sim/solvers/ipopt_module.h"

// The checks against Ipopt's registry run in the Ipopt module
// (lib/ipopt_module/ipopt_module.cc), loaded on first use.

namespace nmpc {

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

bool CheckIpoptOption(const std::string& name, const IpoptOptionValue& value, std::string* error) {
  std::string message;
  const ipopt_module::Api* api = ipopt_module::Load(&message);
  if (api) return api->check_option(name, value, error);
  if (error) *error = message;
  return false;
}

std::vector<std::string> IpoptOptionNames() {
  const ipopt_module::Api* api = ipopt_module::Load(nullptr);
  return api ? api->option_names() : std::vector<std::string>();
}

}  // namespace nmpc
