#!/usr/bin/env bash
# Static checks, run by .ci/run after scripts/setup.sh has built the workspace. Every package
# compiles with -Wall -Wextra -Werror, so a compiler warning has already failed that build; this
# script checks the rest:
#   build         the workspace is built, every C++ package wrote compile_commands.json and
#                 compiled every file with -Wall -Wextra -Werror
#   catkin_lint   catkin_lint -W2 --strict over every package: 0 problems (the few ignored ones
#                 are listed with their reason in .catkin_lint and in CMakeLists pragmas)
#   clang-format  clang-format --dry-run -Werror on every tracked *.cpp / *.h (.clang-format)
#   clang-tidy    bugprone-* and performance-* (.clang-tidy) on every library source
#                 (*/src/lib/*.cpp and the package headers they include)
# Every check runs; the last lines name the failed ones and the exit status is non-zero.
# Run time, measured 2026-12-17 with HEXA_LINT_JOBS=2: 190 CPU seconds, nearly all clang-tidy
# (about 9 s per library file, Eigen templates; the other checks take about 2 s together);
# 312 s wall on the shared 2-core machine at a load of 3 to 6, so about 100 s on an idle one.
#   scripts/lint.sh                       (after scripts/setup.sh)
#   HEXA_LINT_JOBS=1 scripts/lint.sh      clang-tidy on one core
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "${HEXA_ROOT}"

failed=()
fail() {
  echo "hexa lint: $1" >&2
  failed+=("$1")
}

# Package folder -> package name (rviz/ holds hexa_rviz, test/ holds hexa_test).
package_name() {
  sed -n 's:.*<name>\(.*\)</name>.*:\1:p' "$1/package.xml" | head -n 1
}

mapfile -t package_dirs < <(git ls-files '*package.xml' | xargs -n 1 dirname | sort)

# --- build --------------------------------------------------------------------------------------
echo "hexa lint: build"
for dir in "${package_dirs[@]}"; do
  name=$(package_name "${dir}")
  # Packages without C++ sources (hexa_description) have no compile commands.
  git ls-files "${dir}" | grep -q '\.cpp$' || continue
  commands="${HEXA_WS}/build/${name}/compile_commands.json"
  if [ ! -f "${commands}" ]; then
    fail "build: ${commands} missing: run scripts/setup.sh first"
    continue
  fi
  # Every translation unit was compiled with the warning flags (none dropped by a target).
  units=$(grep -c '"file":' "${commands}" || true)
  strict=$(grep -c -e '-Wall -Wextra -Werror' "${commands}" || true)
  [ "${units}" = "${strict}" ] ||
    fail "build: ${name}: only ${strict} of ${units} files compiled with -Wall -Wextra -Werror"
done

# --- catkin_lint --------------------------------------------------------------------------------
echo "hexa lint: catkin_lint -W2 --strict"
# Without a rosdep database catkin_lint cannot resolve system keys; it says so on stderr and
# checks everything else.
if ! catkin_lint -W2 --strict --config .catkin_lint "${package_dirs[@]}" 2> >(grep -v -e 'rosdep' >&2); then
  fail "catkin_lint: problems above (catkin_lint --explain ... tells why and how to fix them)"
fi

# --- clang-format -------------------------------------------------------------------------------
echo "hexa lint: clang-format"
if ! git ls-files -z '*.cpp' '*.h' | xargs -0 clang-format --dry-run -Werror; then
  fail "clang-format: files above differ from .clang-format (fix: clang-format -i <file>)"
fi

# --- clang-tidy ---------------------------------------------------------------------------------
echo "hexa lint: clang-tidy"
tidy_one() {
  # $1 package build folder, $2 source file; quiet unless there is a finding.
  local out
  if ! out=$(clang-tidy --quiet -p "$1" "$2" 2>&1); then
    echo "${out}"
    return 1
  fi
}
export -f tidy_one
tidy_jobs=()
for dir in "${package_dirs[@]}"; do
  name=$(package_name "${dir}")
  while IFS= read -r src; do
    tidy_jobs+=("${HEXA_WS}/build/${name}" "${src}")
  done < <(git ls-files "${dir}/src/lib/*.cpp")
done
if [ ${#tidy_jobs[@]} -gt 0 ] &&
  ! printf '%s\0' "${tidy_jobs[@]}" | xargs -0 -n 2 -P "${HEXA_LINT_JOBS:-2}" bash -c 'tidy_one "$0" "$1"'; then
  fail "clang-tidy: findings above (checks and the disabled ones in .clang-tidy)"
fi

echo
if [ ${#failed[@]} -ne 0 ]; then
  echo "hexa lint: FAILED (${#failed[@]} checks):" >&2
  printf '  %s\n' "${failed[@]}" >&2
  exit 1
fi
echo "hexa lint: passed (build, catkin_lint, clang-format, clang-tidy)"
