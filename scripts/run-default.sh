#!/usr/bin/env bash
# `make run`: the main job on the built-in simulated HESA. Until the simulator exists (issue 5)
# this says what there is.
set -euo pipefail
hesa=${1:?usage: run-default.sh PATH_TO_HESA}
"$hesa" --version
echo "make run: the closed-loop simulated HESA (hesa sim) is not built yet (issue 5)."
