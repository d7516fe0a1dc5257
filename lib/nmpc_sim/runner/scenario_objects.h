#pragma once
// Builds the run-time objects a validated scenario describes: the plant, the
// reference, the initial state and the controller. Data flows one way:
// Scenario (validated) -> objects; nothing here reads YAML.

#include <memory>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/controllers/finite_horizon_lqr_controller.h"
#include "nmpc_sim/models/plant.h"
#include "nmpc_sim/references/nominal_trajectory.h"
#include "nmpc_sim/references/reference.h"
#include "nmpc_sim/scenario/scenario.h"
#include "nmpc_sim/simulation/disturbance.h"

namespace nmpc {

std::unique_ptr<Plant> BuildPlant(const Scenario& scenario);

/// The plant with the scenario's disturbances (simulation/disturbance.h),
/// random ones drawn from RandomStream(simulation.seed, "disturbances[i]");
/// null when the scenario has none.
std::shared_ptr<const DisturbedPlant> BuildDisturbedPlant(const Scenario& scenario,
                                                          std::shared_ptr<const Plant> plant);

/// The controller's internal model (controller.model; the plant's own
/// section when absent): what the controller and the reference believe.
std::unique_ptr<Plant> BuildControllerModel(const Scenario& scenario);

/// Null when reference.type is none.
std::shared_ptr<const Reference> BuildReference(const Scenario& scenario, const Plant& plant);

Eigen::VectorXd BuildInitialState(const Scenario& scenario, const Reference* reference);

/// The reference sampled every 10 ms over [t0, tf] as a nominal trajectory
/// (cubic: knot derivatives f(x_ref, u_ref)).
NominalTrajectory NominalFromReference(const Reference& reference, const Plant& plant, double t0,
                                       double tf, NominalInterpolation interpolation);

/// Control bounds from a scenario's u_lower / u_upper (unset: -inf / +inf);
/// empty when neither is set.
ControlBounds MakeControlBounds(const VectorSpec& lower, const VectorSpec& upper, int nu);

/// A finite-horizon LQR tracking `nominal` over [t0, tf] with the spec's
/// weights and cross weight N, its law clipped to `bounds`. With
/// `scenario` (the controller, not a trajopt replay), the spec's
/// desired_file (xd, ud) and weights_file (Q(t), R(t)) are read too, their
/// paths relative to the scenario file.
std::unique_ptr<Controller> MakeFiniteHorizonLqr(std::shared_ptr<const Plant> plant,
                                                 std::shared_ptr<const NominalTrajectory> nominal,
                                                 const FiniteHorizonLqrSpec& spec, double t0,
                                                 double tf, const ControlBounds& bounds,
                                                 const Scenario* scenario = nullptr);

/// A table reference from a CSV: a t column, then every state and/or every
/// control of `plant` (by name), linear between rows.
std::shared_ptr<const Reference> MakeTableReference(const std::string& file, const Plant& plant);

/// Q(t), R(t) of `problem`: Q and R with the diagonal entries the CSV
/// `file` schedules (columns Q_<state>, R_<control> over its t column;
/// linear between rows, held beyond them).
void ScheduleWeights(const std::string& file, const Plant& plant, FiniteHorizonLqrProblem* problem,
                     const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

/// `model` is the controller's internal model (BuildControllerModel).
std::unique_ptr<Controller> BuildController(const Scenario& scenario, const Plant& model,
                                            std::shared_ptr<const Reference> reference);

}  // namespace nmpc
