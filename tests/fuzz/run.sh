#!/usr/bin/env bash
# Builds the fuzz targets with clang's libFuzzer (ASan and UBSan) and runs
# each for SECONDS (default 30) from its seeds here; new inputs go to a
# temporary corpus, so the repository is not written. Exit code 0: no crash,
# hang, leak or sanitizer report. Needs clang and libclang-rt-14-dev.
#   tests/fuzz/run.sh [seconds] [target ...]
# Targets: config (the config-file check and the key parsers, config_fuzz.cpp)
# and cli (the study program's command line, cli_fuzz.cpp, with the study's
# library compiled in); default both.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
seconds="${1:-30}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(config cli)
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cxx="${CXX_FUZZ:-clang++}"
includes=(-I"$root/include" -I"$root/apps/study/include" -I/usr/include/eigen3)
sanitize=(-fsanitize=address,undefined -fno-sanitize-recover=undefined)

build_config() {
  "$cxx" -std=c++20 -g -O1 -fsanitize=fuzzer "${sanitize[@]}" "${includes[@]}" \
    "$here/config_fuzz.cpp" -o "$work/config_fuzz"
}

# The parser's files carry libFuzzer's coverage; the rest of the study's
# library (the catalogue's flights, which the parser never runs) is compiled
# without it, at -O0, to keep the build short. All of it has ASan and UBSan.
build_cli() {
  local objects=() src obj
  for src in "$root"/apps/study/src/*.cpp "$here/cli_fuzz.cpp"; do
    obj="$work/$(basename "$src" .cpp).o"
    case "$(basename "$src")" in
      cli.cpp | config.cpp | files.cpp | tasks.cpp | cli_fuzz.cpp)
        "$cxx" -std=c++20 -g -O1 -fsanitize=fuzzer-no-link "${sanitize[@]}" "${includes[@]}" \
          -c "$src" -o "$obj" & ;;
      *)
        "$cxx" -std=c++20 -g -O0 "${sanitize[@]}" "${includes[@]}" -c "$src" -o "$obj" & ;;
    esac
    objects+=("$obj")
    # two compilers at a time
    while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n; done
  done
  wait
  "$cxx" -fsanitize=fuzzer "${sanitize[@]}" "${objects[@]}" -lfftw3 -lfftw3f -o "$work/cli_fuzz"
  # A dictionary of the program's flags, from its source (always current).
  grep -o '"--[a-z0-9-]*"' "$root/apps/study/src/cli.cpp" | sort -u > "$work/cli.dict"
}

for t in "${targets[@]}"; do
  case "$t" in
    config)
      build_config
      mkdir -p "$work/corpus-config"
      "$work/config_fuzz" -max_total_time="$seconds" -max_len=4096 -timeout=10 \
        -rss_limit_mb=2048 -print_final_stats=1 "$work/corpus-config" "$here/seeds" ;;
    cli)
      build_cli
      mkdir -p "$work/corpus-cli"
      (cd "$root" && "$work/cli_fuzz" -max_total_time="$seconds" -max_len=1024 -timeout=10 \
        -rss_limit_mb=2048 -print_final_stats=1 -close_fd_mask=1 -dict="$work/cli.dict" \
        "$work/corpus-cli" "$here/seeds-cli") ;;
    *)
      echo "run.sh: unknown target $t (config, cli)" >&2
      exit 2 ;;
  esac
done
