#pragma once
// TapeScalar<N, V>: records a model's Rhs as a list of elementary operations
// (a "tape") while computing values and forward tangents over N inputs; the
// Hessian of a weighted sum of the outputs then follows from one reverse
// sweep of scalar adjoints:
//
//   Hess_v(mu' f) = sum over nodes n of  abar_n * T_n' (d2 phi_n) T_n
//
// where phi_n is node n's elementary function of its (at most two) direct
// arguments, d2 phi_n its 2x2 local Hessian, T_n the tangents (gradients
// with respect to v) of those arguments, and abar_n = d(mu' f)/d(node n) the
// node's adjoint (Griewank & Walther, Evaluating Derivatives, 2nd ed., 2008,
// ch. 4; Gower & Mello, "A new framework for the computation of Hessians",
// Optim. Methods Softw. 27, 2012). Affine nodes (sums, differences, scaling)
// have no local Hessian and cost only their tangent; a product costs one
// symmetric rank-2 update. With the inputs ordered so that the M variables f
// is nonlinear in come first, the tangents' first M entries are all the
// update needs, and each node's structural support (the inputs it depends
// on, a bit set) limits the update to the rows and columns in that support:
// on the quadcopter 552 entries per evaluation instead of 3685.
//
// Tangents are computed only over each node's support, which is where they
// can be nonzero; the other entries read zero (a reused slot clears only
// the entries its previous node wrote and the new one does not).
//
// The value type V is double, or ad::Lanes<L> (lanes.h) to record one
// evaluation for L points at once: one node list, with values, partials and
// tangents per lane.
//
// Every TapeScalar that is a node carries the tape it is recorded on (as
// SparsityScalar carries its log), so a recording needs no global or
// per-thread "current tape": the kernel makes the inputs on its tape and
// every operation records on its arguments' one. A constant carries none.
// The tape belongs to the caller's workspace (AdKernels::Workspace) and
// keeps its storage across recordings; Preallocate sizes it up front, so
// that recordings no longer than that never allocate.

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/models/elementary_ad.h"
#include "nmpc_sim/models/lanes.h"

namespace nmpc {
namespace ad {

inline bool AllFinite(double v) { return std::isfinite(v); }
template <int L>
inline bool AllFinite(const Lanes<L>& v) {
  bool finite = true;
  for (int l = 0; l < L; ++l) finite = finite && std::isfinite(v[l]);
  return finite;
}
// d * t, but 0 where t is 0 (so that an infinite d does not make NaN there).
inline double TimesNonzero(double d, double t) { return t == 0.0 ? 0.0 : d * t; }
template <int L>
inline Lanes<L> TimesNonzero(const Lanes<L>& d, const Lanes<L>& t) {
  Lanes<L> r;
  for (int l = 0; l < L; ++l) r[l] = t[l] == 0.0 ? 0.0 : d[l] * t[l];
  return r;
}

// V is the value type: double, or Lanes<L> to record one evaluation for L
// points at once (the same operations, so one node list; values, partials
// and tangents per lane).
template <int N, typename V = double>
class HessianTape {
  static_assert(N >= 1 && N <= 64, "HessianTape: 1 to 64 inputs (bit sets)");

 public:
  // The fields every node uses come first (with lanes, an affine or product
  // node then touches only the leading cache lines).
  struct Node {
    int a = -1, b = -1;         // argument nodes (-1: none)
    std::uint64_t support = 0;  // inputs the node depends on (bit i: input i)
    /// kLinear: affine (no second partials); kProduct: a * b (daa = dbb = 0,
    /// dab = 1, not stored); kCurved: second partials daa, dab, dbb.
    enum Kind : std::uint8_t { kLinear, kProduct, kCurved } kind = kLinear;
    V da = 0, db = 0;             // first partials
    V daa = 0, dab = 0, dbb = 0;  // second partials: written (and read) only for kCurved
  };
  using Tangent = std::array<V, N>;

  /// Clears the tape and its divergence flag; tangents are kept for the
  /// first `width` inputs only (the rest are not maintained and must not be
  /// read), N by default. The storage is kept: a recording no longer than an
  /// earlier one (or than Preallocate's length) does not allocate.
  void Clear(int width = N) {
    size_ = 0;
    diverged_ = false;
    width_ = width;
    width_mask_ = width >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << width) - 1;
  }
  int width() const { return width_; }
  /// Makes the first n slots (zeroed, as a recording of n nodes leaves
  /// them), so that recordings of up to n nodes neither allocate nor touch
  /// fresh memory. Changes no result (a slot's earlier contents never do).
  void Preallocate(int n) {
    while (static_cast<int>(nodes_.size()) < n) AddSlot();
  }
  int size() const { return size_; }
  /// Set (by the TapeScalar comparisons) when a comparison's lanes answered
  /// differently during the current recording (lanes.h); never for double.
  bool diverged() const { return diverged_; }
  bool* diverged_flag() { return &diverged_; }
  const Node& node(int i) const { return nodes_[i]; }
  const Tangent& tangent(int i) const { return tangents_[i]; }

