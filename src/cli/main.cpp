// The `foresight` command: parses the verb, runs it, and turns bad input into one line on stderr
// and exit status 2 (see ../shared/spec/cli.md).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "cli/verbs.hpp"
#include "foresight/core/error.hpp"
#include "io/interrupt_cleanup.hpp"

int main(int argc, char** argv) {
  // First, before any thread: an interrupted run leaves no temporary and no child behind.
  foresight::install_interrupt_cleanup();
  foresight::cli::set_command_line(argc, argv);
  CLI::App app{"foresight: predict an e-puck by simulation, study the reality gap, detect faults"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "foresight 0.1.0");
  foresight::cli::add_registered_verbs(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "foresight: " << e.what() << "\n";
    return 2;
  } catch (const foresight::FieldError& e) {
    std::string verb;
    for (const CLI::App* cmd = &app; !cmd->get_subcommands().empty();) {
      cmd = cmd->get_subcommands().front();
      verb += (verb.empty() ? "" : " ") + cmd->get_name();
    }
    std::cerr << "foresight: " << foresight::cli::flag_message(e, verb) << "\n";
    return 2;
  } catch (const foresight::InputError& e) {
    std::cerr << "foresight: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "foresight: out of memory\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "foresight: internal error: " << e.what() << "\n";
    return 1;
  }
  foresight::cli::print_deferred_warnings();
  return 0;
}
