// Paths named inside a file (dataset.json, labels, configs) must stay inside
// that file's folder, also after symlinks: a dataset can never make the
// trainer read /etc/passwd or a file beside the dataset (docs/FORMATS.md,
// "Paths").
#pragma once

#include <string>

namespace hndp::trainer {

// `relative` resolved against `folder`, both after symlinks. Empty if it is
// empty, absolute, or resolves (through "..", or a symlinked file or folder)
// outside `folder`. The file itself need not exist.
std::string ResolveInsideFolder(const std::string& folder, const std::string& relative);

}  // namespace hndp::trainer