  /// An input: unit tangent in direction `position`.
  int Leaf(int position) {
    const int n = Grow();
    Tangent& t = tangents_[n];
    const std::uint64_t bit = std::uint64_t{1} << position;
    Prepare(n, bit & width_mask_);
    if (position < width_) t[position] = 1.0;
    Node& node = nodes_[n];
    node.a = node.b = -1;
    node.da = node.db = 0.0;
    node.kind = Node::kLinear;
    node.support = bit;
    return n;
  }
  int Unary(int a, const V& da, const V& daa) {
    const int n = LinearUnary(a, da);
    Node& node = nodes_[n];
    node.daa = daa;
    node.dab = node.dbb = 0.0;
    node.kind = Node::kCurved;
    return n;
  }
  /// An affine function of one node (no second partials).
  int LinearUnary(int a, const V& da) {
    const int n = Grow();
    Node& node = nodes_[n];
    node.a = a;
    node.b = -1;
    node.da = da;
    node.db = 0.0;
    node.kind = Node::kLinear;
    node.support = nodes_[a].support;
    Tangent& t = tangents_[n];
    const Tangent& ta = tangents_[a];
    Prepare(n, node.support & width_mask_);
    if (AllFinite(da)) {
      for (std::uint64_t bits = node.support & width_mask_; bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctzll(bits);
        t[i] = da * ta[i];
      }
    } else {  // an infinite partial (sqrt at 0) reaches the nonzero entries only
      for (std::uint64_t bits = node.support & width_mask_; bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctzll(bits);
        t[i] = TimesNonzero(da, ta[i]);
      }
    }
    return n;
  }
  int Binary(int a, int b, const V& da, const V& db, const V& daa, const V& dab, const V& dbb) {
    const int n = LinearBinary(a, b, da, db);
    Node& node = nodes_[n];
    node.daa = daa;
    node.dab = dab;
    node.dbb = dbb;
    node.kind = Node::kCurved;
    return n;
  }
  /// The product of two nodes: partials b, a; second partials 0, 1, 0.
  int Product(int a, int b, const V& va, const V& vb) {
    const int n = LinearBinary(a, b, vb, va);
    nodes_[n].kind = Node::kProduct;
    return n;
  }
  /// An affine function of two nodes (no second partials).
  int LinearBinary(int a, int b, const V& da, const V& db) {
    const int n = Grow();
    Node& node = nodes_[n];
    node.a = a;
    node.b = b;
    node.da = da;
    node.db = db;
    node.kind = Node::kLinear;
    node.support = nodes_[a].support | nodes_[b].support;
    Tangent& t = tangents_[n];
    const Tangent& ta = tangents_[a];
    const Tangent& tb = tangents_[b];
    Prepare(n, node.support & width_mask_);
    if (AllFinite(da) && AllFinite(db)) {
      for (std::uint64_t bits = node.support & width_mask_; bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctzll(bits);
        t[i] = da * ta[i] + db * tb[i];
      }
    } else {  // a non-finite partial reaches the entries its argument has only
      for (std::uint64_t bits = node.support & width_mask_; bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctzll(bits);
        t[i] = TimesNonzero(da, ta[i]) + TimesNonzero(db, tb[i]);
      }
    }
    return n;
  }

