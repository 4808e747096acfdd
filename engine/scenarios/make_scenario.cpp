#include <stdexcept>

#include "engine/scenarios/joystick.hpp"
#include "engine/scenarios/scenario.hpp"

namespace hmco {

std::unique_ptr<Scenario> make_scenario(ScenarioKind kind, Lanes* lanes) {
  switch (kind) {
    case ScenarioKind::kJoystick: return std::make_unique<JoystickScenario>(lanes);
    case ScenarioKind::kSeesaw: break;
  }
  throw std::invalid_argument("make_scenario: scenario kind not available");
}

}  // namespace hmco
