#include "cli.h"

#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "hndp/deploy/model_message.h"
#include "hndp/io/atomic_file.h"
#include "hndp/io/decimal.h"
#include "hndp/io/quoted.h"
#include "hndp/model.h"
#include "hndp/trainer/comm.h"
#include "hndp/trainer/nn/parallel.h"
#include "hndp/trainer/task.h"

namespace hndp::cli {

std::vector<std::pair<std::string, RegisterFn>>& Registry() {
  static std::vector<std::pair<std::string, RegisterFn>> registry;
  return registry;
}

Registrar::Registrar(std::string group, RegisterFn fn) {
  Registry().emplace_back(std::move(group), std::move(fn));
}

std::shared_ptr<hndp::Model> LoadModel(const std::string& path) {
  auto model = std::make_shared<hndp::Model>();
  const hndp::Status s = hndp::Model::Load(path.c_str(), model.get());
  if (s.ok()) return model;
  throw UserError(hndp::deploy::ModelFileError(path, hndp::StatusCodeName(s.code()), s.message()));
}

std::unique_ptr<hndp::trainer::Task> TaskFromFlag(const std::string& name,
                                                  const std::string& flag) {
  if (!hndp::trainer::HasTask(name))
    throw UserError(flag + ": " + hndp::trainer::UnknownTaskMessage(name));
  return hndp::trainer::MakeTask(name);
}

hndp::trainer::Split SplitFromFlag(const std::string& text) {
  const std::optional<hndp::trainer::Split> split = hndp::trainer::FindSplit(text);
  if (!split) throw UserError("--split: " + hndp::trainer::UnknownSplitMessage(text));
  return *split;
}

void CheckOutputPath(const std::string& path, const std::string& flag) {
  namespace fs = std::filesystem;
  const std::string what = flag + " " + path + ": ";
  if (path.empty()) throw UserError(flag + ": empty path");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw UserError(what + "is a folder, expected a file name");
  const fs::file_status st = fs::symlink_status(path, ec);
  if (fs::exists(st) && !fs::is_regular_file(st) && !fs::is_symlink(st))
    throw UserError(what + hndp::io::kNotARegularFile);
  fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) parent = ".";
  if (!fs::is_directory(parent, ec))
    throw UserError(what + "the folder " + parent.string() + " does not exist");
  if (::access(parent.c_str(), W_OK) != 0)
    throw UserError(what + "the folder " + parent.string() + " is not writable");
}

void RequireDecimalNumbers(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name();
    const bool whole = type.rfind("INT", 0) == 0, unsigned_whole = type.rfind("UINT", 0) == 0;
    if (!whole && !unsigned_whole && type.rfind("FLOAT", 0) != 0) continue;
    opt->check(CLI::Validator(
        [whole, unsigned_whole](std::string& text) -> std::string {
          double v = 0;
          const bool blank = text.find_first_of(" \t") != std::string::npos;
          if (blank || !hndp::io::ParseDecimal(text, &v))
            return hndp::io::Quoted(text) + " is not a finite decimal number";
          if ((whole || unsigned_whole) && text.find_first_of(".eE") != std::string::npos)
            return hndp::io::Quoted(text) + " is not a whole number";
          if (unsigned_whole && text[0] == '-') return hndp::io::Quoted(text) + " is negative";
          return "";
        },
        ""));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    RequireDecimalNumbers(*sub);
}

void RunMpiJob(const std::function<void()>& command) {
  hndp::trainer::JobScope job;
  const hndp::trainer::Comm& world = hndp::trainer::WorldComm();
  if (job.distributed() && world.lead())
    std::printf("mpi: %d ranks, threads per rank %d (rank 0 on %s)\n", world.size(),
                hndp::trainer::nn::DefaultThreadCount(), world.host().c_str());
  try {
    command();
  } catch (const hndp::InputError& e) {
    job.Fail(e.what(), kExitUsage);
    throw;
  } catch (const std::exception& e) {
    job.Fail(std::string("internal error: ") + e.what(), kExitInternal);
    throw;
  }
}

}  // namespace hndp::cli