 private:
  // The tangent entries outside a node's support are zero. A slot keeps its
  // tangent between recordings, with the set of entries its last node wrote
  // (written_); before node n writes the entries `will_write`, only the
  // others of those are zeroed. A model's Rhs records the same operations
  // at every call, so a reused slot usually has nothing to zero (with lanes
  // an entry is L doubles, and the full-width clearing was most of the
  // recording's memory traffic).
  void Prepare(int n, std::uint64_t will_write) {
    Tangent& t = tangents_[n];
    for (std::uint64_t bits = written_[n] & ~will_write; bits != 0; bits &= bits - 1)
      t[__builtin_ctzll(bits)] = 0.0;
    written_[n] = will_write;
  }
  // A new node's index; the slots are reused from earlier recordings (they
  // are grown here, zeroed, before any reference into them is taken).
  int Grow() {
    if (size_ == static_cast<int>(nodes_.size())) AddSlot();
    return size_++;
  }
  void AddSlot() {
    nodes_.emplace_back();
    tangents_.emplace_back();
    for (V& entry : tangents_.back()) entry = 0.0;
    written_.push_back(0);
  }
  bool diverged_ = false;
  int width_ = N;
  std::uint64_t width_mask_ = N >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << N) - 1;
  int size_ = 0;
  std::vector<Node> nodes_;
  std::vector<Tangent> tangents_;
  std::vector<std::uint64_t> written_;  // per slot: the tangent entries that may be nonzero
};

template <int N, typename V = double>
struct TapeScalar {
  using Tape = HessianTape<N, V>;
  V v = 0.0;
  Tape* tape = nullptr;  ///< the tape node i is on; null for a constant
  int i = -1;            ///< tape node; -1 for a constant

  TapeScalar() = default;
  TapeScalar(const V& value) : v(value) {}  // NOLINT: constants convert implicitly
  /// Node `node` of `t` (t non-null, node >= 0), or a constant (node < 0).
  TapeScalar(const V& value, int node, Tape* t)
      : v(value), tape(node >= 0 ? t : nullptr), i(node) {}
  // With lanes, plain numbers convert as well (broadcast to every lane).
  template <
      typename D,
      std::enable_if_t<std::is_arithmetic<D>::value && !std::is_same<V, double>::value, int> = 0>
  TapeScalar(D value) : v(static_cast<double>(value)) {}  // NOLINT

  TapeScalar& operator+=(const TapeScalar& b) { return *this = *this + b; }
  TapeScalar& operator-=(const TapeScalar& b) { return *this = *this - b; }
  TapeScalar& operator*=(const TapeScalar& b) { return *this = *this * b; }
  TapeScalar& operator/=(const TapeScalar& b) { return *this = *this / b; }
};

// The value-type arguments of Apply take their type from the TapeScalar (so
// that plain numbers convert to lanes).
template <typename T>
using NonDeduced = typename std::common_type<T>::type;

// A nonlinear unary function with value `value` and derivatives d1, d2.
template <int N, typename V>
inline TapeScalar<N, V> Apply(const TapeScalar<N, V>& a, const NonDeduced<V>& value,
                              const NonDeduced<V>& d1, const NonDeduced<V>& d2) {
  if (a.i < 0) return TapeScalar<N, V>(value);
  return TapeScalar<N, V>(value, a.tape->Unary(a.i, d1, d2), a.tape);
}
// A binary function; constants fold into unary nodes.
template <int N, typename V>
inline TapeScalar<N, V> Apply(const TapeScalar<N, V>& a, const TapeScalar<N, V>& b,
                              const NonDeduced<V>& value, const NonDeduced<V>& da,
                              const NonDeduced<V>& db, const NonDeduced<V>& daa,
                              const NonDeduced<V>& dab, const NonDeduced<V>& dbb) {
  if (a.i < 0 && b.i < 0) return TapeScalar<N, V>(value);
  if (b.i < 0) return TapeScalar<N, V>(value, a.tape->Unary(a.i, da, daa), a.tape);
  if (a.i < 0) return TapeScalar<N, V>(value, b.tape->Unary(b.i, db, dbb), b.tape);
  return TapeScalar<N, V>(value, a.tape->Binary(a.i, b.i, da, db, daa, dab, dbb), a.tape);
}

// An affine function of one argument (slope d1), or of two (slopes da, db).
template <int N, typename V>
inline TapeScalar<N, V> ApplyLinear(const TapeScalar<N, V>& a, const NonDeduced<V>& value,
                                    const NonDeduced<V>& d1) {
  if (a.i < 0) return TapeScalar<N, V>(value);
  return TapeScalar<N, V>(value, a.tape->LinearUnary(a.i, d1), a.tape);
}
template <int N, typename V>
inline TapeScalar<N, V> ApplyLinear(const TapeScalar<N, V>& a, const TapeScalar<N, V>& b,
                                    const NonDeduced<V>& value, const NonDeduced<V>& da,
                                    const NonDeduced<V>& db) {
  if (a.i < 0 && b.i < 0) return TapeScalar<N, V>(value);
  if (b.i < 0) return TapeScalar<N, V>(value, a.tape->LinearUnary(a.i, da), a.tape);
  if (a.i < 0) return TapeScalar<N, V>(value, b.tape->LinearUnary(b.i, db), b.tape);
  return TapeScalar<N, V>(value, a.tape->LinearBinary(a.i, b.i, da, db), a.tape);
}

