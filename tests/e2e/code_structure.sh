#!/usr/bin/env bash
# tests/e2e/code_structure.sh: the style's structure rules where they hold
# (tools/code-structure: no function over 120 lines, no include or call
# cycle between the files of a folder), on the built objects: every folder
# of host C code (firmware/target, the bare-metal image, is built by make
# target-test only). A folder that breaks a rule fails the test
# (docs/trainer.md, "The code's structure").
set -u
cd "$(dirname "$0")/../.."
exec tools/code-structure host/trainer host/rules host/io lcm \
  firmware/fixed firmware/fuzzy firmware/nav firmware/lcs \
  host/control host/simulator host/view app/fgctl \
  hal hal/labmate hal/p2os hal/sim hal/svc
