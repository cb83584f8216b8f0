// sonar: the command-line program (DESIGN.md §5).

#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "apps/sonar/benches.hpp"
#include "apps/sonar/commands.hpp"
#include "sonar/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"sonar: SONAR object-goal navigation - simulator, agent and benchmark"};
  app.require_subcommand(1);
  sonar::apps::Action action;
  sonar::apps::addSceneCommands(app, action);
  sonar::apps::addRenderCommands(app, action);
  sonar::apps::addEvalCommands(app, action);
  sonar::apps::addPerceiveCommands(app, action);
  sonar::apps::addMapCommands(app, action);
  sonar::apps::addMapBench(*app.get_subcommand("bench"), action);
  sonar::apps::addTpmCommands(app, action);
  sonar::apps::addTpmBench(*app.get_subcommand("bench"), action);
  sonar::apps::addAgentCommands(app, action);
  sonar::apps::addDemoCommand(app, action);
  sonar::apps::addStepBench(*app.get_subcommand("bench"), action);
  sonar::apps::addBenchAll(*app.get_subcommand("bench"), action);
  sonar::apps::addPerceptionServer(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line naming the flag, exit 2 (DESIGN.md §5).
    std::string message = e.what();
    for (char& ch : message) {
      if (ch == '\n') ch = ' ';
    }
    std::cerr << "sonar: " << message << " (see sonar --help)\n";
    return 2;
  }
  try {
    return action ? action() : 2;
  } catch (const sonar::core::InputError& e) {
    std::cerr << "sonar: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sonar: error: " << e.what() << "\n";
    return 1;
  }
}
