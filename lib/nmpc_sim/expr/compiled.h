#pragma once
// Expressions compiled once into a flat instruction array (static single
// assignment: instruction i reads only instructions before it), evaluated
// with exact first and second derivatives and no string or tree walking and
// no heap allocation per evaluation (the caller's Workspace holds all
// storage).
//
// Inputs are the states x (nx), the controls u (nu) and the time t; the
// parameters are constants. Lowering folds constants (an operation whose
// operands are all constants is evaluated at compile time with the same
// arithmetic; if() with a constant condition keeps only the branch taken),
// shares identical operations (value numbering: the same operation on the
// same operands is one instruction), and drops what no output needs. The
// derivatives are with respect to v = [x; u]:
//
//  * Jacobian (forward mode): the tangent T_i = d(value_i)/dv of every
//    instruction, T_i = sum_k (d phi_i / d a_k) T_{a_k}, stored dense but
//    computed only over the instruction's structural support (the variables
//    it depends on; the other entries stay zero).
//  * Hessian of mu' f over v: the forward tangents, one reverse sweep of
//    adjoints abar_i (abar_out = mu), and for every instruction with nonzero
//    second partials the symmetric rank update
//      H += abar_i * sum_{k,l} (d2 phi_i / d a_k d a_l) T_{a_k} T_{a_l}'
//    (the second-order chain rule; Griewank & Walther, Evaluating
//    Derivatives, 2nd ed., SIAM 2008, section 5.4, "forward-over-reverse"
//    collapsed to one sweep because the tangents over all variables are
//    kept). The tangents and updates span only the variables f is nonlinear
//    in (S, numbered first), so Hessian-only evaluations use m = |S| wide
//    tangents.
//
// Structure is read off the instruction graph, never from sampled values:
// an instruction depends on the union of its differentiable operands'
// variables (both branches of if/min/max/abs, never the condition of an
// if, which only selects); a variable is nonlinear when it is in the
// support of an operand of an instruction with a nonzero second partial
// (products of two non-constant operands, the curved functions, x^c with
// c != 1, division by a non-constant) that some output's derivative can
// reach. abs, min, max and if are piecewise linear: they add no curvature.
// reads_time() says whether any needed instruction reads t (so 0*t counts:
// no algebraic simplification).
//
// At a point where a local partial is not finite (sqrt at 0, atan2 at the
// origin, pow(x, y) at x <= 0, see elementary.h) the affected derivative
// entries come out +-Inf or NaN: they are reported, never replaced.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "nmpc_sim/expr/elementary.h"
#include "nmpc_sim/expr/parser.h"

namespace nmpc {
namespace expr {

/// Instruction codes: the functions of elementary.h (same numbers), then
/// the rest.
enum Op : unsigned char {
  kOpConst = kNumFunctions,
  kOpState,     ///< x[k]
  kOpControl,   ///< u[k]
  kOpTime,      ///< t
  kOpNeg,       ///< -a
  kOpAdd,       ///< a + b
  kOpSub,       ///< a - b
  kOpMul,       ///< a * b
  kOpDiv,       ///< a / b
  kOpPowConst,  ///< a ^ k
  kOpLess,      ///< a < b (1 or 0)
  kOpLessEq,    ///< a <= b
  kOpEqual,     ///< a == b
  kOpNotEqual,  ///< a != b
  kOpAnd,       ///< a && b
  kOpOr,        ///< a || b
  kOpNot,       ///< !a
  kOpSelect,    ///< a ? b : c
};

struct Instruction {
  unsigned char op = kOpConst;
  int a = -1, b = -1, c = -1;
  double k = 0.0;  ///< kOpConst: the value; kOpPowConst: the exponent; kOpState/Control: index
};

/// Builds the instruction list: inputs, constants, and lowered parse trees.
class ProgramBuilder {
 public:
  int Constant(double value);
  int State(int index);
  int Control(int index);
  int Time();
  /// Adds one instruction (folded and shared where possible); returns its index.
  int Emit(unsigned char op, int a = -1, int b = -1, int c = -1, double k = 0.0);
  /// Lowers a parsed expression; `names[i]` is the instruction that scope
  /// name i stands for. Returns the instruction of the root.
  int Lower(const Expression& e, const std::vector<int>& names);

