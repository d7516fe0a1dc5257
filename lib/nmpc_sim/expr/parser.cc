#include "nmpc_sim/expr/parser.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <system_error>

namespace nmpc {
namespace expr {

int EditDistance(std::string_view a, std::string_view b) {
  // Optimal string alignment: insertions, deletions, substitutions and
  // swaps of two adjacent characters ("dmap" -> "damp") cost 1 each.
  constexpr int kMax = 64;
  if (a.size() > kMax || b.size() > kMax) return 1 << 20;
  const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
  int d[kMax + 1][kMax + 1];
  for (int i = 0; i <= n; ++i) d[i][0] = i;
  for (int j = 0; j <= m; ++j) d[0][j] = j;
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= m; ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string ClosestName(const std::string& name, const std::vector<std::string>& candidates) {
  const int allowed = name.size() >= 5 ? 2 : 1;
  int best = allowed + 1;
  std::string found;
  for (const std::string& c : candidates) {
    // Equal up to case counts as distance 0 (they differ, so suggest it).
    bool same_case_insensitive = c.size() == name.size();
    for (std::size_t i = 0; same_case_insensitive && i < c.size(); ++i)
      same_case_insensitive = std::tolower(static_cast<unsigned char>(c[i])) ==
                              std::tolower(static_cast<unsigned char>(name[i]));
    const int d = same_case_insensitive ? 0 : EditDistance(name, c);
    if (d < best && d < static_cast<int>(name.size())) {
      best = d;
      found = c;
    }
  }
  return found;
}

namespace {

struct Token {
  enum class Kind { kEnd, kNumber, kName, kOperator };
  Kind kind = Kind::kEnd;
  int column = 1;
  std::string_view text;
  double number = 0.0;
};

bool IsNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

std::string Describe(const Token& t) {
  switch (t.kind) {
    case Token::Kind::kEnd:
      return "the end of the expression";
    case Token::Kind::kNumber:
      return "number " + std::string(t.text);
    case Token::Kind::kName:
      return "name '" + std::string(t.text) + "'";
    case Token::Kind::kOperator:
      return "'" + std::string(t.text) + "'";
  }
  return "?";
}

class Parser {
 public:
  Parser(std::string_view text, const Scope& scope) : text_(text), scope_(scope) {}

  Expression Run() {
    if (static_cast<int>(text_.size()) > kMaxLength)
      throw ParseError(kMaxLength + 1, "expression longer than " + std::to_string(kMaxLength) +
                                           " characters (" + std::to_string(text_.size()) + ")");
    for (std::size_t i = 0; i < text_.size(); ++i)
      if (text_[i] == '\0')
        throw ParseError(static_cast<int>(i) + 1, "NUL character in expression");
    Next();
    if (token_.kind == Token::Kind::kEnd) throw ParseError(1, "empty expression: expected a value");
    const int root = ParseOr();
    if (token_.kind != Token::Kind::kEnd) {
      std::string hint;
      if (token_.kind == Token::Kind::kName || token_.kind == Token::Kind::kNumber ||
          token_.text == "(")
        hint = " (write '*' for a product)";
      if (token_.text == ")") hint = " (unbalanced parenthesis)";
      throw ParseError(token_.column, "expected an operator or the end of the expression, found " +
                                          Describe(token_) + hint);
    }
    RequireNumber(root);
    out_.root = root;
    return std::move(out_);
  }

 private:
  // --- tokens ---
  void Next() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    token_ = Token();
    token_.column = static_cast<int>(pos_) + 1;
    if (pos_ >= text_.size()) return;
    const char c = text_[pos_];
    const std::size_t start = pos_;
    if (IsDigit(c) || (c == '.' && pos_ + 1 < text_.size() && IsDigit(text_[pos_ + 1]))) {
      while (pos_ < text_.size() && IsDigit(text_[pos_])) ++pos_;
      if (pos_ < text_.size() && text_[pos_] == '.') {
        ++pos_;
        while (pos_ < text_.size() && IsDigit(text_[pos_])) ++pos_;
      }
      if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
        std::size_t e = pos_ + 1;
        if (e < text_.size() && (text_[e] == '+' || text_[e] == '-')) ++e;
        if (e >= text_.size() || !IsDigit(text_[e]))
          throw ParseError(static_cast<int>(pos_) + 1,
                           "expected digits after the exponent '" + std::string(1, text_[pos_]) +
                               "' of number " + std::string(text_.substr(start, pos_ - start)));
        pos_ = e;
        while (pos_ < text_.size() && IsDigit(text_[pos_])) ++pos_;
      }
      token_.kind = Token::Kind::kNumber;
      token_.text = text_.substr(start, pos_ - start);
      const auto result = std::from_chars(token_.text.data(),
                                          token_.text.data() + token_.text.size(), token_.number);
      if (result.ec != std::errc() || !std::isfinite(token_.number))
        throw ParseError(token_.column, "number " + std::string(token_.text) + " is out of range");
      return;
    }
    if (IsNameStart(c)) {
      while (pos_ < text_.size() && IsNameChar(text_[pos_])) ++pos_;
      token_.kind = Token::Kind::kName;
      token_.text = text_.substr(start, pos_ - start);
      return;
    }
    static const char* const kTwo[] = {"<=", ">=", "==", "!=", "&&", "||"};
    for (const char* two : kTwo)
      if (text_.substr(pos_, 2) == two) {
        pos_ += 2;
        token_.kind = Token::Kind::kOperator;
        token_.text = text_.substr(start, 2);
        return;
      }
    if (std::strchr("+-*/^(),<>!", c) != nullptr) {
      ++pos_;
      token_.kind = Token::Kind::kOperator;
      token_.text = text_.substr(start, 1);
      return;
    }
    std::string shown = static_cast<unsigned char>(c) >= 32 && static_cast<unsigned char>(c) < 127
                            ? "'" + std::string(1, c) + "'"
                            : "byte " + std::to_string(static_cast<unsigned char>(c));
    std::string hint;
    if (c == '=') hint = " (comparison is '==')";
    if (c == '&') hint = " (and is '&&')";
    if (c == '|') hint = " (or is '||')";
    throw ParseError(token_.column, "unexpected character " + shown + hint);
  }
  bool Is(const char* op) const {
    return token_.kind == Token::Kind::kOperator && token_.text == op;
  }
  void Expect(const char* op, const std::string& context) {
    if (!Is(op))
      throw ParseError(token_.column, "expected '" + std::string(op) + "'" + context + ", found " +
                                          Describe(token_));
    Next();
  }

  // --- nodes ---
  int Add(Node n) {
    out_.nodes.push_back(n);
    return static_cast<int>(out_.nodes.size()) - 1;
  }
  const Node& At(int i) const { return out_.nodes[static_cast<std::size_t>(i)]; }
  void RequireNumber(int i) const {
    if (At(i).condition)
      throw ParseError(At(i).column,
                       "expected a number, found a condition (a comparison is true or false; "
                       "use it as if(condition, a, b))");
  }
  void RequireCondition(int i, const char* where) const {
    if (!At(i).condition)
      throw ParseError(At(i).column, std::string("expected a condition (a comparison such as "
                                                 "x > 0) ") +
                                         where + ", found a number");
  }
  struct DepthGuard {
    DepthGuard(Parser* p, int column) : parser(p) {
      if (++parser->depth_ > kMaxDepth)
        throw ParseError(column,
                         "expression nested deeper than " + std::to_string(kMaxDepth) + " levels");
    }
    ~DepthGuard() { --parser->depth_; }
    Parser* parser;
  };

  // --- grammar ---
  int ParseOr() {
    DepthGuard guard(this, token_.column);
    int left = ParseAnd();
    while (Is("||")) {
      Node n;
      n.kind = Node::Kind::kOr;
      n.column = token_.column;
      n.condition = true;
      Next();
      const int right = ParseAnd();
      RequireCondition(left, "before '||'");
      RequireCondition(right, "after '||'");
      n.a = left;
      n.b = right;
      left = Add(n);
    }
    return left;
  }
  int ParseAnd() {
    int left = ParseCompare();
    while (Is("&&")) {
      Node n;
      n.kind = Node::Kind::kAnd;
      n.column = token_.column;
      n.condition = true;
      Next();
      const int right = ParseCompare();
      RequireCondition(left, "before '&&'");
      RequireCondition(right, "after '&&'");
      n.a = left;
      n.b = right;
      left = Add(n);
    }
    return left;
  }
  bool IsComparison() const {
    return Is("<") || Is("<=") || Is(">") || Is(">=") || Is("==") || Is("!=");
  }
  int ParseCompare() {
    const int left = ParseSum();
    if (!IsComparison()) return left;
    Node n;
    n.kind = Node::Kind::kCompare;
    n.column = token_.column;
    n.condition = true;
    std::memcpy(n.op, token_.text.data(), token_.text.size());
    Next();
    const int right = ParseSum();
    RequireNumber(left);
    RequireNumber(right);
    n.a = left;
    n.b = right;
    if (IsComparison())
      throw ParseError(token_.column,
                       "comparisons do not chain: write a < b && b < c, found a second '" +
                           std::string(token_.text) + "'");
    return Add(n);
  }
  int ParseSum() { return ParseChain("+", "-", &Parser::ParseProduct); }
  int ParseProduct() { return ParseChain("*", "/", &Parser::ParseUnary); }
  /// One left-associative precedence level: operand ((a | b) operand)*.
  int ParseChain(const char* a, const char* b, int (Parser::*operand)()) {
    int left = (this->*operand)();
    while (Is(a) || Is(b)) {
      Node n;
      n.kind = Node::Kind::kBinary;
      n.column = token_.column;
      n.op[0] = token_.text[0];
      Next();
      const int right = (this->*operand)();
      RequireNumber(left);
      RequireNumber(right);
      n.a = left;
      n.b = right;
      left = Add(n);
    }
    return left;
  }
  int ParseUnary() {
    DepthGuard guard(this, token_.column);
    if (Is("-") || Is("+") || Is("!")) {
      const char op = token_.text[0];
      const int column = token_.column;
      Next();
      const int operand = ParseUnary();
      if (op == '+') {
        RequireNumber(operand);
        return operand;
      }
      Node n;
      n.column = column;
      n.a = operand;
      if (op == '-') {
        RequireNumber(operand);
        n.kind = Node::Kind::kNegate;
      } else {
        RequireCondition(operand, "after '!'");
        n.kind = Node::Kind::kNot;
        n.condition = true;
      }
      return Add(n);
    }
    return ParsePower();
  }
  int ParsePower() {
    const int base = ParsePrimary();
    if (!Is("^")) return base;
    Node n;
    n.kind = Node::Kind::kBinary;
    n.column = token_.column;
    n.op[0] = '^';
    Next();
    const int exponent = ParseUnary();
    RequireNumber(base);
    RequireNumber(exponent);
    n.a = base;
    n.b = exponent;
    return Add(n);
  }
  int ParsePrimary() {
    if (token_.kind == Token::Kind::kNumber) {
      Node n;
      n.kind = Node::Kind::kNumber;
      n.column = token_.column;
      n.number = token_.number;
      Next();
      return Add(n);
    }
    if (Is("(")) {
      const int column = token_.column;
      Next();
      const int inner = ParseOr();
      if (!Is(")"))
        throw ParseError(token_.column, "expected ')' to close the '(' at column " +
                                            std::to_string(column) + ", found " + Describe(token_));
      Next();
      return inner;
    }
    if (token_.kind == Token::Kind::kName) return ParseName();
    throw ParseError(token_.column, "expected a number, a name, a function call or '(', found " +
                                        Describe(token_));
  }
  std::vector<std::string> FunctionNames() const {
    std::vector<std::string> names = {"if"};
    for (int i = 0; i < kNumFunctions; ++i) names.push_back(FunctionTable()[i].name);
    return names;
  }
  int ParseName() {
    const Token name = token_;
    const std::string text(name.text);
    Next();
    const bool call = Is("(");
    int index = -1;
    for (std::size_t i = 0; i < scope_.names.size(); ++i)
      if (scope_.names[i] == text) index = static_cast<int>(i);
    const FunctionInfo* function = FindFunction(text);
    const bool is_if = text == "if";
    if (!call) {
      if (index >= 0) {
        Node n;
        n.kind = Node::Kind::kName;
        n.column = name.column;
        n.name = index;
        return Add(n);
      }
      if (function || is_if)
        throw ParseError(
            name.column,
            "'" + text + "' is a function: expected '(' after it, found " + Describe(token_));
      std::string message = "unknown name '" + text + "'";
      std::string explanation = scope_.explain_unknown ? scope_.explain_unknown(text) : "";
      if (!explanation.empty()) {
        message += ": " + explanation;
      } else {
        const std::string close = ClosestName(text, scope_.names);
        if (!close.empty()) message += " (did you mean '" + close + "'?)";
        else if (!ClosestName(text, FunctionNames()).empty() || FindFunction(text))
          message += " (a function needs its arguments in parentheses)";
      }
      throw ParseError(name.column, message);
    }
    if (!function && !is_if) {
      if (index >= 0)
        throw ParseError(name.column, "'" + text + "' is not a function (write '*' for a product)");
      std::string message = "unknown function '" + text + "'";
      const std::string close = ClosestName(text, FunctionNames());
      if (!close.empty()) message += " (did you mean '" + close + "'?)";
      else
        message +=
            " (the functions: if, sin, cos, tan, asin, acos, atan, atan2, sinh, cosh, "
            "tanh, exp, log, sqrt, abs, min, max, pow, hypot)";
      throw ParseError(name.column, message);
    }
    DepthGuard guard(this, token_.column);
    const int open_column = token_.column;
    Next();  // '('
    std::vector<int> args;
    std::vector<int> columns;
    if (!Is(")")) {
      for (;;) {
        columns.push_back(token_.column);
        args.push_back(ParseOr());
        if (Is(",")) {
          Next();
          continue;
        }
        if (!Is(")"))
          throw ParseError(token_.column, "expected ',' or ')' in the arguments of '" + text +
                                              "' (opened at column " + std::to_string(open_column) +
                                              "), found " + Describe(token_));
        break;
      }
    }
    Next();  // ')'
    const int arity = is_if ? 3 : function->arity;
    if (static_cast<int>(args.size()) != arity) {
      const int column = static_cast<int>(args.size()) > arity
                             ? columns[static_cast<std::size_t>(arity)]
                             : name.column;
      throw ParseError(column, "'" + text + "' takes " + std::to_string(arity) + " argument" +
                                   (arity == 1 ? "" : "s") + ", found " +
                                   std::to_string(args.size()));
    }
    Node n;
    n.column = name.column;
    n.a = args[0];
    if (arity > 1) n.b = args[1];
    if (is_if) {
      n.kind = Node::Kind::kIf;
      n.c = args[2];
      RequireCondition(n.a, "as the first argument of 'if'");
      RequireNumber(n.b);
      RequireNumber(n.c);
    } else {
      n.kind = Node::Kind::kCall;
      n.function = function->function;
      for (int a : args) RequireNumber(a);
    }
    return Add(n);
  }

  std::string_view text_;
  const Scope& scope_;
  std::size_t pos_ = 0;
  Token token_;
  int depth_ = 0;
  Expression out_;
};

}  // namespace

Expression Parse(std::string_view text, const Scope& scope) { return Parser(text, scope).Run(); }

}  // namespace expr
}  // namespace nmpc
