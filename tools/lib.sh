# Shared by tools/demo, tools/test, tools/bench: configure and build a tree.
# Usage: hndp_build <build-dir> [cmake -D options...]
HNDP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
HNDP_JOBS="${HNDP_JOBS:-$(nproc)}"

hndp_build() {
  local dir="$1"; shift
  cmake -S "$HNDP_ROOT" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHNDP_WERROR=ON "$@" >/dev/null
  cmake --build "$dir" -j "$HNDP_JOBS"
}
