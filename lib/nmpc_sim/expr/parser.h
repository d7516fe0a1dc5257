#pragma once
// A compact recursive-descent parser for the scalar expressions of
// equation plants (equations_plant.h): it gives a tree whose every node
// carries its column in the source text. Written here because no library
// packaged in Debian 12 returns an expression tree with source positions
// (muparser and exprtk evaluate, they do not expose a located tree).
//
// Grammar (lowest precedence first; every binary operator but ^ is
// left-associative):
//   or      := and ('||' and)*
//   and     := compare ('&&' compare)*
//   compare := sum (('<' | '<=' | '>' | '>=' | '==' | '!=') sum)?   (no chains)
//   sum     := product (('+' | '-') product)*
//   product := unary (('*' | '/') unary)*
//   unary   := ('-' | '+' | '!') unary | power
//   power   := primary ('^' unary)?          (right-associative: 2^3^2 = 2^9;
//                                              -x^2 = -(x^2); x^-2 = x^(-2))
//   primary := number | name | name '(' or (',' or)* ')' | '(' or ')'
//   number  := digits ['.' digits] [('e' | 'E') ['+' | '-'] digits]  (also '.5')
//   name    := [A-Za-z_][A-Za-z0-9_]*
// Every node is a number or a condition: comparisons, && || and ! give
// conditions; a condition may only be the first argument of
// if(condition, a, b) or an operand of && || !, and an expression as a whole
// is a number. The functions are those of elementary.h plus `if`.
//
// Limits: at most kMaxLength characters and kMaxDepth nested levels
// (parentheses, calls, unary operators, exponents), so that no input can
// exhaust the stack. Errors are ParseError, with the 1-based column of the
// offending token and what was expected and found; an unknown name or
// function gets "did you mean" from the closest known one (edit distance,
// computed only for names up to 64 characters).

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "nmpc_sim/expr/elementary.h"

namespace nmpc {
namespace expr {

constexpr int kMaxLength = 20000;
constexpr int kMaxDepth = 200;

class ParseError : public std::invalid_argument {
 public:
  ParseError(int column, const std::string& message)
      : std::invalid_argument("column " + std::to_string(column) + ": " + message),
        column_(column),
        message_(message) {}
  /// 1-based column inside the expression.
  int column() const { return column_; }
  /// The message without the column.
  const std::string& message() const { return message_; }

 private:
  int column_;
  std::string message_;
};

/// One node of a parsed expression. Children precede their parent in
/// Expression::nodes (so a loop over the nodes in order is a valid
/// evaluation order, with no recursion).
struct Node {
  enum class Kind : unsigned char {
    kNumber,   ///< number
    kName,     ///< name: index into the scope's names
    kNegate,   ///< -a
    kBinary,   ///< a op b, op one of + - * / ^
    kCompare,  ///< a op b, op one of < <= > >= == != (as "<", "<=", ...)
    kAnd,      ///< a && b
    kOr,       ///< a || b
    kNot,      ///< !a
    kCall,     ///< function(a[, b])
    kIf,       ///< if(a, b, c)
  };
  Kind kind = Kind::kNumber;
  bool condition = false;              ///< a true/false value (not a number)
  int column = 1;                      ///< 1-based column of the node's token
  double number = 0.0;                 ///< kNumber
  int name = -1;                       ///< kName
  char op[3] = {0, 0, 0};              ///< kBinary, kCompare
  Function function = Function::kSin;  ///< kCall
  int a = -1, b = -1, c = -1;          ///< operands (indices into nodes)
};

struct Expression {
  std::vector<Node> nodes;
  int root = -1;
};

/// The names an expression may use.
struct Scope {
  std::vector<std::string> names;
  /// Optional: for a name not in `names`, an explanation to give instead of
  /// "unknown name" (e.g. "is defined later"); empty means none.
  std::function<std::string(const std::string&)> explain_unknown;
};

/// Parses `text`; throws ParseError.
Expression Parse(std::string_view text, const Scope& scope);

/// The closest of `candidates` to `name` by edit distance, if it is close
/// enough to suggest (distance at most 1 for short names, 2 from 5
/// characters on, and less than the name's length); empty otherwise.
std::string ClosestName(const std::string& name, const std::vector<std::string>& candidates);

/// Edit distance (optimal string alignment: an adjacent swap counts 1), or a large number when
/// either string is longer than 64 characters (bounded work).
int EditDistance(std::string_view a, std::string_view b);

}  // namespace expr
}  // namespace nmpc
