#pragma once
// Rk4Step: the fixed-step discretisation  x+ = Phi(x, u, t0)  of one horizon
// interval with exact first and second derivatives.
//
// Phi takes nh classic Runge-Kutta 4 substeps of size h = dt / nh with u held
// constant (project spec, section 3.1; Butcher tableau of Kutta 1901):
//   k1 = f(s, u, t_i),            k2 = f(s + h/2 k1, u, t_i + h/2),
//   k3 = f(s + h/2 k2, u, t_i + h/2), k4 = f(s + h k3, u, t_i + h),
//   s <- s + h/6 (k1 + 2 k2 + 2 k3 + k4),   t_i = t0 + i h.
//
// Derivatives come only from the plant's AD kernels (Plant::Linearize and
// the weighted Hessians of f at the stages); nothing is nested over the
// whole step.
//  * Jacobian: every stage input y_j = (s_j, u) is an affine function of the
//    previous stage outputs, so dy_j/d(x,u) is propagated forward from the
//    stage Jacobians  dk_j/d(x,u) = [fx_j fu_j] dy_j/d(x,u).
//  * Hessian of lambda' Phi with respect to v = [x; u]: because the step is
//    a composition of f-evaluations and linear maps, it equals exactly
//        sum_j  J_j' * W_j * J_j,   J_j = dy_j/dv,  W_j = Hess_v(mu_j' f)(y_j),
//    where mu_j = d(lambda' Phi)/dk_j is the adjoint of stage j's output,
//    obtained by one reverse sweep (second-order adjoint / "edge pushing",
//    cf. Griewank & Walther, Evaluating Derivatives, 2008, ch. 4).
//
// Only the rows/columns S of W_j for the variables the plant is nonlinear in
// (NonlinearVariables, hessian_structure.h) can be nonzero, so the products
// use J_j restricted to those rows: sum_j J_j(S,:)' W_j(S,S) J_j(S,:). The
// stages' W_j(S,S) are asked for all at once
// (PlantHessianStructure::NonlinearWeightedHessians: AutoDiffPlant tapes the
// stages together on lanes), from plants that do not know their structure
// one Plant::WeightedHessianOnly per stage.
//
// The arithmetic runs on fixed-size Eigen matrices for the shipped plants'
// sizes (nx, nu) = (12, 4), (6, 2), (4, 1), (2, 1), and on dynamic-size ones
// for any other plant (the same template, instantiated with Eigen::Dynamic;
// cf. the fixed block-size specialisations of Ceres' Schur eliminator).
//
// Every result depends only on the arguments. The step keeps the stages of
// the last point it linearised at (x, u, t0): Linearize or WeightedHessian
// at that same point (Ipopt evaluates the constraint Jacobian and then the
// Hessian at the same iterate) reuses them instead of re-evaluating the
// plant, and at any other point linearises there first. So there is no
// call order to keep; a Hessian never belongs to a point other than its
// arguments.
//
// Ownership. The step holds its stage storage (one step per horizon
// interval); the plant's evaluation storage is the caller's PlantWorkspace
// (models/plant.h), passed to every call: one per thread, not per step (a
// transcription's thread slot, interval_workers.h), so that the tapes stay
// in that thread's cache whichever intervals it runs. The stage storage is
// allocated in the constructor; with a workspace made by the plant,
// Evaluate, Linearize and WeightedHessian do not allocate when their
// outputs are pre-sized.

#include <memory>

#include <Eigen/Core>

#include "nmpc_sim/models/plant.h"

namespace nmpc {

class Rk4Step {
 public:
  enum class Arithmetic {
    kFixedSizeWhereAvailable,  ///< fixed-size matrices for the sizes listed above
    kDynamicSize,              ///< always dynamic-size (for tests and new plants)
  };

  Rk4Step(const Plant& plant, double dt, int num_substeps,
          Arithmetic arithmetic = Arithmetic::kFixedSizeWhereAvailable);
  ~Rk4Step();
  Rk4Step(const Rk4Step&) = delete;
  Rk4Step& operator=(const Rk4Step&) = delete;

  int num_states() const { return nx_; }
  int num_controls() const { return nu_; }
  double dt() const { return dt_; }
  int num_substeps() const { return nh_; }
  /// True when this step runs on fixed-size matrices.
  bool fixed_size() const;

  /// x_next = Phi(x, u, t0). Does not disturb the remembered stages.
  void Evaluate(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t0,
                Eigen::VectorXd* x_next);

  /// Phi and its Jacobians A = dPhi/dx (nx x nx), B = dPhi/du (nx x nu) at
  /// (x, u, t0) (at the remembered point: copied from its stages).
  void Linearize(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t0,
                 Eigen::VectorXd* x_next, Eigen::MatrixXd* A, Eigen::MatrixXd* B);

  /// hessian = Hess_v(lambda' Phi)(x, u, t0) ((nx+nu) x (nx+nu)), from the
  /// stages of (x, u, t0) (the remembered ones when it is that point).
  void WeightedHessian(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                       double t0, const Eigen::VectorXd& lambda, Eigen::MatrixXd* hessian);

  class Impl;  // the size-templated arithmetic (rk4_step.cc)

 private:
  int nx_, nu_, nh_;
  double dt_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nmpc
