#pragma once
// AutoDiffPlant<Model>: a Plant whose derivatives come from Eigen's AutoDiff
// module applied to the model's one templated right-hand side.
//
// A Model provides
//   static constexpr int kNumStates, kNumControls;
//   using Parameters = ...;                     // plain struct with defaults
//   static const char* TypeName();
//   static std::vector<std::string> StateNames(), ControlNames();
//   static std::vector<ParameterInfo> Describe(const Parameters&);
//   static void Assign(const std::string& name, double value, Parameters*);
//   template <typename T>
//   static void Rhs(const Parameters&, const Eigen::Matrix<T, kNumStates, 1>& x,
//                   const Eigen::Matrix<T, kNumControls, 1>& u, double t,
//                   Eigen::Matrix<T, kNumStates, 1>* xdot);
//
// First derivatives use forward mode with a fixed-size derivative vector of
// length nx+nu; the Hessian of mu' f uses forward-over-forward mode (the
// nested scalar type's inner derivatives are the first-order directions and
// the outer derivatives differentiate them once more). Sizes are fixed at
// compile time so nothing is allocated on the heap per evaluation.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "nmpc_sim/models/plant.h"

namespace nmpc {

template <typename Model>
class AutoDiffPlant final : public Plant {
 public:
  static constexpr int kNx = Model::kNumStates;
  static constexpr int kNu = Model::kNumControls;
  static constexpr int kNv = kNx + kNu;
  using Parameters = typename Model::Parameters;
  using FirstOrder = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNv, 1>>;
  using SecondOrder = Eigen::AutoDiffScalar<Eigen::Matrix<FirstOrder, kNv, 1>>;

  explicit AutoDiffPlant(Parameters parameters = Parameters())
      : parameters_(parameters),
        type_name_(Model::TypeName()),
        state_names_(Model::StateNames()),
        control_names_(Model::ControlNames()) {}

  const Parameters& model_parameters() const { return parameters_; }
  const std::string& type_name() const override { return type_name_; }
  int num_states() const override { return kNx; }
  int num_controls() const override { return kNu; }
  const std::vector<std::string>& state_names() const override { return state_names_; }
  const std::vector<std::string>& control_names() const override { return control_names_; }
  std::vector<ParameterInfo> parameters() const override { return Model::Describe(parameters_); }

  void Dynamics(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t,
                Eigen::VectorXd* xdot) const override {
    Eigen::Matrix<double, kNx, 1> xs = x;
    Eigen::Matrix<double, kNu, 1> us = u;
    Eigen::Matrix<double, kNx, 1> out;
    Model::Rhs(parameters_, xs, us, t, &out);
    *xdot = out;
  }

  void Linearize(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t,
                 Eigen::VectorXd* f, Eigen::MatrixXd* fx,
                 Eigen::MatrixXd* fu) const override {
    Eigen::Matrix<FirstOrder, kNx, 1> xa;
    Eigen::Matrix<FirstOrder, kNu, 1> ua;
    for (int i = 0; i < kNx; ++i)
      xa(i) = FirstOrder(x(i), kNv, i);
    for (int j = 0; j < kNu; ++j)
      ua(j) = FirstOrder(u(j), kNv, kNx + j);
    Eigen::Matrix<FirstOrder, kNx, 1> out;
    Model::Rhs(parameters_, xa, ua, t, &out);
    f->resize(kNx);
    fx->resize(kNx, kNx);
    fu->resize(kNx, kNu);
    for (int i = 0; i < kNx; ++i) {
      (*f)(i) = out(i).value();
      const auto& d = out(i).derivatives();
      if (d.size() == 0) {  // a component independent of every input
        fx->row(i).setZero();
        fu->row(i).setZero();
      } else {
        fx->row(i) = d.template head<kNx>().transpose();
        fu->row(i) = d.template tail<kNu>().transpose();
      }
    }
  }

  void WeightedHessian(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                       double t, const Eigen::VectorXd& mu, Eigen::VectorXd* f,
                       Eigen::MatrixXd* jacobian,
                       Eigen::MatrixXd* hessian) const override {
    Eigen::Matrix<SecondOrder, kNx, 1> xa;
    Eigen::Matrix<SecondOrder, kNu, 1> ua;
    for (int i = 0; i < kNv; ++i) {
      const double value = i < kNx ? x(i) : u(i - kNx);
      SecondOrder s;
      s.value() = FirstOrder(value, kNv, i);
      s.derivatives().resize(kNv);
      for (int j = 0; j < kNv; ++j)
        s.derivatives()(j) = FirstOrder(i == j ? 1.0 : 0.0,
                                        Eigen::Matrix<double, kNv, 1>::Zero());
      if (i < kNx) xa(i) = s; else ua(i - kNx) = s;
    }
    Eigen::Matrix<SecondOrder, kNx, 1> out;
    Model::Rhs(parameters_, xa, ua, t, &out);
    f->resize(kNx);
    jacobian->resize(kNx, kNv);
    hessian->setZero(kNv, kNv);
    for (int i = 0; i < kNx; ++i) {
      (*f)(i) = out(i).value().value();
      const auto& d = out(i).derivatives();
      if (d.size() == 0) {
        jacobian->row(i).setZero();
        continue;
      }
      for (int j = 0; j < kNv; ++j) {
        (*jacobian)(i, j) = d(j).value();
        const auto& dd = d(j).derivatives();
        if (dd.size() != 0 && mu(i) != 0.0) hessian->col(j) += mu(i) * dd;
      }
    }
  }

 private:
  Parameters parameters_;
  std::string type_name_;
  std::vector<std::string> state_names_;
  std::vector<std::string> control_names_;
};

}  // namespace nmpc
