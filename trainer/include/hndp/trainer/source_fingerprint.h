// Which trainer code this build is: 16 hex digits hashed at build time over
// trainer/, runtime/ and schemas/ (cmake/HndpSourceFingerprint.cmake). Two
// checkouts of the same code agree; any edit changes it. Table I cells
// record it, so a table built over several sessions shows whether every cell
// came from the same code (the version string does not change per commit).
#pragma once

namespace hndp::trainer {

const char* TrainerSourceFingerprint();

}  // namespace hndp::trainer
