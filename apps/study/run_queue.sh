#!/usr/bin/env bash
# Runs study configurations one after the other, each with --resume, so that a
# sweep longer than one sitting continues where it stopped (docs/reproducing.md,
# "Long sweeps across sessions").
#   apps/study/run_queue.sh [STUDY] [LIST]
# STUDY: the study program (default build/release/apps/study/study); LIST: a file
# of "<config.toml> <out dir>" lines, run in order (default docs/results/queue.txt;
# '#' starts a comment). A configuration whose run exits 0 is done; one that
# fails is reported and the queue goes on to the next. Run from the repository
# root; commit the finished task files (<out>/tasks/*.csv) as they accumulate.
set -uo pipefail
study="${1:-build/release/apps/study/study}"
list="${2:-docs/results/queue.txt}"
[ -x "$study" ] || { echo "run_queue.sh: no study program at $study" >&2; exit 2; }
[ -r "$list" ] || { echo "run_queue.sh: cannot read $list" >&2; exit 2; }
status=0
while read -r config out _; do
  case "$config" in ''|'#'*) continue ;; esac
  echo "=== $(date -u +%FT%TZ) $config -> $out"
  "$study" --config "$config" --out "$out" --threads "${THREADS:-2}" --resume
  rc=$?
  echo "=== $(date -u +%FT%TZ) exit $rc"
  [ $rc -eq 0 ] || status=1
done < "$list"
exit $status
