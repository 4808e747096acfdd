#!/usr/bin/env bash
# ctest's driver of the libFuzzer targets (tests/fuzz/CMakeLists.txt).
#   run_fuzzer.sh bases WORK HMCO PYTHON        the result fuzzers' base files and every seed corpus
#   run_fuzzer.sh run WORK FUZZER FIFTHS MAX_LEN  FUZZER for FIFTHS/5 of HMCO_FUZZ_SECONDS (default 60)
# Sources: tests/fuzz/data/*.toml (base studies), studies/**/*.toml (config seeds and config texts).
set -euo pipefail
source_dir="$(cd "$(dirname "$0")/../.." && pwd)"
mode=$1 work=$2
mkdir -p "$work"
case "$mode" in
bases)
  hmco=$3 python=$4
  rm -rf "$work"/results "$work"/seeds_* && mkdir -p "$work"/results "$work"/seeds_study_config
  find "$source_dir/studies" -name '*.toml' -exec cp {} "$work/seeds_study_config/" \;
  for study in "$source_dir"/tests/fuzz/data/*.toml; do
    "$hmco" run "$study" -q --overwrite -o "$work/results/$(basename "$study" .toml).h5"
  done
  bases=("$work"/results/*.h5)
  (IFS=:; echo "${bases[*]}") > "$work/base_files"
  "$python" "$source_dir/tests/fuzz/make_result_seeds.py" "${#bases[@]}" "$work/seeds_result_bytes" \
    "$work/seeds_result_values" "$source_dir"/tests/fuzz/data/*.toml "$source_dir"/studies/thesis/*.toml \
    "$source_dir"/studies/sweeps/*.toml
  ;;
run)
  fuzzer=$3 fifths=$4 max_len=$5
  name=$(basename "$fuzzer")
  seconds=$(( ${HMCO_FUZZ_SECONDS:-60} * fifths / 5 ))
  (( seconds >= 1 )) || seconds=1
  seeds="$work/seeds_${name#fuzz_}"
  corpus="$work/corpus_${name#fuzz_}"
  mkdir -p "$corpus" "$work/artifacts"
  export HMCO_FUZZ_RESULT_FILES="$(cat "$work/base_files")"
  # The scratch copies the result fuzzers edit (stamp_file_checksum fsyncs each one): on tmpfs if there is one.
  scratch=$(mktemp -d "$( [[ -w /dev/shm ]] && echo /dev/shm || echo "$work" )/hmco_fuzz.XXXXXX")
  trap 'rm -rf "$scratch"' EXIT
  export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
  if ! TMPDIR="$scratch" "$fuzzer" -max_total_time="$seconds" -max_len="$max_len" -timeout=20 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$work/artifacts/$name-" "$corpus" "$seeds" 2>"$work/$name.log"; then
    tail -60 "$work/$name.log"
    echo "$name found a crash: artifacts in $work/artifacts (HMCO_FUZZ_RESULT_FILES=$HMCO_FUZZ_RESULT_FILES)"
    exit 1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/$name.log" | sed "s/^/$name ($seconds s): /" || true
  ;;
*) echo "usage: run_fuzzer.sh bases|run ..." >&2; exit 2 ;;
esac
