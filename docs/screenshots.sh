#!/usr/bin/env bash
# Regenerates the pictures of the viewer in the README and the docs, from the default
# settings, under Xvfb at 1280x800 (the size the docs describe):
#   docs/viewer.png       the first screen: the default scene, three panels and the side panel
#   docs/shader-lab.png   the Shader lab on exercise 6 (the normal matrix)
# Needs xvfb-run (apt-get install xvfb xauth) and a renderer (lavapipe counts).
#   bash docs/screenshots.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bin shadelab
home="$(mktemp -d)"
trap 'rm -rf "$home"' EXIT
shoot() {
    local out="$1"
    shift
    # A fresh HOME: no remembered settings, the first screen a newcomer sees.
    HOME="$home" XDG_RUNTIME_DIR="$home" xvfb-run -a -s "-screen 0 1280x800x24" \
        target/release/shadelab view "$@" --screenshot "$out" --force --exit-after-frames 12
}
shoot docs/viewer.png
shoot docs/shader-lab.png --exercise 6
echo "wrote docs/viewer.png and docs/shader-lab.png"
