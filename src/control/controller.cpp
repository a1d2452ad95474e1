// Controllers' runs (see foresight/control/controller.hpp).
#include "foresight/control/controller.hpp"

namespace foresight {
namespace {

/// The run of a controller without memory: its step, whatever the time.
class StatelessRun final : public ControllerRun {
 public:
  explicit StatelessRun(const StatelessController& c) : controller_(c) {}
  WheelCommand step(const ProximityReadings& p, double /*t_s*/) override {
    return controller_.step(p);
  }

 private:
  const StatelessController& controller_;
};

}  // namespace

std::unique_ptr<ControllerRun> StatelessController::start() const {
  return std::make_unique<StatelessRun>(*this);
}

}  // namespace foresight
