// Shared plumbing of the `hndp` command-line tool.
//
// Each command group lives in its own cmd_<group>.cpp and registers itself with
// a static Registrar, so adding a command never touches main.cpp:
//
//   static hndp::cli::Registrar reg("dmp", [](CLI::App& app) { ... });
//
// Errors (docs/ARCHITECTURE.md, "Errors"): throw UserError (or any
// hndp::InputError) for anything the user can fix (bad file, bad field, bad
// flag value). main() prints it as one line "hndp: error: <message>" and
// exits with kExitUsage. The message names the file, line or field. Any
// other hndp::Error is printed the same way and exits kExitInternal.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hndp/io/error.h"
#include "hndp/io/format.h"

namespace hndp {
class Model;
}  // namespace hndp
namespace hndp::trainer {
class Task;
enum class Split;
}  // namespace hndp::trainer

namespace hndp::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // the job ran and its verdict is "no" (e.g. regression)
inline constexpr int kExitUsage = 2;     // bad input: flags, files, fields
inline constexpr int kExitInternal = 3;  // a bug: please report

// The CLI's name for hndp::InputError (hndp/io/error.h): exit kExitUsage.
struct UserError : hndp::InputError {
  using hndp::InputError::InputError;
};

// Thrown by a command to end with a given exit code after printing its own report.
struct ExitWith {
  int code;
};

using RegisterFn = std::function<void(CLI::App& app)>;

struct Registrar {
  Registrar(std::string group, RegisterFn fn);
};

// All registered groups, sorted by name (so --help is stable).
std::vector<std::pair<std::string, RegisterFn>>& Registry();

// Loads and checks a model file. A bad one is a UserError in hndp-run's form,
// "model.hndp: hash_mismatch: content_hash is ...": the file once, then the code.
std::shared_ptr<hndp::Model> LoadModel(const std::string& path);

// The simulated task a flag names ("--task: unknown task 'x' (known: pour,
// scoop, write)" for any other name).
std::unique_ptr<hndp::trainer::Task> TaskFromFlag(const std::string& name,
                                                  const std::string& flag = "--task");

// The split --split names ("--split: split 'x' is not one of: train, test").
hndp::trainer::Split SplitFromFlag(const std::string& text);

// Runs a command that distributes its work over MPI ranks when launched by
// mpirun or srun (hndp::trainer::JobScope, docs/SCALE.md). With several
// ranks, an error on one ends the whole job as "hndp: error: rank R of N on
// HOST: ..." with the exit code main() would give, instead of leaving the
// other ranks waiting.
void RunMpiJob(const std::function<void()>& command);

// Checks before any work that `path` can be written: not a folder, device,
// FIFO or socket, its parent folder exists and is writable. Throws UserError "<flag> <path>: ...".
void CheckOutputPath(const std::string& path, const std::string& flag);

// One rule for every number flag of `app` and its subcommands: a finite
// decimal (CLI11 alone reads "" as 0, "0x10" as 16, "-1" as 2^64-1 for an
// unsigned flag, and lets "nan" through a Range). Whole numbers for INT/UINT.
void RequireDecimalNumbers(CLI::App& app);

// printf into a std::string (report lines; at most 511 characters).
using hndp::io::Format;

}  // namespace hndp::cli
