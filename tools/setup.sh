#!/usr/bin/env bash
# One set-up path for both README commands: installs the Debian 12 packages nacre needs when
# they are missing (as root), or prints the exact apt-get line to run (without root).
set -euo pipefail

PACKAGES=(
  cmake make gcc g++ pkg-config        # build
  libvulkan-dev glslang-tools          # Vulkan headers/loader, offline GLSL -> SPIR-V
  mesa-vulkan-drivers                  # lavapipe: Vulkan on the CPU, no GPU needed
  vulkan-validationlayers              # --validate and the test suite
  libopenimageio-dev                   # textures and output images
  libtinygltf-dev nlohmann-json3-dev libstb-dev   # glTF meshes (tiny_gltf.h needs both)
  libdraco-dev                         # glTF meshes compressed with KHR_draco_mesh_compression
  libjsmn-dev                          # material files, with byte offsets for file:line:col
  zlib1g-dev                           # the sample-texture generator's PNG writer
  libglfw3-dev libimgui-dev            # nacre view: window, swapchain, panel
  xvfb xauth                           # viewer tests under xvfb-run
  clang libclang-rt-14-dev             # libFuzzer targets and their sanitizer runtimes
  gnuplot-nox                          # nacre bench plots
  blender                              # nacre phys: the physical reference (Cycles on the CPU)
  python3-numpy                        # Blender's glTF importer (nacre unwrap) imports numpy
  slurm-wlm munge                      # tools/bench_slurm.sh and its test: the sweep as a Slurm array job
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# tools/corpus.sh fetches the real-asset corpus's npm package with `npm pack`: any npm will do.
# A Node.js that ships its own npm (NodeSource's, for one) conflicts with Debian's npm package,
# so the package is asked for only where no npm command exists.
if ! command -v npm >/dev/null 2>&1; then
  missing+=(npm)
fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present, and npm"
  exit 0
fi

echo "setup: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: not root; run this, then try again:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
