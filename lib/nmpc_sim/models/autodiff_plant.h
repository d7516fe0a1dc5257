#pragma once
// AutoDiffPlant<Model>: a Plant whose exact derivatives come from automatic
// differentiation (ad_kernels.h) of the model's one templated right-hand side.
//
// A Model provides
//   static constexpr int kNumStates, kNumControls;
//   using Parameters = ...;                     // plain struct with defaults
//   static const char* TypeName();
//   static std::vector<std::string> StateNames(), ControlNames();
//   static std::vector<std::string> StateUnits(), ControlUnits();  // same orders
//   static std::vector<ParameterInfo> Describe(const Parameters&);
//   static void Assign(const std::string& name, double value, Parameters*);
//   static constexpr bool kTimeInvariant = true;  // optional: Rhs ignores t (checked)
//   // optional, where the equations are singular (Plant::SingularityMargin):
//   static double SingularityMargin(const Parameters&, const Eigen::Matrix<double, kNumStates,
//   1>&); static const char* SingularityDescription(); template <typename T> static void Rhs(const
//   Parameters&, const Eigen::Matrix<T, kNumStates, 1>& x,
//                   const Eigen::Matrix<T, kNumControls, 1>& u, double t,
//                   Eigen::Matrix<T, kNumStates, 1>* xdot);
//
// Derivatives come from AdKernels<Model> (ad_kernels.h) on small
// fixed-size scalar types (gradient_scalar.h, tape_ad.h): the Jacobian by
// forward mode, the Hessian of mu' f from a taped pass, a reverse sweep and
// rank updates restricted to the variables f is nonlinear in (found exactly,
// once, by a sparsity probe of Rhs). The plant holds only the model's
// parameters and that structure; the tapes, adjoints and lane counters are
// in its Workspace (one AdKernels<Model>::Workspace, sized by
// MakeWorkspace), so nothing is allocated per evaluation and a Model needs
// no workspace code of its own.

#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/common/checks.h"
#include "nmpc_sim/models/ad_kernels.h"
#include "nmpc_sim/models/hessian_structure.h"
#include "nmpc_sim/models/plant.h"

namespace nmpc {

template <typename Model>
class AutoDiffPlant final : public Plant, public PlantHessianStructure {
 public:
  static constexpr int kNx = Model::kNumStates;
  static constexpr int kNu = Model::kNumControls;
  static constexpr int kNv = kNx + kNu;
  using Parameters = typename Model::Parameters;

  explicit AutoDiffPlant(Parameters parameters = Parameters())
      : parameters_(parameters),
        type_name_(Model::TypeName()),
        state_names_(Model::StateNames()),
        control_names_(Model::ControlNames()),
        state_units_(Model::StateUnits()),
        control_units_(Model::ControlUnits()),
        kernels_(parameters_) {}

  const Parameters& model_parameters() const { return parameters_; }
  const std::string& type_name() const override { return type_name_; }
  int num_states() const override { return kNx; }
  int num_controls() const override { return kNu; }
  const std::vector<std::string>& state_names() const override { return state_names_; }
  const std::vector<std::string>& control_names() const override { return control_names_; }
  const std::vector<std::string>& state_units() const override { return state_units_; }
  const std::vector<std::string>& control_units() const override { return control_units_; }
  std::vector<ParameterInfo> parameters() const override { return Model::Describe(parameters_); }

  /// The plant's PlantWorkspace: the kernels' (on cache lines of its own, so
  /// that workspaces used by different threads share none).
  class alignas(64) Workspace final : public PlantWorkspace {
   public:
    typename AdKernels<Model>::Workspace kernels;
  };

  /// How ws's NonlinearWeightedHessians calls were evaluated (lanes or one
  /// point at a time; cumulative, for tests and benchmarks).
  const typename AdKernels<Model>::LaneCounts& lane_counts(const PlantWorkspace& ws) const {
    return CheckedWorkspace<Workspace>(ws).kernels.lane_counts;
  }

  /// The variables of v = [x; u] that f is nonlinear in (the only nonzero
  /// rows/columns of WeightedHessian).
  const std::vector<int>& nonlinear_variables() const override {
    return kernels_.nonlinear_variables();
  }
  const std::vector<std::vector<int>>& jacobian_structure() const override {
    return kernels_.jacobian_structure();
  }
  void NonlinearWeightedHessians(PlantWorkspace& ws, const Eigen::MatrixXd& X,
                                 const Eigen::VectorXd& u, const double* t,
                                 const Eigen::MatrixXd& Mu,
                                 Eigen::MatrixXd* hessians) const override {
    kernels_.NonlinearWeightedHessians(parameters_, CheckedWorkspace<Workspace>(ws).kernels, X, u,
                                       t, Mu, hessians);
  }

  double SingularityMargin(const Eigen::VectorXd& x) const override {
    if constexpr (HasSingularity<Model>::value) {
      if (x.size() != kNx) return 1.0;
      const Eigen::Matrix<double, kNx, 1> xs = x;
      return Model::SingularityMargin(parameters_, xs);
    } else {
      return 1.0;
    }
  }
  std::string SingularityDescription() const override {
    if constexpr (HasSingularity<Model>::value) return Model::SingularityDescription();
    else return "";
  }

 protected:
  std::unique_ptr<PlantWorkspace> DoMakeWorkspace() const override {
    auto ws = std::make_unique<Workspace>();
    kernels_.PrepareWorkspace(&ws->kernels);
    return ws;
  }

  void DoDynamics(PlantWorkspace& /*ws*/, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                  double t, Eigen::VectorXd* xdot) const override {
    Eigen::Matrix<double, kNx, 1> xs = x;
    Eigen::Matrix<double, kNu, 1> us = u;
    Eigen::Matrix<double, kNx, 1> out;
    Model::Rhs(parameters_, xs, us, t, &out);
    *xdot = out;
  }

  void DoLinearize(PlantWorkspace& /*ws*/, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                   double t, Eigen::VectorXd* f, Eigen::MatrixXd* fx,
                   Eigen::MatrixXd* fu) const override {
    kernels_.Linearize(parameters_, x, u, t, f, fx, fu);  // forward mode: no tape
  }

  void DoWeightedHessian(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                         double t, const Eigen::VectorXd& mu, Eigen::VectorXd* f,
                         Eigen::MatrixXd* jacobian, Eigen::MatrixXd* hessian) const override {
    kernels_.WeightedHessian(parameters_, static_cast<Workspace&>(ws).kernels, x, u, t, mu, f,
                             jacobian, hessian);
  }

  void DoWeightedHessianOnly(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                             double t, const Eigen::VectorXd& mu,
                             Eigen::MatrixXd* hessian) const override {
    kernels_.WeightedHessianOnly(parameters_, static_cast<Workspace&>(ws).kernels, x, u, t, mu,
                                 hessian);
  }

 private:
  template <typename M, typename = void>
  struct HasSingularity : std::false_type {};
  template <typename M>
  struct HasSingularity<M, std::void_t<decltype(M::SingularityDescription())>> : std::true_type {};

  Parameters parameters_;
  std::string type_name_;
  std::vector<std::string> state_names_;
  std::vector<std::string> control_names_;
  std::vector<std::string> state_units_;
  std::vector<std::string> control_units_;
  AdKernels<Model> kernels_;
};

}  // namespace nmpc
