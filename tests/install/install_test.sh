#!/usr/bin/env bash
# The installed package: `cmake --install` into a prefix, the tree moved elsewhere (it must not
# depend on where it was installed, nor on the source tree), then examples/predict built out of
# tree against it with find_package and with pkg-config; both programs and the installed
# command give the same prediction, bit for bit, and the command finds its data beside itself.
# usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/installed" >/dev/null
mv "$tmp/installed" "$tmp/moved"
prefix=$tmp/moved
for f in bin/foresight include/foresight/predict/predictor.hpp share/foresight/models/epuck/epuck.urdf \
  share/foresight/calibration/epuck.yaml share/foresight/scripts/plot_figures.py \
  share/foresight/web/live.html share/foresight/web/live.js share/foresight/web/live.css; do
  [ -e "$prefix/$f" ] || fail "$f is not installed"
done
# The moved command finds its live page's files (detect --follow --serve reads them at start).
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
printf 't_s,body,x_m,y_m,heading_rad\n' |
  "$prefix/bin/foresight" detect --follow --tracking - --body all --serve "127.0.0.1:$port" \
    >/dev/null 2>"$tmp/serve.err" || fail "the moved command cannot serve its page: $(cat "$tmp/serve.err")"
# Only the public API is installed: no process plumbing (io/), no simulator internals; and each
# header compiles alone against the installed tree (it includes only public headers and std).
for internal in io core/rng.hpp control/fault_runtime.hpp; do  # a folder and two headers of src/
  [ ! -e "$prefix/include/foresight/$internal" ] || fail "the internal $internal is installed"
done
[ -e "$prefix/include/foresight/export.hpp" ] || fail "foresight/export.hpp is not installed"
for h in $(cd "$prefix/include" && find foresight -name '*.hpp'); do
  echo "#include \"$h\"" | g++ -std=c++17 -fsyntax-only -x c++ -I"$prefix/include" - ||
    fail "$h does not compile alone against the installed headers"
done
config=$(find "$prefix" -name foresightConfig.cmake | head -n 1)
version=$(find "$prefix" -name foresightConfigVersion.cmake | head -n 1)
pc=$(find "$prefix" -name foresight.pc | head -n 1)
[ -n "$config" ] && [ -n "$version" ] && [ -n "$pc" ] || fail "no package config or foresight.pc"

# Out of tree, with find_package.
cmake -S "$src/examples/predict" -B "$tmp/example" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$tmp/example" >/dev/null
# With pkg-config.
libdir=$(dirname "$(dirname "$pc")")
# shellcheck disable=SC2046
g++ -std=c++17 "$src/examples/predict/main.cpp" -o "$tmp/pc_example" \
  $(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs foresight) -Wl,-rpath,"$libdir"

cd /  # nothing relative to the source or build tree
unset FORESIGHT_HOME
"$tmp/example/predict_example" >"$tmp/example.txt" || fail "the example failed"
"$tmp/pc_example" >"$tmp/pc.txt" || fail "the pkg-config build failed"
cmp -s "$tmp/example.txt" "$tmp/pc.txt" || fail "the two builds of the example differ"
"$prefix/bin/foresight" predict --pose 0.2,-0.2,45 --horizon 5 --samples 100 --start-sigma 0,0 \
  --json >"$tmp/cli.json" || fail "the installed command failed"
python3 - "$tmp/cli.json" "$tmp/example.txt" "$prefix" <<'PY' || fail "the results differ"
import json, sys
j = json.load(open(sys.argv[1]))
words = open(sys.argv[2]).read().split()
mean = [float(words[1]), float(words[2])]
cov = [float(words[4]), float(words[5]), float(words[6])]
assert j["mean_m"] == mean, (j["mean_m"], mean)
assert [j["cov_m2"][0][0], j["cov_m2"][0][1], j["cov_m2"][1][1]] == cov, (j["cov_m2"], cov)
assert j["robot"].startswith(sys.argv[3] + "/share/foresight/"), j["robot"]
PY
# The Python module, when it was built: imported from the moved prefix, it finds the same data
# and gives the same prediction.
module=$(find "$prefix" -name 'foresight.cpython-*.so' | head -n 1)
if [ -n "$module" ]; then
  py=python3
  [ -x /usr/bin/python3 ] && py=/usr/bin/python3
  PYTHONPATH=$(dirname "$module") "$py" - "$tmp/cli.json" "$prefix" <<'PY' || fail "the installed Python module differs"
import json, math, sys
import foresight
j = json.load(open(sys.argv[1]))
scene = foresight.Scene()
p = scene.predict((0.2, -0.2, 45 * math.pi / 180), horizon_s=5, samples=100,
                  start_sigma=(0.0, 0.0))
assert p["mean_m"].tolist() == j["mean_m"], (p["mean_m"], j["mean_m"])
assert scene.robot.startswith(sys.argv[2] + "/share/foresight/"), scene.robot
PY
fi
echo "install test: ok ($(head -n 1 "$tmp/example.txt"))"
