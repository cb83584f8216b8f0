#pragma once

#include <cstdint>

namespace sonar::mapping {

/// Label of a multi-object cell that has none yet.
inline constexpr std::int16_t kNoLabel = -1;

/// Eq. (CMap_target), paper §3.1: take C if C >= CMap, else average. Marks the cell as target.
inline void updateTargetCell(std::uint8_t& semantic, float& confidence, float c) {
  confidence = c >= confidence ? c : 0.5f * (confidence + c);
  semantic = 1;
}

/// Eqs. (CMap_multi) and (SMap_multi), paper §3.1: a higher confidence takes the cell (label and
/// confidence); a lower one is averaged in only if the labels match; a tie leaves both as they
/// are (C >= CMap keeps CMap = C, and the label changes only for C > CMap).
inline void updateMultiCell(std::int16_t& label, float& confidence, std::int16_t l, float c) {
  if (c > confidence) {
    label = l;
    confidence = c;
  } else if (c < confidence && label == l) {
    confidence = 0.5f * (confidence + c);
  }
}

/// Eq. (V-update), paper §3.2: V <- (V^2 + S^2) / (V + S); 0 when both are 0.
inline float updateValueCell(float v, float s) {
  const float sum = v + s;
  return sum > 0.0f ? (v * v + s * s) / sum : 0.0f;
}

/// VLFM's confidence-weighted value fusion: the value moves to the score in proportion to the
/// view's weight w against the cell's confidence c, which grows toward the larger weights.
inline void updateValueCellWeighted(float& v, float& c, float s, float w) {
  const float sum = c + w;
  if (!(sum > 0.0f)) return;
  v = (c * v + w * s) / sum;
  c = (c * c + w * w) / sum;
}

}  // namespace sonar::mapping
