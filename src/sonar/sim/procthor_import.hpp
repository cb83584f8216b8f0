#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sonar/sim/scene.hpp"

namespace sonar::sim {

/// How a ProcTHOR house becomes a scene (docs/procthor.md).
struct ProcthorImportOptions {
  /// An unknown `assetId` becomes a 0.5 m wide `other` obstacle with a warning instead of an
  /// error.
  bool lenient = false;
  /// Objects on surfaces (`children`) are imported when their largest extent is at least this
  /// [m]; top-level objects always are.
  double min_child_size_m = 0.25;
  /// ProcTHOR walls are planes; ours are boxes of this thickness centred on them, and objects
  /// touching a wall are moved out of it.
  double wall_thickness_m = 0.1;
};

struct ProcthorImport {
  Scene scene;
  std::vector<std::string> warnings;  ///< One line each, naming the field.
};

/// Converts one ProcTHOR house (the JSON object of a house file or of one line of a
/// ProcTHOR-10K split): rooms, walls with door and window holes (closed fixtures in exterior
/// ones), objects by asset through the shipped asset table (data/procthor/). ProcTHOR's y-up
/// (x, y, z) becomes our z-up (x, z, y). Throws core::InputError naming `source` and the field
/// for a malformed house (missing `rooms`, a bad polygon, an unknown asset unless lenient).
ProcthorImport importProcthorHouse(const nlohmann::json& house, const std::string& source,
                                   const std::string& name,
                                   const ProcthorImportOptions& options = {});

/// One house of a ProcTHOR file.
struct ProcthorHouse {
  std::size_t index = 0;  ///< Line of a split file (from 0, blank lines skipped); 0 otherwise.
  const nlohmann::json* json = nullptr;
  std::string source;     ///< For errors: the path, or "path:line" in a split file.
  bool in_split = false;  ///< From a split file (JSON lines) rather than a house file.
};

/// Calls `visit` for each house of a ProcTHOR file: a single house JSON or a ProcTHOR-10K
/// split file of JSON lines, optionally gzipped. Stops early when `visit` returns false.
/// Throws core::InputError naming the file (and line) for unreadable or malformed JSON.
void forEachProcthorHouse(const std::string& path,
                          const std::function<bool(const ProcthorHouse&)>& visit);

/// The scene name of a house: the file's stem ("procthor_train_1"), with "_<index>" for a
/// house of a split file ("train_17" from train.jsonl.gz).
std::string procthorSceneName(const std::string& path, const ProcthorHouse& house);

/// Object type -> category of the mapping table (a goal category, a context label, `other`,
/// or `-` for types not imported); empty for a type the table does not list.
std::string procthorCategory(const std::string& object_type);

}  // namespace sonar::sim
