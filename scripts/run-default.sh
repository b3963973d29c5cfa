#!/usr/bin/env bash
# `make run`: the main job on the built-in simulated HESA, no hardware and no files outside the
# repository: the default scenario (about 30 s: stand, calibrate, walk with assistance, stop)
# closed-loop against the simulated wearer, yIMUs and CAN drives, with config/hesa.yaml.
set -euo pipefail
hesa=${1:?usage: run-default.sh PATH_TO_HESA}
cd "$(dirname "$0")/.."
out=out/sim-default
"$hesa" --version
"$hesa" config check config/hesa.yaml
# The make target's own folder: each `make run` replaces the previous one's outputs.
"$hesa" sim --config config/hesa.yaml --scenario default_30s --output-dir "$out" --force
