#!/usr/bin/env bash
# cmake --install into a temporary prefix, then use what it installed from outside the source
# and build trees: the binaries from PREFIX/bin, the scenes from PREFIX/share/ovallab, and
# `import ovallab` from PREFIX's dist-packages (for the default prefix /usr/local Debian's
# python3 has that directory on sys.path already; a temporary prefix needs PYTHONPATH).
set -euo pipefail
build=$1 python=${2:-OFF} gui=${3:-OFF}
p=$(mktemp -d /tmp/ovallab_install.XXXXXX)
trap 'rm -rf "$p"' EXIT
cmake --install "$build" --prefix "$p" > /dev/null
cd /
export PATH="$p/bin:/usr/bin:/bin"
[ "$(command -v ovallab)" = "$p/bin/ovallab" ] || { echo "ovallab is not found in $p/bin"; exit 1; }
ovallab --version
scene="$p/share/ovallab/scenes/quick.toml"
[ -f "$scene" ] || { echo "no scenes in $p/share/ovallab/scenes"; exit 1; }
info=$(ovallab info "$scene") || { echo "ovallab info of the installed quick scene failed"; exit 1; }
case "$info" in *"critical"*) ;; *) echo "ovallab info printed no critical step: $info"; exit 1 ;; esac
if [ "$gui" = "ON" ]; then
  [ -x "$p/bin/ovallab-gui" ] || { echo "ovallab-gui is not installed in $p/bin"; exit 1; }
fi
if [ "$python" = "ON" ]; then
  pydir=$(ls -d "$p"/lib/python3*/dist-packages)
  PYTHONPATH="$pydir" /usr/bin/python3 - "$p" "$scene" <<'PY'
import os, sys
import ovallab
prefix, scene = sys.argv[1], sys.argv[2]
assert os.path.realpath(ovallab.__file__).startswith(os.path.realpath(prefix)), ovallab.__file__
run = ovallab.Run(ovallab.Scene(scene))
run.step(200)
assert run.step_count == 200 and len(run.sx) == 512
print("import ovallab from", os.path.dirname(ovallab.__file__), "and 200 steps of the installed quick scene")
PY
fi
echo "installed and used from $p"
