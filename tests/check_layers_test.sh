#!/usr/bin/env bash
# tools/check_layers: passes on this tree, fails on a planted cycle and on a planted include of
# a folder the layer does not link, and docs/architecture.md shows the graph it prints.
set -euo pipefail
src=${1:?usage: check_layers_test.sh SOURCE_DIR}
tool="$src/tools/check_layers"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$tool" --root "$src" || fail "the tree itself does not pass"

# A copy of the tree's layers and sources with one include planted below its layer.
for d in "$src"/*/; do
  name=$(basename "$d")
  case $name in build*|out|.git|examples|docs) continue ;; esac
  mkdir -p "$tmp/tree/$name"
  (cd "$d" && find . \( -name '*.hpp' -o -name '*.cpp' -o -name CMakeLists.txt \) \
     -not -path './corpus/*' -exec cp --parents {} "$tmp/tree/$name/" \;)
done
"$tool" --root "$tmp/tree" >/dev/null || fail "the copy does not pass"
echo '#include "planner/planner.hpp"' >> "$tmp/tree/math/minco.hpp"
if "$tool" --root "$tmp/tree" 2> "$tmp/err"; then fail "an include of planner/ in math/ passed"; fi
grep -q "math/minco.hpp:.*includes planner/ but layer 'math' does not link it" "$tmp/err" ||
  fail "unexpected message: $(cat "$tmp/err")"

# A planted cycle: math declares planner (and includes it), planner includes math.
sed -i 's/omnitraj_layer(math DEPENDS core)/omnitraj_layer(math DEPENDS core planner)/' \
  "$tmp/tree/math/CMakeLists.txt"
echo '#include "math/minco.hpp"' >> "$tmp/tree/planner/planner.hpp"
sed -i 's/omnitraj_layer(planner DEPENDS core/omnitraj_layer(planner DEPENDS core math/' \
  "$tmp/tree/planner/CMakeLists.txt"
if "$tool" --root "$tmp/tree" 2> "$tmp/err"; then fail "a cycle math <-> planner passed"; fi
grep -q "cycle between layers: .*math.*planner\|cycle between layers: .*planner.*math" "$tmp/err" ||
  fail "no cycle reported: $(cat "$tmp/err")"


# docs/architecture.md holds the graph as the tool prints it.
"$tool" --root "$src" --graph > "$tmp/graph"
awk '/<!-- layer graph: begin/{on=1; next} /<!-- layer graph: end/{on=0} on' \
  "$src/docs/architecture.md" > "$tmp/doc_graph"
diff "$tmp/graph" "$tmp/doc_graph" ||
  fail "docs/architecture.md's layer graph differs from tools/check_layers --graph (above)"
echo "check_layers_test: 4 checks passed"
