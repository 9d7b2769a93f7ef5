#!/usr/bin/env bash
# Installs sortcell from BUILD into a prefix, builds this example against it,
# runs its contract test, and checks that `sortcell plugins` lists it.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="$(cd "$1" && pwd)"
prefix="$build/example-install"
out="$build/example-build"
cmake --install "$build" --prefix "$prefix" >/dev/null
cmake -S "$here" -B "$out" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$out"
ctest --test-dir "$out" --output-on-failure
listing="$(SORTCELL_PLUGIN_PATH="$out/lib/sortcell/plugins" "$prefix/bin/sortcell" plugins)"
echo "$listing"
grep -q "^tallest_point .*sortcell.Recogniser v1 .*$out/lib/sortcell/plugins/libsortcell_tallest_point.so" <<<"$listing"
echo "third-party plugin: built, contract test passed, listed by sortcell plugins"
