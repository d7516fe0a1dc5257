#pragma once
// What a controller's registration (scenario/controller_registry.h) may ask
// of the scenario validator: the plant's sizes, what the reference holds,
// and the validator's located checks (each reports "path: expected ...,
// found ..." into the scenario's error list). Paths are full key paths
// (controller.N). Implemented by scenario_validate.cc.

#include <optional>
#include <string>
#include <vector>

#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

class ControllerChecks {
 public:
  virtual ~ControllerChecks() = default;

  virtual const Scenario& scenario() const = 0;
  virtual int nx() const = 0;  ///< the plant's states
  virtual int nu() const = 0;  ///< the plant's controls
  virtual bool reference_has_state() const = 0;
  virtual bool reference_has_control() const = 0;
  /// The last time of a table reference; nullopt for another reference.
  virtual std::optional<double> reference_table_end() const = 0;

  virtual void Error(const std::string& path, const std::string& message) = 0;
  virtual void Positive(const std::string& path, double v) = 0;
  virtual void PositiveInt(const std::string& path, int v, int max) = 0;
  virtual void FiniteVector(const std::string& path, const VectorSpec& v, int n,
                            const char* what) = 0;
  virtual void Bounds(const std::string& lower_path, const VectorSpec& lower,
                      const std::string& upper_path, const VectorSpec& upper, int n,
                      const char* what) = 0;
  /// definite: positive definite, else semidefinite.
  virtual void Weight(const std::string& path, const MatrixSpec& m, int n, bool definite,
                      bool required) = 0;
  virtual void Tolerance(const std::string& path, double v) = 0;
  virtual void Ipopt(const std::string& path, const IpoptSpec& spec) = 0;
  /// The run's samples at period dt, refused beyond ScenarioLimits::kMaxRows.
  virtual double CheckSamples(const std::string& path, double dt) = 0;

  // The optimal-control keys a controller shares with trajopt (`section`:
  // the key path of the section holding them).
  virtual void StateBoundsSupported(const std::string& section, const std::string& method,
                                    const VectorSpec& lower, const VectorSpec& upper) = 0;
  /// Compiled against the controller's model, each entry located.
  virtual void PathConstraints(const std::string& section, const std::string& method,
                               const std::vector<ConstraintSpec>& list,
                               const std::optional<SoftSpec>& x_soft, const VectorSpec& x_lower,
                               const VectorSpec& x_upper) = 0;
  /// RK4 steps per evaluation and NLP size of one solve.
  virtual void HorizonCost(const std::string& section, const std::string& method, int N,
                           int nh) = 0;
  virtual double NlpVariables(const std::string& method, int N) const = 0;
  /// The finite-horizon LQR keys (weights, tolerances, N, tables) and its
  /// window [t0, tf] within the run.
  virtual void FiniteHorizonLqr(const std::string& section, const FiniteHorizonLqrSpec& spec) = 0;
};

/// The per-state and per-control keys of a controller's spec written as
/// maps {name: value} (scenario_names.h), turned into positions.
class NamedVectors {
 public:
  virtual ~NamedVectors() = default;
  /// fill: the value of a name left out; nullopt: every name is required.
  virtual void States(const std::string& path, VectorSpec* v, std::optional<double> fill) = 0;
  virtual void Controls(const std::string& path, VectorSpec* v, std::optional<double> fill) = 0;
  virtual void StateWeight(const std::string& path, MatrixSpec* m) = 0;
  virtual void ControlWeight(const std::string& path, MatrixSpec* m) = 0;
};

}  // namespace nmpc
