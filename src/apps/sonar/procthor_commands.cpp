#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "apps/sonar/commands.hpp"
#include "sonar/core/error.hpp"
#include "sonar/sim/procthor_import.hpp"
#include "sonar/sim/scene_io.hpp"

namespace sonar::apps {

namespace fs = std::filesystem;

namespace {

struct ImportOptions {
  std::string input, out;
  std::optional<std::size_t> index;
  bool all = false;
  sim::ProcthorImportOptions import;
};

/// Imports one house and writes it; returns a summary line.
std::string importOne(const sim::ProcthorHouse& house, const std::string& name,
                      const std::string& out, const sim::ProcthorImportOptions& options) {
  const sim::ProcthorImport result =
      sim::importProcthorHouse(*house.json, house.source, name, options);
  for (const auto& w : result.warnings) std::cerr << "warning: " << w << "\n";
  sim::saveScene(result.scene, out);
  return "wrote " + out + ": " + std::to_string(result.scene.rooms.size()) + " rooms, " +
         std::to_string(result.scene.walls.size()) + " walls, " +
         std::to_string(result.scene.objects.size()) + " objects";
}

int runImport(const ImportOptions& o) {
  if (o.all && o.index) throw core::InputError("--index", "", "cannot be combined with --all");
  if (o.all) {
    fs::create_directories(o.out);
    int written = 0, failed = 0;
    sim::forEachProcthorHouse(o.input, [&](const sim::ProcthorHouse& house) {
      const std::string name = sim::procthorSceneName(o.input, house);
      try {
        std::cout << importOne(house, name, (fs::path(o.out) / (name + ".json")).string(), o.import)
                  << "\n";
        ++written;
      } catch (const core::InputError& e) {
        std::cerr << "skipped: " << e.what() << "\n";
        ++failed;
      }
      return true;
    });
    std::cout << "imported " << written << " houses into " << o.out << ", skipped " << failed
              << "\n";
    if (written == 0) throw core::InputError(o.input, "", "no house could be imported");
    return 0;
  }
  requireParentDir(o.out, "--out");
  const std::size_t wanted = o.index.value_or(0);
  bool found = false;
  sim::forEachProcthorHouse(o.input, [&](const sim::ProcthorHouse& house) {
    if (house.index != wanted) return true;
    if (house.in_split && !o.index)
      throw core::InputError(o.input, "", "a split file of many houses: give --index N or --all");
    std::cout << importOne(house, sim::procthorSceneName(o.input, house), o.out, o.import) << "\n";
    found = true;
    return false;
  });
  if (!found)
    throw core::InputError("--index", "", "the file has no house " + std::to_string(wanted));
  return 0;
}

}  // namespace

void addProcthorImport(CLI::App& scene, Action& action) {
  auto o = std::make_shared<ImportOptions>();
  CLI::App* cmd = scene.add_subcommand(
      "import-procthor", "Convert ProcTHOR houses (a house JSON or a ProcTHOR-10K split file)");
  cmd->add_option("house", o->input, "ProcTHOR house JSON, or split file (.jsonl[.gz])")
      ->required();
  cmd->add_option("--out", o->out, "Scene JSON (a folder with --all)")->required();
  cmd->add_option("--index", o->index, "House N (from 0) of a split file");
  cmd->add_flag("--all", o->all, "Every house of a split file, into the --out folder");
  cmd->add_flag("--lenient", o->import.lenient,
                "Import an unknown asset as a generic obstacle, with a warning");
  cmd->add_option("--min-child-size", o->import.min_child_size_m,
                  "Import objects on surfaces at least this large [m] (default 0.25)");
  cmd->callback([o, &action] { action = [o] { return runImport(*o); }; });
}

}  // namespace sonar::apps
