#pragma once
// Ipopt options by name, through Ipopt's own option registry: the value
// type of scenario options, their conversion from YAML text, and the check
// that validation runs before anything is built. The registry checks run in
// the Ipopt module (solvers/ipopt_module.h), loaded by the first of them;
// if it cannot be loaded, they fail with its message. No library file
// includes Ipopt's headers; only lib/ipopt_module/ does.

#include <string>
#include <variant>
#include <vector>

namespace nmpc {

/// An Ipopt option value; a string is converted to the option's registered
/// type (number, integer or string) by Ipopt's own option registry.
using IpoptOptionValue = std::variant<std::string, int, double>;

/// An option value written as text (a YAML scalar): an integer if the whole
/// text parses as one (12), else a number (1e-3, 2.0), else the text.
IpoptOptionValue IpoptOptionValueFromText(const std::string& text);

/// Whether Ipopt's option registry accepts `value` for option `name`: an
/// unknown name, a value of the wrong type or outside the option's range or
/// list is refused, with a message (naming the valid strings where Ipopt
/// lists them). Thread-safe.
bool CheckIpoptOption(const std::string& name, const IpoptOptionValue& value, std::string* error);

/// Every option name Ipopt registers (for "did you mean" suggestions).
std::vector<std::string> IpoptOptionNames();

}  // namespace nmpc
