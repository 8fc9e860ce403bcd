// meshdenoise: command-line front end. Dispatches to one subcommand per file (cmd_*.cpp) and turns
// every failure into "meshdenoise: error: <message>" on stderr with exit code 1 (runtime) or 2
// (usage); nothing escapes as an uncaught exception.
#include <exception>
#include <iostream>
#include <new>
#include <vector>

#include "cli_common.h"
#include "meshdenoise/errors.h"
#include "meshdenoise_tools/huge_page_malloc.h"

namespace {

int fail(const std::string& message, int code) {
  std::cerr << "meshdenoise: error: " << message << std::endl;
  return code;
}

int run(int argc, char** argv) {
  using namespace meshdenoise::cli;
  CLI::App app{
      "Feature-preserving denoising of triangle meshes: ASO (anisotropic second-order normal "
      "filtering, Liu et al. 2019) and the baselines it is compared against.",
      "meshdenoise"};
  app.set_version_flag("--version", "meshdenoise " + version());
  app.require_subcommand(1);
  app.fallthrough(false);
  // Subcommands inherit these: every option's default is captured and shown by --help.
  app.option_defaults()->always_capture_default();
  app.get_formatter()->column_width(34);

  std::vector<Command> commands;
  commands.push_back(register_denoise(app));
  commands.push_back(register_noise(app));
  commands.push_back(register_eval(app));
  commands.push_back(register_info(app));
  commands.push_back(register_demo(app));
  commands.push_back(register_methods(app));
  commands.push_back(register_batch(app));
  commands.push_back(register_render(app));
  commands.push_back(register_bench(app));
  // Set after the subcommands exist: they copy the parent's footer when created.
  app.footer("Run 'meshdenoise <command> --help' for the options of a command.\nExit codes: 0 "
             "success, 1 runtime error (file, mesh, mismatch), 2 usage error.");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive as "errors" with exit code 0; CLI11 prints them on stdout.
    if (e.get_exit_code() == 0) return app.exit(e);
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
      std::string names;
      for (const auto& command : commands) names += (names.empty() ? "" : ", ") + command.app->get_name();
      return fail("unknown command '" + std::string(argv[1]) + "' (commands: " + names + ")",
                  kExitUsageError);
    }
    std::string hint = "meshdenoise";
    for (const auto* sub : app.get_subcommands()) hint += " " + sub->get_name();
    return fail(std::string(e.what()) + " (see '" + hint + " --help')", kExitUsageError);
  }

  for (const auto& command : commands) {
    if (command.app->parsed()) return command.run();
  }
  return fail("no command given (see 'meshdenoise --help')", kExitUsageError);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace meshdenoise;
  tools::restart_with_huge_page_malloc(argv);  // returns in the restarted process
  try {
    return run(argc, argv);
  } catch (const cli::UsageError& e) {  // before Error, which it derives from
    return fail(e.what(), cli::kExitUsageError);
  } catch (const InvalidParameterError& e) {
    return fail(e.what(), cli::kExitUsageError);  // an option value out of its range
  } catch (const Error& e) {
    return fail(e.what(), cli::kExitRuntimeError);
  } catch (const std::bad_alloc&) {
    return fail("out of memory", cli::kExitRuntimeError);
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what(), cli::kExitRuntimeError);
  } catch (...) {
    return fail("internal error: unknown exception", cli::kExitRuntimeError);
  }
}
