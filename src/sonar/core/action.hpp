#pragma once

#include <optional>
#include <string_view>

namespace sonar::core {

/// Habitat ObjectNav's discrete actions.
enum class Action { kStop = 0, kMoveForward = 1, kTurnLeft = 2, kTurnRight = 3 };

inline std::string_view actionName(Action action) {
  switch (action) {
    case Action::kStop:
      return "STOP";
    case Action::kMoveForward:
      return "MOVE_FORWARD";
    case Action::kTurnLeft:
      return "TURN_LEFT";
    case Action::kTurnRight:
      return "TURN_RIGHT";
  }
  return "UNKNOWN";
}

inline std::optional<Action> actionFromName(std::string_view name) {
  for (Action a : {Action::kStop, Action::kMoveForward, Action::kTurnLeft, Action::kTurnRight}) {
    if (actionName(a) == name) return a;
  }
  return std::nullopt;
}

}  // namespace sonar::core