  const std::vector<Instruction>& instructions() const { return code_; }

 private:
  std::vector<Instruction> code_;
  std::map<std::tuple<unsigned char, int, int, int, std::uint64_t>, int> seen_;
};

/// The value of one instruction given the values before it.
double EvaluateInstruction(const Instruction& in, const double* values, const double* x,
                           const double* u, double t);

class CompiledEquations {
 public:
  /// `code` from a ProgramBuilder; `outputs` the instructions whose values
  /// are f (in order); only what they need is kept.
  CompiledEquations(const std::vector<Instruction>& code, const std::vector<int>& outputs, int nx,
                    int nu);

  int num_states() const { return nx_; }
  int num_controls() const { return nu_; }
  int num_variables() const { return nv_; }
  int num_outputs() const { return static_cast<int>(outputs_.size()); }
  int num_instructions() const { return static_cast<int>(code_.size()); }

  /// Sorted indices into v of the variables f is nonlinear in.
  const std::vector<int>& nonlinear_variables() const { return nonlinear_; }
  /// Per output, the sorted indices into v it depends on.
  const std::vector<std::vector<int>>& jacobian_structure() const { return jacobian_structure_; }
  /// Whether any output reads t (the expressions are time-varying).
  bool reads_time() const { return reads_time_; }

  /// All storage of one evaluation; one per user (an EquationsPlant
  /// workspace), used by one thread at a time.
  class Workspace {
   private:
    friend class CompiledEquations;
    struct Partials {
      double da, db, daa, dab, dbb;
    };
    std::vector<double> values, tangents, adjoints, w;
    std::vector<Partials> partials;
  };
  std::unique_ptr<Workspace> NewWorkspace() const;

  /// f(x, u, t) into f (num_outputs()).
  void Evaluate(Workspace* ws, const double* x, const double* u, double t, double* f) const;
  /// f and J = df/dv (column-major, num_outputs() x nv).
  void Jacobian(Workspace* ws, const double* x, const double* u, double t, double* f,
                double* jacobian) const;
  /// Hess_v(mu' f). `f` and `jacobian` are both given or both null (then the
  /// tangents are m wide). With `over_nonlinear` the Hessian is the m x m
  /// block over nonlinear_variables() (column-major, every entry written);
  /// otherwise nv x nv with the entries outside S x S left as they are (the
  /// caller zeroes them).
  void Hessian(Workspace* ws, const double* x, const double* u, double t, const double* mu,
               double* f, double* jacobian, double* hessian, bool over_nonlinear) const;

 private:
  enum TangentKind : unsigned char {
    kTangentNone,
    kTangentA,
    kTangentB,
    kTangentAB,
    kTangentSelect
  };
  enum CurvatureKind : unsigned char { kCurveNone, kCurveProduct, kCurveA, kCurveB, kCurveAB };
  struct Code {
    Instruction in;
    unsigned char tangent = kTangentNone;
    unsigned char curvature = kCurveNone;
    bool reverse_a = false, reverse_b = false;  ///< adjoint flows to a / b (over S)
    int support_begin = 0, support_count = 0;   ///< positions, S first, ascending
    int support_nonlinear = 0;                  ///< how many of them are in S (a prefix)
  };

  void Forward(Workspace* ws, const double* x, const double* u, double t, bool full) const;
  void Reverse(Workspace* ws, const double* mu) const;

  int nx_, nu_, nv_;
  std::vector<Code> code_;
  std::vector<int> outputs_;
  std::vector<int> support_;               // concatenated support lists (positions)
  std::vector<unsigned char> membership_;  // parallel to support_: bit 0 in a, bit 1 in b
  std::vector<int> reverse_order_;         // instructions with support in S, last first
  std::vector<int> order_;                 // position -> variable index
  std::vector<int> position_;              // variable index -> position
  std::vector<int> nonlinear_;
  std::vector<std::vector<int>> jacobian_structure_;
  bool reads_time_ = false;
};

}  // namespace expr
}  // namespace nmpc