template <int N, typename V>
inline TapeScalar<N, V> operator+(const TapeScalar<N, V>& a) {
  return a;
}
template <int N, typename V>
inline TapeScalar<N, V> operator-(const TapeScalar<N, V>& a) {
  return ApplyLinear(a, -a.v, -1.0);
}
template <int N, typename V>
inline TapeScalar<N, V> operator+(const TapeScalar<N, V>& a, const TapeScalar<N, V>& b) {
  if (b.i < 0) return TapeScalar<N, V>(a.v + b.v, a.i, a.tape);  // same derivatives as a
  if (a.i < 0) return TapeScalar<N, V>(a.v + b.v, b.i, b.tape);
  return ApplyLinear(a, b, a.v + b.v, 1.0, 1.0);
}
template <int N, typename V>
inline TapeScalar<N, V> operator-(const TapeScalar<N, V>& a, const TapeScalar<N, V>& b) {
  if (b.i < 0) return TapeScalar<N, V>(a.v - b.v, a.i, a.tape);
  return ApplyLinear(a, b, a.v - b.v, 1.0, -1.0);
}
template <int N, typename V>
inline TapeScalar<N, V> operator*(const TapeScalar<N, V>& a, const TapeScalar<N, V>& b) {
  if (a.i < 0 || b.i < 0) return ApplyLinear(a, b, a.v * b.v, b.v, a.v);  // by a constant
  return TapeScalar<N, V>(a.v * b.v, a.tape->Product(a.i, b.i, a.v, b.v), a.tape);
}
template <int N, typename V>
inline TapeScalar<N, V> operator/(const TapeScalar<N, V>& a, const TapeScalar<N, V>& b) {
  const V q = a.v / b.v, inv = 1.0 / b.v;
  if (b.i < 0) return ApplyLinear(a, q, inv);  // by a constant
  return Apply(a, b, q, inv, -q * inv, 0.0, -inv * inv, 2.0 * q * inv * inv);
}
template <int N, typename V>
inline TapeScalar<N, V> operator+(const TapeScalar<N, V>& a, double c) {
  return TapeScalar<N, V>(a.v + c, a.i, a.tape);
}
template <int N, typename V>
inline TapeScalar<N, V> operator+(double c, const TapeScalar<N, V>& a) {
  return TapeScalar<N, V>(c + a.v, a.i, a.tape);
}
template <int N, typename V>
inline TapeScalar<N, V> operator-(const TapeScalar<N, V>& a, double c) {
  return TapeScalar<N, V>(a.v - c, a.i, a.tape);
}
template <int N, typename V>
inline TapeScalar<N, V> operator-(double c, const TapeScalar<N, V>& a) {
  return ApplyLinear(a, c - a.v, -1.0);
}
template <int N, typename V>
inline TapeScalar<N, V> operator*(const TapeScalar<N, V>& a, double c) {
  return ApplyLinear(a, a.v * c, c);
}
template <int N, typename V>
inline TapeScalar<N, V> operator*(double c, const TapeScalar<N, V>& a) {
  return ApplyLinear(a, c * a.v, c);
}
template <int N, typename V>
inline TapeScalar<N, V> operator/(const TapeScalar<N, V>& a, double c) {
  return ApplyLinear(a, a.v / c, 1.0 / c);
}
template <int N, typename V>
inline TapeScalar<N, V> operator/(double c, const TapeScalar<N, V>& a) {
  const V q = c / a.v, inv = 1.0 / a.v;
  return Apply(a, q, -q * inv, 2.0 * q * inv * inv);
}

// Comparisons compare the values; with lanes, a disagreement between the
// lanes raises the recording's divergence flag (lanes.h). Two constants
// cannot disagree: every constant comes from doubles, broadcast to every
// lane, so only operands on a tape can.
template <int N, typename V, typename Op>
inline bool CompareValues(const TapeScalar<N, V>& a, const TapeScalar<N, V>& b, Op op) {
  HessianTape<N, V>* t = a.tape ? a.tape : b.tape;
  bool constants_disagree = false;  // (not possible; see above)
  return Compare(a.v, b.v, op, t ? t->diverged_flag() : &constants_disagree);
}
#define NMPC_AD_TAPE_COMPARE(op, functor)                                         \
  template <int N, typename V>                                                    \
  inline bool operator op(const TapeScalar<N, V>& a, const TapeScalar<N, V>& b) { \
    return CompareValues(a, b, functor());                                        \
  }                                                                               \
  template <int N, typename V>                                                    \
  inline bool operator op(const TapeScalar<N, V>& a, double b) {                  \
    return CompareValues(a, TapeScalar<N, V>(V(b)), functor());                   \
  }                                                                               \
  template <int N, typename V>                                                    \
  inline bool operator op(double a, const TapeScalar<N, V>& b) {                  \
    return CompareValues(TapeScalar<N, V>(V(a)), b, functor());                   \
  }
