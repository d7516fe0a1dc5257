#pragma once
// TapeScalar<N>: records a model's Rhs as a list of elementary operations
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
// The tape is per thread (TapeScalar<N>::tape points at the active one) and
// keeps its storage across calls; AdKernels sizes the constructing thread's
// tape up front, so evaluations there never allocate.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace nmpc {
namespace ad {

template <int N>
class HessianTape {
 public:
  struct Node {
    int a = -1, b = -1;                  // argument nodes (-1: none)
    double da = 0, db = 0;               // first partials
    double daa = 0, dab = 0, dbb = 0;    // second partials
    std::uint64_t support = 0;           // inputs the node depends on (bit i: input i)
  };
  using Tangent = std::array<double, N>;

  /// Clears the tape; tangents are kept for the first `width` inputs only
  /// (the rest are left undefined), N by default.
  void Clear(int width = N) {
    nodes_.clear();
    tangents_.clear();
    width_ = width;
  }
  int width() const { return width_; }
  void Reserve(int n) {
    nodes_.reserve(n);
    tangents_.reserve(n);
  }
  int size() const { return static_cast<int>(nodes_.size()); }
  const Node& node(int i) const { return nodes_[i]; }
  const Tangent& tangent(int i) const { return tangents_[i]; }

  /// An input: unit tangent in direction `position`.
  int Leaf(int position) {
    Tangent t{};
    if (position < width_) t[position] = 1.0;
    Node n;
    n.support = std::uint64_t{1} << position;
    return Push(n, t);
  }
  int Unary(int a, double da, double daa) {
    Node n;
    n.a = a;
    n.da = da;
    n.daa = daa;
    n.support = nodes_[a].support;
    Tangent t;
    const Tangent& ta = tangents_[a];
    for (int i = 0; i < width_; ++i) t[i] = da * ta[i];
    return Push(n, t);
  }
  int Binary(int a, int b, double da, double db, double daa, double dab, double dbb) {
    Node n;
    n.a = a;
    n.b = b;
    n.da = da;
    n.db = db;
    n.daa = daa;
    n.dab = dab;
    n.dbb = dbb;
    n.support = nodes_[a].support | nodes_[b].support;
    Tangent t;
    const Tangent& ta = tangents_[a];
    const Tangent& tb = tangents_[b];
    for (int i = 0; i < width_; ++i) t[i] = da * ta[i] + db * tb[i];
    return Push(n, t);
  }

 private:
  int Push(const Node& n, const Tangent& t) {
    nodes_.push_back(n);
    tangents_.push_back(t);
    return static_cast<int>(nodes_.size()) - 1;
  }
  int width_ = N;
  std::vector<Node> nodes_;
  std::vector<Tangent> tangents_;
};

template <int N>
struct TapeScalar {
  double v = 0.0;
  int i = -1;  ///< tape node; -1 for a constant

  TapeScalar() = default;
  TapeScalar(double value) : v(value) {}  // NOLINT: constants convert implicitly
  TapeScalar(double value, int node) : v(value), i(node) {}

  /// The tape operations record on (set by the kernel for its thread).
  static inline thread_local HessianTape<N>* tape = nullptr;

