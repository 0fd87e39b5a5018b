#!/usr/bin/env bash
# Builds the config-file fuzz target with clang's libFuzzer and runs it for
# SECONDS (default 30) from the seeds here; new inputs go to a temporary
# corpus, so the repository is not written. Exit code 0: no crash, hang,
# leak or sanitizer report. Needs clang and libclang-rt-14-dev.
#   tests/fuzz/run.sh [seconds]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
seconds="${1:-30}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"${CXX_FUZZ:-clang++}" -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined \
  -fno-sanitize-recover=undefined -I"$root/include" -I"$root/apps/study/include" "$here/config_fuzz.cpp" -o "$work/config_fuzz"
mkdir -p "$work/corpus"
"$work/config_fuzz" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 "$work/corpus" "$here/seeds"
