#include "nmpc_sim/expr/compiled.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace nmpc {
namespace expr {

namespace {

std::uint64_t Bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

bool IsFunction(unsigned char op) { return op < kNumFunctions; }
bool IsUnaryFunction(unsigned char op) { return IsFunction(op) && Info(Function(op)).arity == 1; }

// Operands whose derivative flows into the result (never a condition).
bool DifferentiableA(unsigned char op) {
  return IsFunction(op) || op == kOpNeg || op == kOpAdd || op == kOpSub || op == kOpMul ||
         op == kOpDiv || op == kOpPowConst;
}
bool DifferentiableB(unsigned char op) {
  return (IsFunction(op) && !IsUnaryFunction(op)) || op == kOpAdd || op == kOpSub || op == kOpMul ||
         op == kOpDiv || op == kOpSelect;
}
bool DifferentiableC(unsigned char op) { return op == kOpSelect; }

std::vector<int> Union(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

}  // namespace

double EvaluateInstruction(const Instruction& in, const double* values, const double* x,
                           const double* u, double t) {
  const double a = in.a >= 0 ? values[in.a] : 0.0;
  const double b = in.b >= 0 ? values[in.b] : 0.0;
  switch (in.op) {
    case kOpConst:
      return in.k;
    case kOpState:
      return x[static_cast<int>(in.k)];
    case kOpControl:
      return u[static_cast<int>(in.k)];
    case kOpTime:
      return t;
    case kOpNeg:
      return -a;
    case kOpAdd:
      return a + b;
    case kOpSub:
      return a - b;
    case kOpMul:
      return a * b;
    case kOpDiv:
      return a / b;
    case kOpPowConst:
      return PowConstValue(a, in.k);
    case kOpLess:
      return a < b ? 1.0 : 0.0;
    case kOpLessEq:
      return a <= b ? 1.0 : 0.0;
    case kOpEqual:
      return a == b ? 1.0 : 0.0;
    case kOpNotEqual:
      return a != b ? 1.0 : 0.0;
    case kOpAnd:
      return a != 0.0 && b != 0.0 ? 1.0 : 0.0;
    case kOpOr:
      return a != 0.0 || b != 0.0 ? 1.0 : 0.0;
    case kOpNot:
      return a == 0.0 ? 1.0 : 0.0;
    case kOpSelect:
      return a != 0.0 ? b : values[in.c];
    default:
      break;
  }
  if (IsUnaryFunction(in.op)) return UnaryValue(Function(in.op), a);
  return BinaryValue(Function(in.op), a, b);
}

// --- ProgramBuilder -------------------------------------------------------------------------

int ProgramBuilder::Constant(double value) { return Emit(kOpConst, -1, -1, -1, value); }
int ProgramBuilder::State(int index) { return Emit(kOpState, -1, -1, -1, index); }
int ProgramBuilder::Control(int index) { return Emit(kOpControl, -1, -1, -1, index); }
int ProgramBuilder::Time() { return Emit(kOpTime); }

int ProgramBuilder::Emit(unsigned char op, int a, int b, int c, double k) {
  auto is_const = [&](int i) { return i < 0 || code_[static_cast<std::size_t>(i)].op == kOpConst; };
  auto value = [&](int i) { return i < 0 ? 0.0 : code_[static_cast<std::size_t>(i)].k; };
  if (op == kOpSelect && is_const(a)) return value(a) != 0.0 ? b : c;
  const bool input = op == kOpConst || op == kOpState || op == kOpControl || op == kOpTime;
  if (!input && is_const(a) && is_const(b) && is_const(c)) {
    const double values[3] = {value(a), value(b), value(c)};
    Instruction tmp{op, a >= 0 ? 0 : -1, b >= 0 ? 1 : -1, c >= 0 ? 2 : -1, k};
    return Constant(EvaluateInstruction(tmp, values, nullptr, nullptr, 0.0));
  }
  // IEEE addition and multiplication are commutative: one instruction for both orders.
  if ((op == kOpAdd || op == kOpMul || op == kOpEqual || op == kOpNotEqual || op == kOpAnd ||
       op == kOpOr || op == static_cast<unsigned char>(Function::kHypot)) &&
      a > b)
    std::swap(a, b);
  const auto key = std::make_tuple(op, a, b, c, Bits(k));
  const auto found = seen_.find(key);
  if (found != seen_.end()) return found->second;
  code_.push_back(Instruction{op, a, b, c, k});
  const int index = static_cast<int>(code_.size()) - 1;
  seen_.emplace(key, index);
  return index;
}

int ProgramBuilder::Lower(const Expression& e, const std::vector<int>& names) {
  std::vector<int> id(e.nodes.size(), -1);
  auto pow_of = [&](int base, int exponent) {
    const Instruction& ex = code_[static_cast<std::size_t>(exponent)];
    if (ex.op != kOpConst) return Emit(static_cast<unsigned char>(Function::kPow), base, exponent);
    if (ex.k == 0.0) return Constant(1.0);  // x^0 = 1 for every x (std::pow)
    if (ex.k == 1.0) return base;
    return Emit(kOpPowConst, base, -1, -1, ex.k);
  };
  for (std::size_t i = 0; i < e.nodes.size(); ++i) {
    const Node& n = e.nodes[i];
    const int a = n.a >= 0 ? id[static_cast<std::size_t>(n.a)] : -1;
    const int b = n.b >= 0 ? id[static_cast<std::size_t>(n.b)] : -1;
    const int c = n.c >= 0 ? id[static_cast<std::size_t>(n.c)] : -1;
    int r = -1;
    switch (n.kind) {
      case Node::Kind::kNumber:
        r = Constant(n.number);
        break;
      case Node::Kind::kName:
        r = names.at(static_cast<std::size_t>(n.name));
        break;
      case Node::Kind::kNegate:
        r = Emit(kOpNeg, a);
        break;
      case Node::Kind::kBinary:
        switch (n.op[0]) {
          case '+':
            r = Emit(kOpAdd, a, b);
            break;
          case '-':
            r = Emit(kOpSub, a, b);
            break;
          case '*':
            r = Emit(kOpMul, a, b);
            break;
          case '/':
            r = Emit(kOpDiv, a, b);
            break;
          default:
            r = pow_of(a, b);
            break;  // '^'
        }
        break;
      case Node::Kind::kCompare: {
        const std::string op(n.op);
        if (op == "<") r = Emit(kOpLess, a, b);
        else if (op == "<=") r = Emit(kOpLessEq, a, b);
        else if (op == ">") r = Emit(kOpLess, b, a);
        else if (op == ">=") r = Emit(kOpLessEq, b, a);
        else if (op == "==") r = Emit(kOpEqual, a, b);
        else r = Emit(kOpNotEqual, a, b);
        break;
      }
      case Node::Kind::kAnd:
        r = Emit(kOpAnd, a, b);
        break;
      case Node::Kind::kOr:
        r = Emit(kOpOr, a, b);
        break;
      case Node::Kind::kNot:
        r = Emit(kOpNot, a);
        break;
      case Node::Kind::kCall:
        if (n.function == Function::kPow) r = pow_of(a, b);
        else r = Emit(static_cast<unsigned char>(n.function), a, b);
        break;
      case Node::Kind::kIf:
        r = Emit(kOpSelect, a, b, c);
        break;
    }
    id[i] = r;
  }
  return id.at(static_cast<std::size_t>(e.root));
}

// --- CompiledEquations -----------------------------------------------------------------------

CompiledEquations::CompiledEquations(const std::vector<Instruction>& code,
                                     const std::vector<int>& outputs, int nx, int nu)
    : nx_(nx), nu_(nu), nv_(nx + nu) {
  const int total = static_cast<int>(code.size());
  // Keep only what the outputs need (values: conditions included).
  std::vector<char> live(static_cast<std::size_t>(total), 0);
  for (int o : outputs) live.at(static_cast<std::size_t>(o)) = 1;
  for (int i = total - 1; i >= 0; --i) {
    if (!live[static_cast<std::size_t>(i)]) continue;
    const Instruction& in = code[static_cast<std::size_t>(i)];
    for (int op : {in.a, in.b, in.c})
      if (op >= 0) live[static_cast<std::size_t>(op)] = 1;
  }
  std::vector<int> renumber(static_cast<std::size_t>(total), -1);
  for (int i = 0; i < total; ++i) {
    if (!live[static_cast<std::size_t>(i)]) continue;
    Code c;
    c.in = code[static_cast<std::size_t>(i)];
    for (int* op : {&c.in.a, &c.in.b, &c.in.c})
      if (*op >= 0) *op = renumber[static_cast<std::size_t>(*op)];
    renumber[static_cast<std::size_t>(i)] = static_cast<int>(code_.size());
    code_.push_back(c);
    reads_time_ = reads_time_ || c.in.op == kOpTime;
  }
  for (int o : outputs) outputs_.push_back(renumber[static_cast<std::size_t>(o)]);
  const int n = static_cast<int>(code_.size());

  // Structural supports over v (variable indices), through differentiable
  // operands only, for the instructions some output's derivative reaches.
  std::vector<char> reaches(static_cast<std::size_t>(n), 0);
  for (int o : outputs_) reaches[static_cast<std::size_t>(o)] = 1;
  for (int i = n - 1; i >= 0; --i) {
    if (!reaches[static_cast<std::size_t>(i)]) continue;
    const Instruction& in = code_[static_cast<std::size_t>(i)].in;
    if (DifferentiableA(in.op)) reaches[static_cast<std::size_t>(in.a)] = 1;
    if (DifferentiableB(in.op)) reaches[static_cast<std::size_t>(in.b)] = 1;
    if (DifferentiableC(in.op)) reaches[static_cast<std::size_t>(in.c)] = 1;
  }
  std::vector<std::vector<int>> support(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (!reaches[static_cast<std::size_t>(i)]) continue;
    const Instruction& in = code_[static_cast<std::size_t>(i)].in;
    std::vector<int>& s = support[static_cast<std::size_t>(i)];
    if (in.op == kOpState) s = {static_cast<int>(in.k)};
    if (in.op == kOpControl) s = {nx_ + static_cast<int>(in.k)};
    if (DifferentiableA(in.op)) s = Union(s, support[static_cast<std::size_t>(in.a)]);
    if (DifferentiableB(in.op)) s = Union(s, support[static_cast<std::size_t>(in.b)]);
    if (DifferentiableC(in.op)) s = Union(s, support[static_cast<std::size_t>(in.c)]);
  }
  auto has = [&](int i) { return i >= 0 && !support[static_cast<std::size_t>(i)].empty(); };

  // Tangent and curvature kinds; the nonlinear variables.
  std::vector<char> nonlinear(static_cast<std::size_t>(nv_), 0);
  for (int i = 0; i < n; ++i) {
    Code& c = code_[static_cast<std::size_t>(i)];
    if (support[static_cast<std::size_t>(i)].empty()) continue;
    const unsigned char op = c.in.op;
    if (op == kOpState || op == kOpControl) continue;
    const bool a = DifferentiableA(op) && has(c.in.a);
    const bool b = DifferentiableB(op) && op != kOpSelect && has(c.in.b);
    if (op == kOpSelect) c.tangent = kTangentSelect;
    else c.tangent = a && b ? kTangentAB : a ? kTangentA : kTangentB;
    bool curved_a = false, curved_b = false;
    if (op == kOpMul) {
      if (a && b) c.curvature = kCurveProduct;
      curved_a = curved_b = a && b;
    } else if (op == kOpDiv) {
      curved_b = b;
      curved_a = a && b;
      c.curvature = b ? (a ? kCurveAB : kCurveB) : kCurveNone;
    } else if (op == kOpPowConst || (IsFunction(op) && !Info(Function(op)).piecewise_linear)) {
      curved_a = a;
      curved_b = b;
      c.curvature = a && b ? kCurveAB : a ? kCurveA : kCurveB;
    }
    if (curved_a)
      for (int j : support[static_cast<std::size_t>(c.in.a)])
        nonlinear[static_cast<std::size_t>(j)] = 1;
    if (curved_b)
      for (int j : support[static_cast<std::size_t>(c.in.b)])
        nonlinear[static_cast<std::size_t>(j)] = 1;
  }
  for (int j = 0; j < nv_; ++j)
    if (nonlinear[static_cast<std::size_t>(j)]) nonlinear_.push_back(j);
  const int m = static_cast<int>(nonlinear_.size());
  position_.assign(static_cast<std::size_t>(nv_), -1);
  for (int j : nonlinear_) {
    position_[static_cast<std::size_t>(j)] = static_cast<int>(order_.size());
    order_.push_back(j);
  }
  for (int j = 0; j < nv_; ++j)
    if (!nonlinear[static_cast<std::size_t>(j)]) {
      position_[static_cast<std::size_t>(j)] = static_cast<int>(order_.size());
      order_.push_back(j);
    }

  // Support lists in positions (S first: the nonlinear ones are a prefix).
  for (int i = 0; i < n; ++i) {
    Code& c = code_[static_cast<std::size_t>(i)];
    std::vector<int> s;
    for (int j : support[static_cast<std::size_t>(i)])
      s.push_back(position_[static_cast<std::size_t>(j)]);
    std::sort(s.begin(), s.end());
    c.support_begin = static_cast<int>(support_.size());
    c.support_count = static_cast<int>(s.size());
    c.support_nonlinear =
        static_cast<int>(std::count_if(s.begin(), s.end(), [&](int p) { return p < m; }));
    auto in_support = [&](int operand, int p) {
      if (operand < 0) return false;
      for (int j : support[static_cast<std::size_t>(operand)])
        if (position_[static_cast<std::size_t>(j)] == p) return true;
      return false;
    };
    for (int p : s) {
      support_.push_back(p);
      membership_.push_back(static_cast<unsigned char>((in_support(c.in.a, p) ? 1 : 0) |
                                                       (in_support(c.in.b, p) ? 2 : 0)));
    }
  }
  for (int i = 0; i < n; ++i) {
    Code& c = code_[static_cast<std::size_t>(i)];
    auto nl_support = [&](int operand) {
      return operand >= 0 && code_[static_cast<std::size_t>(operand)].support_nonlinear > 0;
    };
    c.reverse_a = (c.tangent == kTangentA || c.tangent == kTangentAB) && nl_support(c.in.a);
    c.reverse_b = (c.tangent == kTangentB || c.tangent == kTangentAB) && nl_support(c.in.b);
  }
  for (int i = n - 1; i >= 0; --i)
    if (code_[static_cast<std::size_t>(i)].support_nonlinear > 0) reverse_order_.push_back(i);
  for (int o : outputs_) jacobian_structure_.push_back(support[static_cast<std::size_t>(o)]);
}

std::unique_ptr<CompiledEquations::Workspace> CompiledEquations::NewWorkspace() const {
  auto ws = std::make_unique<Workspace>();
  const std::size_t n = code_.size();
  ws->values.assign(n, 0.0);
  ws->partials.assign(n, Workspace::Partials{0, 0, 0, 0, 0});
  ws->adjoints.assign(n, 0.0);
  ws->tangents.assign(n * static_cast<std::size_t>(nv_), 0.0);
  ws->w.assign(nonlinear_.size() * nonlinear_.size(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Code& c = code_[i];
    if (c.support_count == 0) continue;
    if (c.in.op == kOpState)
      ws->tangents[i * nv_ + position_[static_cast<std::size_t>(c.in.k)]] = 1.0;
    if (c.in.op == kOpControl)
      ws->tangents[i * nv_ + position_[static_cast<std::size_t>(nx_ + c.in.k)]] = 1.0;
  }
  return ws;
}

void CompiledEquations::Evaluate(Workspace* ws, const double* x, const double* u, double t,
                                 double* f) const {
  double* values = ws->values.data();
  const int n = static_cast<int>(code_.size());
  for (int i = 0; i < n; ++i)
    values[i] = EvaluateInstruction(code_[static_cast<std::size_t>(i)].in, values, x, u, t);
  for (std::size_t i = 0; i < outputs_.size(); ++i) f[i] = values[outputs_[i]];
}

#define NMPC_EXPR_UNARY(FN, D)                     \
  case static_cast<unsigned char>(Function::FN): { \
    const Unary r = D(va);                         \
    v = r.v;                                       \
    p.da = r.d;                                    \
    p.daa = r.dd;                                  \
    break;                                         \
  }
#define NMPC_EXPR_BINARY(FN, D)                    \
  case static_cast<unsigned char>(Function::FN): { \
    const Binary r = D(va, vb);                    \
    v = r.v;                                       \
    p.da = r.da;                                   \
    p.db = r.db;                                   \
    p.daa = r.daa;                                 \
    p.dab = r.dab;                                 \
    p.dbb = r.dbb;                                 \
    break;                                         \
  }

void CompiledEquations::Forward(Workspace* ws, const double* x, const double* u, double t,
                                bool full) const {
  double* values = ws->values.data();
  double* tangents = ws->tangents.data();
  const int n = static_cast<int>(code_.size());
  const int nv = nv_;
  for (int i = 0; i < n; ++i) {
    const Code& c = code_[static_cast<std::size_t>(i)];
    const Instruction& in = c.in;
    const int count = full ? c.support_count : c.support_nonlinear;
    if (c.tangent == kTangentNone || count == 0) {
      values[i] = EvaluateInstruction(in, values, x, u, t);
      continue;
    }
    const double va = in.a >= 0 ? values[in.a] : 0.0;
    const double vb = in.b >= 0 ? values[in.b] : 0.0;
    Workspace::Partials& p = ws->partials[static_cast<std::size_t>(i)];
    double v = 0.0;
    switch (in.op) {
      case kOpNeg:
        v = -va;
        p.da = -1.0;
        break;
      case kOpAdd:
        v = va + vb;
        p.da = 1.0;
        p.db = 1.0;
        break;
      case kOpSub:
        v = va - vb;
        p.da = 1.0;
        p.db = -1.0;
        break;
      case kOpMul:
        v = va * vb;
        p.da = vb;
        p.db = va;
        p.dab = 1.0;
        break;
      case kOpDiv: {
        const Binary r = DivideD(va, vb);
        v = r.v;
        p.da = r.da;
        p.db = r.db;
        p.daa = r.daa;
        p.dab = r.dab;
        p.dbb = r.dbb;
        break;
      }
      case kOpPowConst: {
        const Unary r = PowConstD(va, in.k);
        v = r.v;
        p.da = r.d;
        p.daa = r.dd;
        break;
      }
      case kOpSelect:
        v = va != 0.0 ? vb : values[in.c];
        break;
        NMPC_EXPR_UNARY(kSin, SinD)
        NMPC_EXPR_UNARY(kCos, CosD)
        NMPC_EXPR_UNARY(kTan, TanD)
        NMPC_EXPR_UNARY(kAsin, AsinD)
        NMPC_EXPR_UNARY(kAcos, AcosD)
        NMPC_EXPR_UNARY(kAtan, AtanD)
        NMPC_EXPR_UNARY(kSinh, SinhD)
        NMPC_EXPR_UNARY(kCosh, CoshD)
        NMPC_EXPR_UNARY(kTanh, TanhD)
        NMPC_EXPR_UNARY(kExp, ExpD)
        NMPC_EXPR_UNARY(kLog, LogD)
        NMPC_EXPR_UNARY(kSqrt, SqrtD)
        NMPC_EXPR_UNARY(kAbs, AbsD)
        NMPC_EXPR_BINARY(kAtan2, Atan2D)
        NMPC_EXPR_BINARY(kPow, PowD)
        NMPC_EXPR_BINARY(kHypot, HypotD)
        NMPC_EXPR_BINARY(kMin, MinD)
        NMPC_EXPR_BINARY(kMax, MaxD)
      default:
        v = EvaluateInstruction(in, values, x, u, t);
        break;
    }
    values[i] = v;
    double* T = tangents + static_cast<std::size_t>(i) * nv;
    const int* s = support_.data() + c.support_begin;
    switch (c.tangent) {
      case kTangentA: {
        const double* ta = tangents + static_cast<std::size_t>(in.a) * nv;
        const double da = p.da;
        for (int k = 0; k < count; ++k) T[s[k]] = da * ta[s[k]];
        break;
      }
      case kTangentB: {
        const double* tb = tangents + static_cast<std::size_t>(in.b) * nv;
        const double db = p.db;
        for (int k = 0; k < count; ++k) T[s[k]] = db * tb[s[k]];
        break;
      }
      case kTangentAB: {
        const double* ta = tangents + static_cast<std::size_t>(in.a) * nv;
        const double* tb = tangents + static_cast<std::size_t>(in.b) * nv;
        const double da = p.da, db = p.db;
        if (std::isfinite(da) && std::isfinite(db)) {
          for (int k = 0; k < count; ++k) T[s[k]] = da * ta[s[k]] + db * tb[s[k]];
        } else {  // a non-finite partial multiplies only its own operand's support
          const unsigned char* in_ab = membership_.data() + c.support_begin;
          for (int k = 0; k < count; ++k) {
            double d = 0.0;
            if (in_ab[k] & 1) d += da * ta[s[k]];
            if (in_ab[k] & 2) d += db * tb[s[k]];
            T[s[k]] = d;
          }
        }
        break;
      }
      case kTangentSelect: {
        const double* tc = tangents + static_cast<std::size_t>(va != 0.0 ? in.b : in.c) * nv;
        for (int k = 0; k < count; ++k) T[s[k]] = tc[s[k]];
        break;
      }
      default:
        break;
    }
  }
}

#undef NMPC_EXPR_UNARY
#undef NMPC_EXPR_BINARY

void CompiledEquations::Reverse(Workspace* ws, const double* mu) const {
  const double* values = ws->values.data();
  const double* tangents = ws->tangents.data();
  double* adjoint = ws->adjoints.data();
  double* w = ws->w.data();
  const int m = static_cast<int>(nonlinear_.size());
  const int nv = nv_;
  std::fill(ws->adjoints.begin(), ws->adjoints.end(), 0.0);
  std::fill(ws->w.begin(), ws->w.end(), 0.0);
  for (std::size_t i = 0; i < outputs_.size(); ++i) adjoint[outputs_[i]] += mu[i];
  for (int i : reverse_order_) {
    const double abar = adjoint[i];
    if (abar == 0.0) continue;
    const Code& c = code_[static_cast<std::size_t>(i)];
    const Instruction& in = c.in;
    const Workspace::Partials& p = ws->partials[static_cast<std::size_t>(i)];
    if (c.tangent == kTangentSelect) {
      adjoint[values[in.a] != 0.0 ? in.b : in.c] += abar;
      continue;
    }
    if (c.reverse_a) adjoint[in.a] += p.da * abar;
    if (c.reverse_b) adjoint[in.b] += p.db * abar;
    if (c.curvature == kCurveNone) continue;
    const int count = c.support_nonlinear;
    const int* s = support_.data() + c.support_begin;
    const double* ta = in.a >= 0 ? tangents + static_cast<std::size_t>(in.a) * nv : nullptr;
    const double* tb = in.b >= 0 ? tangents + static_cast<std::size_t>(in.b) * nv : nullptr;
    switch (c.curvature) {
      case kCurveProduct:  // abar (ta tb' + tb ta')
        for (int k = 0; k < count; ++k) {
          const int r = s[k];
          const double ar = abar * tb[r], br = abar * ta[r];
          for (int l = 0; l <= k; ++l) w[r * m + s[l]] += ar * ta[s[l]] + br * tb[s[l]];
        }
        break;
      case kCurveA:
      case kCurveB: {
        const double* tt = c.curvature == kCurveA ? ta : tb;
        const double cc = abar * (c.curvature == kCurveA ? p.daa : p.dbb);
        for (int k = 0; k < count; ++k) {
          const double cr = cc * tt[s[k]];
          for (int l = 0; l <= k; ++l) w[s[k] * m + s[l]] += cr * tt[s[l]];
        }
        break;
      }
      case kCurveAB: {
        const double caa = abar * p.daa, cab = abar * p.dab, cbb = abar * p.dbb;
        if (std::isfinite(caa) && std::isfinite(cab) && std::isfinite(cbb)) {
          for (int k = 0; k < count; ++k) {
            const int r = s[k];
            const double ar = caa * ta[r] + cab * tb[r], br = cab * ta[r] + cbb * tb[r];
            for (int l = 0; l <= k; ++l) w[r * m + s[l]] += ar * ta[s[l]] + br * tb[s[l]];
          }
        } else {  // each term over its own operands' supports only
          const unsigned char* in_ab = membership_.data() + c.support_begin;
          for (int k = 0; k < count; ++k)
            for (int l = 0; l <= k; ++l) {
              const int r = s[k], q = s[l];
              const bool ra = in_ab[k] & 1, rb = in_ab[k] & 2, qa = in_ab[l] & 1, qb = in_ab[l] & 2;
              double d = 0.0;
              if (ra && qa) d += caa * ta[r] * ta[q];
              if (ra && qb) d += cab * ta[r] * tb[q];
              if (rb && qa) d += cab * tb[r] * ta[q];
              if (rb && qb) d += cbb * tb[r] * tb[q];
              w[r * m + q] += d;
            }
        }
        break;
      }
      default:
        break;
    }
  }
}

void CompiledEquations::Jacobian(Workspace* ws, const double* x, const double* u, double t,
                                 double* f, double* jacobian) const {
  Forward(ws, x, u, t, true);
  const int no = num_outputs();
  for (int i = 0; i < no; ++i) {
    const int o = outputs_[static_cast<std::size_t>(i)];
    f[i] = ws->values[static_cast<std::size_t>(o)];
    const double* T = ws->tangents.data() + static_cast<std::size_t>(o) * nv_;
    for (int j = 0; j < nv_; ++j) jacobian[j * no + i] = T[position_[static_cast<std::size_t>(j)]];
  }
}

void CompiledEquations::Hessian(Workspace* ws, const double* x, const double* u, double t,
                                const double* mu, double* f, double* jacobian, double* hessian,
                                bool over_nonlinear) const {
  if (jacobian) Jacobian(ws, x, u, t, f, jacobian);
  else Forward(ws, x, u, t, false);
  Reverse(ws, mu);
  const int m = static_cast<int>(nonlinear_.size());
  const double* w = ws->w.data();
  for (int p = 0; p < m; ++p)
    for (int q = 0; q <= p; ++q) {
      const double value = w[p * m + q];
      if (over_nonlinear) {
        hessian[q * m + p] = value;
        hessian[p * m + q] = value;
      } else {
        const int i = order_[static_cast<std::size_t>(p)], j = order_[static_cast<std::size_t>(q)];
        hessian[j * nv_ + i] = value;
        hessian[i * nv_ + j] = value;
      }
    }
}

}  // namespace expr
}  // namespace nmpc