  TapeScalar& operator+=(const TapeScalar& b) { return *this = *this + b; }
  TapeScalar& operator-=(const TapeScalar& b) { return *this = *this - b; }
  TapeScalar& operator*=(const TapeScalar& b) { return *this = *this * b; }
  TapeScalar& operator/=(const TapeScalar& b) { return *this = *this / b; }
};

// A nonlinear unary function with value `value` and derivatives d1, d2.
template <int N>
inline TapeScalar<N> Apply(const TapeScalar<N>& a, double value, double d1, double d2) {
  if (a.i < 0) return TapeScalar<N>(value);
  return TapeScalar<N>(value, TapeScalar<N>::tape->Unary(a.i, d1, d2));
}
// A binary function; constants fold into unary nodes.
template <int N>
inline TapeScalar<N> Apply(const TapeScalar<N>& a, const TapeScalar<N>& b, double value,
                           double da, double db, double daa, double dab, double dbb) {
  if (a.i < 0 && b.i < 0) return TapeScalar<N>(value);
  HessianTape<N>& t = *TapeScalar<N>::tape;
  if (b.i < 0) return TapeScalar<N>(value, t.Unary(a.i, da, daa));
  if (a.i < 0) return TapeScalar<N>(value, t.Unary(b.i, db, dbb));
  return TapeScalar<N>(value, t.Binary(a.i, b.i, da, db, daa, dab, dbb));
}

template <int N>
inline TapeScalar<N> operator+(const TapeScalar<N>& a) {
  return a;
}
template <int N>
inline TapeScalar<N> operator-(const TapeScalar<N>& a) {
  return Apply(a, -a.v, -1.0, 0.0);
}
template <int N>
inline TapeScalar<N> operator+(const TapeScalar<N>& a, const TapeScalar<N>& b) {
  if (b.i < 0) return TapeScalar<N>(a.v + b.v, a.i);  // same derivatives as a
  if (a.i < 0) return TapeScalar<N>(a.v + b.v, b.i);
  return Apply(a, b, a.v + b.v, 1.0, 1.0, 0.0, 0.0, 0.0);
}
template <int N>
inline TapeScalar<N> operator-(const TapeScalar<N>& a, const TapeScalar<N>& b) {
  if (b.i < 0) return TapeScalar<N>(a.v - b.v, a.i);
  return Apply(a, b, a.v - b.v, 1.0, -1.0, 0.0, 0.0, 0.0);
}
template <int N>
inline TapeScalar<N> operator*(const TapeScalar<N>& a, const TapeScalar<N>& b) {
  return Apply(a, b, a.v * b.v, b.v, a.v, 0.0, 1.0, 0.0);
}
template <int N>
inline TapeScalar<N> operator/(const TapeScalar<N>& a, const TapeScalar<N>& b) {
  const double q = a.v / b.v, inv = 1.0 / b.v;
  return Apply(a, b, q, inv, -q * inv, 0.0, -inv * inv, 2.0 * q * inv * inv);
}
template <int N>
inline TapeScalar<N> operator+(const TapeScalar<N>& a, double c) {
  return TapeScalar<N>(a.v + c, a.i);
}
template <int N>
inline TapeScalar<N> operator+(double c, const TapeScalar<N>& a) {
  return TapeScalar<N>(c + a.v, a.i);
}
template <int N>
inline TapeScalar<N> operator-(const TapeScalar<N>& a, double c) {
  return TapeScalar<N>(a.v - c, a.i);
}
template <int N>
inline TapeScalar<N> operator-(double c, const TapeScalar<N>& a) {
  return Apply(a, c - a.v, -1.0, 0.0);
}
template <int N>
inline TapeScalar<N> operator*(const TapeScalar<N>& a, double c) {
  return Apply(a, a.v * c, c, 0.0);
}
template <int N>
inline TapeScalar<N> operator*(double c, const TapeScalar<N>& a) {
  return Apply(a, c * a.v, c, 0.0);
}
template <int N>
inline TapeScalar<N> operator/(const TapeScalar<N>& a, double c) {
  return Apply(a, a.v / c, 1.0 / c, 0.0);
}
template <int N>
inline TapeScalar<N> operator/(double c, const TapeScalar<N>& a) {
  const double q = c / a.v, inv = 1.0 / a.v;
  return Apply(a, q, -q * inv, 2.0 * q * inv * inv);
}

#define NMPC_AD_TAPE_COMPARE(op)                                                         \
  template <int N>                                                                       \
  inline bool operator op(const TapeScalar<N>& a, const TapeScalar<N>& b) {              \
    return a.v op b.v;                                                                   \
  }                                                                                      \
  template <int N>                                                                       \
  inline bool operator op(const TapeScalar<N>& a, double b) {                            \
    return a.v op b;                                                                     \
  }                                                                                      \
  template <int N>                                                                       \
  inline bool operator op(double a, const TapeScalar<N>& b) {                            \
    return a op b.v;                                                                     \
  }
NMPC_AD_TAPE_COMPARE(<)
NMPC_AD_TAPE_COMPARE(>)
NMPC_AD_TAPE_COMPARE(<=)
NMPC_AD_TAPE_COMPARE(>=)
NMPC_AD_TAPE_COMPARE(==)
NMPC_AD_TAPE_COMPARE(!=)
#undef NMPC_AD_TAPE_COMPARE

template <int N>
inline TapeScalar<N> sin(const TapeScalar<N>& a) {
  const double s = std::sin(a.v);
  return Apply(a, s, std::cos(a.v), -s);
}
template <int N>
inline TapeScalar<N> cos(const TapeScalar<N>& a) {
  const double c = std::cos(a.v);
  return Apply(a, c, -std::sin(a.v), -c);
}
template <int N>
inline TapeScalar<N> tan(const TapeScalar<N>& a) {
  const double t = std::tan(a.v), d1 = 1.0 + t * t;
  return Apply(a, t, d1, 2.0 * t * d1);
}
template <int N>
inline TapeScalar<N> asin(const TapeScalar<N>& a) {
  const double q = 1.0 / (1.0 - a.v * a.v), d1 = std::sqrt(q);
  return Apply(a, std::asin(a.v), d1, a.v * q * d1);
}
template <int N>
inline TapeScalar<N> acos(const TapeScalar<N>& a) {
  const double q = 1.0 / (1.0 - a.v * a.v), d1 = std::sqrt(q);
  return Apply(a, std::acos(a.v), -d1, -a.v * q * d1);
}
template <int N>
inline TapeScalar<N> atan(const TapeScalar<N>& a) {
  const double d1 = 1.0 / (1.0 + a.v * a.v);
  return Apply(a, std::atan(a.v), d1, -2.0 * a.v * d1 * d1);
}
template <int N>
inline TapeScalar<N> sinh(const TapeScalar<N>& a) {
  const double s = std::sinh(a.v);
  return Apply(a, s, std::cosh(a.v), s);
}
template <int N>
inline TapeScalar<N> cosh(const TapeScalar<N>& a) {
  const double c = std::cosh(a.v);
  return Apply(a, c, std::sinh(a.v), c);
}
template <int N>
inline TapeScalar<N> tanh(const TapeScalar<N>& a) {
  const double t = std::tanh(a.v), d1 = 1.0 - t * t;
  return Apply(a, t, d1, -2.0 * t * d1);
}
template <int N>
inline TapeScalar<N> exp(const TapeScalar<N>& a) {
  const double e = std::exp(a.v);
  return Apply(a, e, e, e);
}
template <int N>
inline TapeScalar<N> log(const TapeScalar<N>& a) {
  const double inv = 1.0 / a.v;
  return Apply(a, std::log(a.v), inv, -inv * inv);
}
template <int N>
inline TapeScalar<N> sqrt(const TapeScalar<N>& a) {
  const double s = std::sqrt(a.v), d1 = 0.5 / s;
  return Apply(a, s, d1, -0.5 * d1 / a.v);
}
template <int N>
inline TapeScalar<N> abs(const TapeScalar<N>& a) {
  return a.v < 0.0 ? -a : a;
}
template <int N>
inline TapeScalar<N> pow(const TapeScalar<N>& a, double p) {
  if (p == 0.0) return TapeScalar<N>(1.0);
  if (p == 1.0) return a;
  if (p == 2.0) return a * a;
  const double y = std::pow(a.v, p - 2.0);
  return Apply(a, std::pow(a.v, p), p * y * a.v, p * (p - 1.0) * y);
}
template <int N>
inline TapeScalar<N> pow(const TapeScalar<N>& a, const TapeScalar<N>& b) {
  return exp(b * log(a));
}
template <int N>
inline TapeScalar<N> atan2(const TapeScalar<N>& y, const TapeScalar<N>& x) {
  TapeScalar<N> r = atan(y / x);  // same derivatives; the value from atan2
  r.v = std::atan2(y.v, x.v);
  return r;
}

}  // namespace ad
}  // namespace nmpc

namespace Eigen {
template <int N>
struct NumTraits<nmpc::ad::TapeScalar<N>> : NumTraits<double> {
  using Real = nmpc::ad::TapeScalar<N>;
  using NonInteger = nmpc::ad::TapeScalar<N>;
  using Nested = nmpc::ad::TapeScalar<N>;
  using Literal = double;
  enum { IsComplex = 0, RequireInitialization = 1, ReadCost = 1, AddCost = 4, MulCost = 8 };
};
}  // namespace Eigen
