#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The licence: LICENSE holds the GNU GPL version 3, and every source file (C++, CMake, make, shell and gnuplot
# scripts) names it by its SPDX identifier in its first lines. Tutorial dictionaries and data are not sources.
# Usage: licence.sh SOURCE_DIR [-list]   (-list: print the source files that lack the identifier, nothing else)
set -u
src="$1"
identifier="SPDX-License-Identifier: GPL-3.0-or-later"
cd "$src" || exit 1

# The source files: by name, and the scripts by their first line.
sources() {
    find applications libraries tests tutorials etc CMakeLists.txt Makefile \
        \( -name 'build*' -o -name '.git' -o -name postProcessing -o -name data \) -prune -o -type f -print |
        while read -r f; do
            case "$f" in
                *.cpp | *.hpp | */CMakeLists.txt | CMakeLists.txt | Makefile | *.sh | *.gp | *Functions | etc/bashrc) echo "$f" ;;
                *) [ "$(head -c 2 "$f")" = "#!" ] && echo "$f" ;;
            esac
        done
}
missing=$(sources | while read -r f; do head -n 3 "$f" | grep -q "$identifier" || echo "$f"; done)
if [ "${2:-}" = -list ]; then
    [ -n "$missing" ] && echo "$missing"
    exit 0
fi
failures=0
grep -q "GNU GENERAL PUBLIC LICENSE" LICENSE 2>/dev/null && grep -q "Version 3, 29 June 2007" LICENSE ||
    { echo "FAILED: LICENSE is not the GNU GPL version 3"; failures=$((failures + 1)); }
count=$(sources | wc -l)
if [ -n "$missing" ]; then
    echo "FAILED: $(echo "$missing" | wc -l) of $count source files lack '$identifier' in their first 3 lines:"
    echo "$missing" | head -20
    failures=$((failures + 1))
fi
[ "$count" -gt 300 ] || { echo "FAILED: only $count source files found (expected the whole tree)"; failures=$((failures + 1)); }
echo "$count source files checked, $failures failures"
[ "$failures" -eq 0 ]
