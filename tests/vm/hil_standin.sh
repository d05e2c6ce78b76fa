#!/usr/bin/env bash
# Stand-in for the sim or the executive in tests/vm/test_hil_inputs.sh: runs
# inside the harness and records the SCENE and PLAN it was given, and whether
# it could read them there (the VM sees only the repository).
set -u
who=$1
{
  echo "who=$who"
  echo "scene=$SCENE"; echo "plan=$PLAN"
  [ -r "$SCENE" ] && echo "scene_readable=1" || echo "scene_readable=0"
  [ -r "$PLAN" ] && echo "plan_readable=1" || echo "plan_readable=0"
  echo "scene_sha=$(sha256sum <"$SCENE" | cut -d' ' -f1)"
  echo "plan_sha=$(sha256sum <"$PLAN" | cut -d' ' -f1)"
} >"$HIL_OUT/standin-$who.txt"
# The sim stays up until the executive is done (a background job of a
# script ignores the SIGINT the harness sends, so it cannot wait for that).
if [ "$who" = sim ]; then
  for _ in $(seq 200); do [ -f "$HIL_OUT/standin-executive.txt" ] && exit 0; sleep 0.05; done
  exit 1
fi
