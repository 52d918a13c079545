#!/bin/sh
# CI proof that a clean clone builds and tests when `make test` is the first
# command on a machine that lacks a package: the repository at
# HEAD is cloned into a temporary folder, and `make test` runs there with
# liblua5.4-dev made to look absent until tools/deps.sh "installs" it. The
# stand-ins (first on PATH) are dpkg-query and pkg-config, which report the
# package missing until a marker exists, and apt-get, which creates the
# marker instead of installing. If the Makefile read the compiler flags
# before deps ran, the build would fail as on a fresh machine
# ("lauxlib.h: No such file or directory"). The clone keeps only the unit
# tests and test_cli, so this costs one build, not a second test suite.
#   sh tools/ci_fresh_clone.sh [REV]   (exit 0 = proved; REV: another commit,
#   e.g. one before the fix, b45c1dc^, to see the check fail)
set -e
repo=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d /tmp/nms-fresh.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fake="$tmp/bin"
mkdir -p "$fake"
marker="$tmp/lua-installed"
real_pc=$(command -v pkg-config)
real_dq=$(command -v dpkg-query)
cat > "$fake/pkg-config" <<EOS
#!/bin/sh
# lua5.4 is absent until the marker exists; pkg-config fails as a whole then
if [ ! -e "$marker" ]; then
  for a in "\$@"; do [ "\$a" = lua5.4 ] && { echo "Package lua5.4 was not found" >&2; exit 1; }; done
fi
exec "$real_pc" "\$@"
EOS
cat > "$fake/dpkg-query" <<EOS
#!/bin/sh
if [ ! -e "$marker" ]; then
  for a in "\$@"; do [ "\$a" = liblua5.4-dev ] && exit 1; done
fi
exec "$real_dq" "\$@"
EOS
cat > "$fake/apt-get" <<EOS
#!/bin/sh
echo "fake apt-get \$*"
case " \$* " in *" install "*liblua5.4-dev*) touch "$marker" ;; esac
exit 0
EOS
chmod +x "$fake"/*
git clone -q "$repo" "$tmp/nms"
cd "$tmp/nms"
[ -n "$1" ] && git checkout -q "$1"
for t in tests/lua/test_*.lua tests/lua/*/test_*.lua; do [ "$t" = tests/lua/api/test_cli.lua ] || rm -f "$t"; done
# the precondition: without the package, a plain build must not start
if PATH="$fake:$PATH" make all > "$tmp/plain.log" 2>&1; then
  echo "ci_fresh_clone: FAILED: make all built although lua5.4 looked absent"; exit 1
fi
grep -q 'pkg-config finds no lua5.4' "$tmp/plain.log" || { cat "$tmp/plain.log"; exit 1; }
# the claim: make test as the first command installs, then builds and tests
if ! PATH="$fake:$PATH" make test > "$tmp/test.log" 2>&1; then
  tail -n 30 "$tmp/test.log"; echo "ci_fresh_clone: FAILED: make test in a fresh clone"; exit 1
fi
[ -e "$marker" ] || { echo "ci_fresh_clone: FAILED: deps did not install liblua5.4-dev"; exit 1; }
grep -q 'deps: installing liblua5.4-dev' "$tmp/test.log"
echo "ci_fresh_clone: a fresh clone without liblua5.4-dev: make test installed it, built and passed ($(tail -n 1 "$tmp/test.log"))"
