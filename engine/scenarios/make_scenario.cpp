#include <stdexcept>

#include "engine/scenarios/joystick.hpp"
#include "engine/scenarios/scenario.hpp"
#include "engine/scenarios/seesaw.hpp"

namespace hmco {

std::unique_ptr<Scenario> make_scenario(ScenarioKind kind, Lanes* lanes) {
  switch (kind) {
    case ScenarioKind::kJoystick: return std::make_unique<JoystickScenario>(lanes);
    case ScenarioKind::kSeesaw: return std::make_unique<SeesawScenario>(lanes);
  }
  throw std::invalid_argument("make_scenario: unknown scenario kind");
}

}  // namespace hmco
