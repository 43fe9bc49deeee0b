// hndp — train, inspect, run and replay Hierarchical Neural Dynamic Policies.
#include <algorithm>
#include <cstdio>
#include <exception>

#include "cli.h"
#include "hndp/trainer/source_fingerprint.h"
#include "hndp/version.h"

int main(int argc, char** argv) {
  using namespace hndp::cli;
  CLI::App app{"hndp " HNDP_VERSION_STRING
               " — learn dynamic manipulation from demonstrations (H-NDP): "
               "fit DMPs, train, inspect, run and replay models"};
  // The fingerprint names the code within a version (Table I cells record it).
  app.set_version_flag("--version", std::string(HNDP_VERSION_STRING) + " (trainer source " +
                                        hndp::trainer::TrainerSourceFingerprint() + ")");
  app.require_subcommand(1);
  app.fallthrough(false);

  auto& registry = Registry();
  std::stable_sort(registry.begin(), registry.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [name, fn] : registry) fn(app);
  RequireDecimalNumbers(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // One line, as every other bad input (CLI11 adds "Run with --help ...").
    std::fprintf(stderr, "hndp: error: %s\n", e.what());
    return kExitUsage;
  } catch (const hndp::InputError& e) {  // UserError too
    std::fprintf(stderr, "hndp: error: %s\n", e.what());
    return kExitUsage;
  } catch (const ExitWith& e) {
    return e.code;
  } catch (const hndp::Error& e) {
    std::fprintf(stderr, "hndp: error: %s\n", e.what());
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hndp: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitOk;
}