NMPC_AD_TAPE_COMPARE(<, std::less<>)
NMPC_AD_TAPE_COMPARE(>, std::greater<>)
NMPC_AD_TAPE_COMPARE(<=, std::less_equal<>)
NMPC_AD_TAPE_COMPARE(>=, std::greater_equal<>)
NMPC_AD_TAPE_COMPARE(==, std::equal_to<>)
NMPC_AD_TAPE_COMPARE(!=, std::not_equal_to<>)
#undef NMPC_AD_TAPE_COMPARE

// The elementary functions, from the one table (elementary_ad.h).
#define NMPC_AD_TAPE_UNARY(name, entry)                                         \
  template <int N, typename V>                                                  \
  inline TapeScalar<N, V> name(const TapeScalar<N, V>& a) {                     \
    const auto r = TabulateUnary(a.v, [](double x) { return expr::entry(x); }); \
    return Apply(a, r.v, r.d, r.dd);                                            \
  }
NMPC_AD_UNARY_FUNCTIONS(NMPC_AD_TAPE_UNARY)
#undef NMPC_AD_TAPE_UNARY
#define NMPC_AD_TAPE_BINARY(name, entry)                                                           \
  template <int N, typename V>                                                                     \
  inline TapeScalar<N, V> name(const TapeScalar<N, V>& a, const TapeScalar<N, V>& b) {             \
    const auto r = TabulateBinary(a.v, b.v, [](double x, double y) { return expr::entry(x, y); }); \
    return Apply(a, b, r.v, r.da, r.db, r.daa, r.dab, r.dbb);                                      \
  }
NMPC_AD_BINARY_FUNCTIONS(NMPC_AD_TAPE_BINARY)
#undef NMPC_AD_TAPE_BINARY

/// abs(x) = x >= 0 ? x : -x (the table's convention: d abs(0) = +1).
template <int N, typename V>
inline TapeScalar<N, V> abs(const TapeScalar<N, V>& a) {
  return a < 0.0 ? -a : a;
}
/// x^c for a constant c: 0 and 1 are identities, 2 a product (exact).
template <int N, typename V>
inline TapeScalar<N, V> pow(const TapeScalar<N, V>& a, double c) {
  if (c == 0.0) return TapeScalar<N, V>(1.0);
  if (c == 1.0) return a;
  if (c == 2.0) return a * a;
  const auto r = TabulateUnary(a.v, [c](double x) { return expr::PowConstD(x, c); });
  return Apply(a, r.v, r.d, r.dd);
}
/// a^b; a constant exponent (no tape node) is the constant case.
template <int N, typename V>
inline TapeScalar<N, V> pow(const TapeScalar<N, V>& a, const TapeScalar<N, V>& b) {
  if (b.i < 0) {
    const auto r = TabulateBinary(a.v, b.v, [](double x, double c) {
      const expr::Unary u = expr::PowConstD(x, c);
      return expr::Binary{u.v, u.d, 0.0, u.dd, 0.0, 0.0};
    });
    return Apply(a, r.v, r.da, r.daa);
  }
  const auto r = TabulateBinary(a.v, b.v, [](double x, double y) { return expr::PowD(x, y); });
  return Apply(a, b, r.v, r.da, r.db, r.daa, r.dab, r.dbb);
}

}  // namespace ad
}  // namespace nmpc

namespace Eigen {
template <int N, typename V>
struct NumTraits<nmpc::ad::TapeScalar<N, V>> : NumTraits<double> {
  using Real = nmpc::ad::TapeScalar<N, V>;
  using NonInteger = nmpc::ad::TapeScalar<N, V>;
  using Nested = nmpc::ad::TapeScalar<N, V>;
  using Literal = double;
  enum { IsComplex = 0, RequireInitialization = 1, ReadCost = 1, AddCost = 4, MulCost = 8 };
};
}  // namespace Eigen
