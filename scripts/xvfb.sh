#!/usr/bin/env bash
# Runs a command under a private Xvfb display (Debian's VTK renders through X
# only). Picks a free display number itself instead of `xvfb-run -a`, which can
# race with another server. -noreset: the server must not reset when its last
# client leaves (pvbatch opens and closes a probe connection and then connects
# again; during a reset that connection is dropped: "bad X server connection").
set -euo pipefail
for n in $(seq 91 140); do
  if [ ! -e "/tmp/.X${n}-lock" ] && [ ! -e "/tmp/.X11-unix/X${n}" ]; then
    Xvfb ":${n}" -screen 0 1280x1024x24 -nolisten tcp -noreset >/tmp/tetviz-xvfb-${n}.log 2>&1 &
    XPID=$!
    trap 'kill $XPID 2>/dev/null || true' EXIT
    for _ in $(seq 1 50); do
      [ -e "/tmp/.X11-unix/X${n}" ] && break
      sleep 0.1
    done
    if ! kill -0 $XPID 2>/dev/null; then
      continue   # lost the race for this number: try the next one
    fi
    export DISPLAY=":${n}"
    "$@"
    exit $?
  fi
done
echo "xvfb.sh: no free X display" >&2
exit 1
