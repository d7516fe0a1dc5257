#pragma once
// Open-loop control: u(t) read from the control part of a Reference (the
// flatness feed-forward u_ref(t), or a tabulated control linearly
// interpolated in time), evaluated continuously like the notebooks'
// InterpArray block. The state is ignored. A NominalTrajectory source with a
// zero-order-hold control (a direct-transcription or direct-shooting plan)
// is replayed held, and its knots are the law's break times.

#include <memory>
#include <string>
#include <vector>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/references/nominal_trajectory.h"
#include "nmpc_sim/references/reference.h"

namespace nmpc {

class OpenLoopController final : public Controller {
 public:
  /// controller.type of a scenario (runner/controllers/open_loop_entry.cc).
  static constexpr const char kTypeName[] = "open_loop";
  explicit OpenLoopController(std::shared_ptr<const Reference> source)
      : source_(std::move(source)) {}
  const std::string& type_name() const override {
    static const std::string name = kTypeName;
    return name;
  }
  int num_controls() const override { return source_->num_controls(); }
  double sample_period() const override { return 0.0; }
  void Compute(double t, const Eigen::VectorXd&, Eigen::VectorXd* u) override {
    source_->Control(t, u);
  }
  std::vector<double> break_times() const override {
    const auto* nominal = dynamic_cast<const NominalTrajectory*>(source_.get());
    if (!nominal || nominal->control() != NominalControl::kZeroOrder) return {};
    return std::vector<double>(nominal->times().data(),
                               nominal->times().data() + nominal->times().size());
  }

 private:
  std::shared_ptr<const Reference> source_;
};

}  // namespace nmpc
