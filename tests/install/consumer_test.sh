#!/usr/bin/env bash
# The installed omnipitch as another project uses it: the core built without the renderer
# and the CLI, installed, and a consumer project built against the installed tree alone.
# It must find no OSMesa or GL, link none, and localize a real frame of data/. The core is
# compiled file by file (OMNIPITCH_UNITY=OFF): the other builds compile in unity batches,
# where a file can use a header that only an earlier file of its batch includes; here
# each core file must include what it uses.
#   consumer_test.sh SOURCE_DIR WORK_DIR BUILD_TYPE
set -euo pipefail
src=$1 work=$2 type=$3
mkdir -p "$work"
core=$work/core prefix=$work/prefix consumer=$work/consumer
rm -rf "$prefix" "$consumer"
echo "== omnipitch core (OMNIPITCH_BUILD_SIM=OFF, OMNIPITCH_BUILD_CLI=OFF)"
cmake -S "$src" -B "$core" -DCMAKE_BUILD_TYPE="$type" -DOMNIPITCH_BUILD_SIM=OFF \
  -DOMNIPITCH_BUILD_CLI=OFF -DOMNIPITCH_BUILD_TESTS=OFF -DOMNIPITCH_BUILD_BENCH=OFF \
  -DOMNIPITCH_UNITY=OFF >/dev/null
cmake --build "$core" -j2 >/dev/null
cmake --install "$core" --prefix "$prefix" >/dev/null
echo "installed: $(cd "$prefix" && find . -name '*.a' -o -name '*Config.cmake' | sort | tr '\n' ' ')"
# What pkg_check_modules(OSMESA ...) and find_package(glm, TinyGLTF, CLI11) leave in a cache.
looked='OSMESA|pkgcfg_lib|glm_DIR|TinyGLTF_DIR|CLI11_DIR|fmt_DIR'
if grep -E "$looked" "$core/CMakeCache.txt"; then echo "FAIL: the core build looked for the above"; exit 1; fi
echo "== consumer against $prefix"
cmake -S "$src/tests/install/consumer" -B "$consumer" -DCMAKE_BUILD_TYPE="$type" \
  -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$consumer" >/dev/null
if grep -E "$looked" "$consumer/CMakeCache.txt"; then
  echo "FAIL: the consumer's configure looked for the above (a renderer or CLI dependency)"
  exit 1
fi
# What the consumer itself links (its NEEDED entries), and everything loaded with it:
# Debian's OpenCV brings libGLX and libGLdispatch (its OpenGL interop), never OSMesa.
echo "consumer links: $(readelf -d "$consumer/consumer" | sed -n 's/.*NEEDED.*\[\(.*\)\]/\1/p' | tr '\n' ' ')"
# Case-sensitive: Ceres' libglog is no libGL.
if readelf -d "$consumer/consumer" | grep NEEDED | grep -qE '\[lib(OSMesa|GL|EGL|OpenGL)'; then
  echo "FAIL: it links OSMesa or GL"; exit 1
fi
if ldd "$consumer/consumer" | grep -qi osmesa; then echo "FAIL: OSMesa is loaded with it"; exit 1; fi
real=$src/data/real/cnc-lab-2015 ours=$src/scenes/real/cnc-lab-2015
"$consumer/consumer" "$ours/calib-carpet.json" "$ours/field.json" "$real/log-image-0001.png"
