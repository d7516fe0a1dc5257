#pragma once
// EquationsPlant: a Plant whose right-hand side is given as expressions,
//
//   states:    [p, v]                 names, in order (x)
//   controls:  [u]                    names, in order (u)
//   params:    {mu: 1.5}              constants, in order
//   define:    {damp: mu*(1 - p^2)}   intermediates, evaluated in the order written
//   equations: {p: v, v: damp*v - p + u}   d/dt of every state, each exactly once
//
// compiled once (expr/compiled.h) into an instruction array with exact
// Jacobians and Hessians of mu' f and structural sparsity read off the
// expressions (both branches of every if/min/max/abs). Expressions may use
// the states, controls, params, the defines written before them, the time
// `t` and the constant `pi` (grammar: expr/parser.h; derivative conventions
// at switches and domain edges: expr/elementary.h). Whether f reads t is
// detected from the expressions (time_invariant()), not declared.
//
// The plant holds the compiled program (immutable, shared by its copies);
// an evaluation's registers are in the caller's workspace (MakeWorkspace:
// the program's Workspace, sized once), so the const methods may be called
// from several threads at once, each with its own workspace, and do not
// allocate.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "nmpc_sim/expr/compiled.h"
#include "nmpc_sim/models/hessian_structure.h"
#include "nmpc_sim/models/plant.h"

namespace nmpc {

struct EquationsSpec {
  std::vector<std::string> states;
  std::vector<std::string> controls;
  std::vector<std::pair<std::string, double>> params;          ///< in order
  std::vector<std::pair<std::string, std::string>> defines;    ///< name -> expression, in order
  std::vector<std::pair<std::string, std::string>> equations;  ///< state -> expression
  /// Units of the states and controls, in their order; empty means "1" for
  /// each (dimensionless or not stated).
  std::vector<std::string> state_units;
  std::vector<std::string> control_units;
};

/// A located error in an EquationsSpec: the section ("states", "controls",
/// "params", "define", "equations"), the entry's position in it and name,
/// and for an error inside an expression the 1-based column in it (0
/// otherwise).
class EquationsError : public std::invalid_argument {
 public:
  EquationsError(std::string section, int index, std::string key, int column, std::string message);
  const std::string& section() const { return section_; }
  int index() const { return index_; }
  const std::string& key() const { return key_; }
  int column() const { return column_; }
  /// The message without the location.
  const std::string& message() const { return message_; }

 private:
  std::string section_;
  int index_;
  std::string key_;
  int column_;
  std::string message_;
};

class EquationsPlant final : public Plant, public PlantHessianStructure {
 public:
  /// The scenario's plant.type of an equations plant.
  static constexpr const char* kTypeName = "equations";
  /// Throws EquationsError.
  explicit EquationsPlant(EquationsSpec spec);

  const EquationsSpec& spec() const { return spec_; }
  /// No expression reads t.
  bool time_invariant() const { return !compiled_->reads_time(); }
  /// Instructions after folding, sharing and dropping unused code.
  int num_instructions() const { return compiled_->num_instructions(); }

  /// The first expression (defines in order, then the equations in the
  /// order written) whose value at (x, u, t) is not finite, else the first
  /// equation with a non-finite derivative there; nothing if all are
  /// finite. The error names the expression (column 0).
  std::optional<EquationsError> FindNonFinite(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                              double t) const;

  const std::string& type_name() const override { return type_name_; }
  int num_states() const override { return static_cast<int>(spec_.states.size()); }
  int num_controls() const override { return static_cast<int>(spec_.controls.size()); }
  const std::vector<std::string>& state_names() const override { return spec_.states; }
  const std::vector<std::string>& control_names() const override { return spec_.controls; }
  const std::vector<std::string>& state_units() const override { return state_units_; }
  const std::vector<std::string>& control_units() const override { return control_units_; }
  /// The params in order, each admitting any finite value (their meaning is
  /// the user's).
  std::vector<ParameterInfo> parameters() const override;

  const std::vector<int>& nonlinear_variables() const override {
    return compiled_->nonlinear_variables();
  }
  const std::vector<std::vector<int>>& jacobian_structure() const override {
    return compiled_->jacobian_structure();
  }
  void NonlinearWeightedHessians(PlantWorkspace& ws, const Eigen::MatrixXd& X,
                                 const Eigen::VectorXd& u, const double* t,
                                 const Eigen::MatrixXd& Mu,
                                 Eigen::MatrixXd* hessians) const override;

 protected:
  std::unique_ptr<PlantWorkspace> DoMakeWorkspace() const override;
  void DoDynamics(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t,
                  Eigen::VectorXd* xdot) const override;
  void DoLinearize(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t,
                   Eigen::VectorXd* f, Eigen::MatrixXd* fx, Eigen::MatrixXd* fu) const override;
  void DoWeightedHessian(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                         double t, const Eigen::VectorXd& mu, Eigen::VectorXd* f,
                         Eigen::MatrixXd* jacobian, Eigen::MatrixXd* hessian) const override;
  void DoWeightedHessianOnly(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                             double t, const Eigen::VectorXd& mu,
                             Eigen::MatrixXd* hessian) const override;

 private:
  struct Workspace;

  EquationsSpec spec_;
  std::string type_name_ = kTypeName;
  std::vector<std::string> state_units_, control_units_;
  std::vector<expr::Instruction> all_code_;  // every define and equation, for FindNonFinite
  std::vector<int> define_roots_;            // per define, into all_code_
  std::vector<int> equation_roots_;          // per state, into all_code_
  std::vector<int> equation_entry_;          // per state, its index in spec_.equations
  std::shared_ptr<const expr::CompiledEquations> compiled_;
};

}  // namespace nmpc
