#!/usr/bin/env bash
# Installs everything, builds and runs every test:
#   1. Release build, warnings as errors, the whole CTest suite (unit, integration,
#      install-consumer, real-kernel CAN under qemu, headless-browser report);
#   2. an AddressSanitizer + UndefinedBehaviorSanitizer build running all tests but those
#      labelled `slow`, `qemu`, `install`, `mpi`, `browser` or `tools` (they run once, in step 1).
#      It is optimised at -O2 (was -O1: with Eigen and CGAL not inlined there, the sanitized
#      tests ran 10-15 times slower than Release, and their run was the longest step of CI),
#      and UndefinedBehaviorSanitizer leaves out its alignment and null checks, which kept
#      Eigen's small products from being inlined (CMakeLists.txt gives the measurements).
# Prints a closing line "tests: N passed, N failed".
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/install-deps.sh --test
jobs=$(nproc)

cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DVSG_WERROR=ON >/dev/null
cmake --build build/release -j"$jobs"
built=$(date +%s)
echo "test-all: release build took $((built - start)) s"
rc1=0
ctest --test-dir build/release --output-on-failure -j"$jobs" --timeout 1500 \
  --output-junit "$PWD/build/release/ctest-junit.xml" || rc1=$?
tested=$(date +%s)
echo "test-all: release tests took $((tested - built)) s"

cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g" -DVSG_SANITIZE=ON -DVSG_WERROR=ON \
  -DVSG_BUILD_BENCH=OFF >/dev/null
cmake --build build/asan -j"$jobs"
asan_built=$(date +%s)
echo "test-all: asan+ubsan build took $((asan_built - tested)) s"
# The sanitized run starts its longest tests first by the release run's measured times (the same
# test names): without them CTest takes them in declaration order, and the fuzz tests, last
# declared and about 95 s under the sanitizers, ran alone at the end with the other core idle.
if [[ -f build/release/Testing/Temporary/CTestCostData.txt ]]; then
  mkdir -p build/asan/Testing/Temporary
  cp build/release/Testing/Temporary/CTestCostData.txt build/asan/Testing/Temporary/
fi
rc2=0
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/asan --output-on-failure -j"$jobs" -LE 'slow|qemu|install|mpi|browser|tools' \
  --timeout 1500 --output-junit "$PWD/build/asan/ctest-junit.xml" || rc2=$?
echo "test-all: asan+ubsan tests took $(($(date +%s) - asan_built)) s"

summary() {  # passed failed skipped from a JUnit file
  python3 - "$1" <<'PY'
import sys, xml.etree.ElementTree as ET
r = ET.parse(sys.argv[1]).getroot()
t = int(r.get("tests", 0)); f = int(r.get("failures", 0)) + int(r.get("errors", 0))
s = int(r.get("skipped", 0)) + int(r.get("disabled", 0))
print(t - f - s, f, s)
PY
}
read -r p1 f1 s1 < <(summary build/release/ctest-junit.xml)
read -r p2 f2 s2 < <(summary build/asan/ctest-junit.xml)
end=$(date +%s)
echo "test-all: release ${p1} passed, ${f1} failed, ${s1} skipped; asan+ubsan ${p2} passed, ${f2} failed, ${s2} skipped; $((end - start)) s in all"
echo "tests: $((p1 + p2)) passed, $((f1 + f2)) failed, $((s1 + s2)) skipped"
if [[ $rc1 -ne 0 || $rc2 -ne 0 ]]; then exit 1; fi
