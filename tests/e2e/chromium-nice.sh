#!/bin/sh
# The system Chromium at a lower CPU priority, for a spec whose core work runs for minutes (see
# align.spec.js): the other specs, bounded by the 45 s per-test timeout, then keep their share of
# the CPU while it runs beside them.
exec nice -n 10 /usr/bin/chromium "$@"
