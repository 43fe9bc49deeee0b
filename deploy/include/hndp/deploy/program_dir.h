// Where the running program lives, and the data installed beside it: an
// installed tree is <prefix>/bin/<program> + <prefix>/share/hndp/, and the
// build tree mirrors that (build/tools/<program>/ + build/tools/share/hndp/),
// so no path of the build machine is compiled into a binary.
#pragma once

#include <string>

namespace hndp::deploy {

// The folder of the running executable (/proc/self/exe); "." if unknown.
std::string ProgramDir();

// <ProgramDir()>/../share/hndp/<name> if that file is readable, else "".
std::string InstalledDataFile(const std::string& name);

}  // namespace hndp::deploy
