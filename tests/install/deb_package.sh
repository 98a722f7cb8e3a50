#!/usr/bin/env bash
# The Debian package as a user gets it: `cpack -G DEB` of the build into a temporary directory;
# its name, its files (dpkg-deb -c) and its control fields (dpkg-deb -I: the version the
# binaries print, the Debian packages it depends on); apt's resolution of those dependencies on
# this system (apt-get install --simulate); then the package unpacked into a throwaway root
# (dpkg -x) and used from there: both programs' --help and man pages, the scenes, the desktop
# entry, import ovallab. Exit 77 (skipped) where dpkg-deb or dpkg-shlibdeps is missing.
set -euo pipefail
build=$1 python=${2:-OFF} gui=${3:-OFF}
for tool in dpkg-deb dpkg-shlibdeps cpack; do
  command -v "$tool" > /dev/null || { echo "no $tool: not a Debian system with dpkg-dev (apt-get install dpkg-dev)"; exit 77; }
done
fail() { echo "deb package: $*"; exit 1; }
t=$(mktemp -d /tmp/ovallab_deb.XXXXXX)
trap 'rm -rf "$t"' EXIT

# the package
(cd "$t" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$t" > cpack.log 2>&1) || { cat "$t/cpack.log"; fail "cpack -G DEB failed"; }
version_line=$("$build/app/ovallab" --version)
version=$(awk '{print $2}' <<< "$version_line")
deb="$t/ovallab_${version}_amd64.deb"
[ -f "$deb" ] || { ls "$t"; fail "no ovallab_${version}_amd64.deb (the version ovallab --version prints)"; }
echo "built $(basename "$deb") ($(du -k "$deb" | cut -f1) kB)"

# its files
files=$(dpkg-deb -c "$deb" | awk '{print $NF}')
need=(./usr/bin/ovallab ./usr/share/man/man1/ovallab.1.gz ./usr/share/ovallab/scenes/quick.toml
      ./usr/share/ovallab/scenes/paper_ar143.toml)
if [ "$gui" = "ON" ]; then
  need+=(./usr/bin/ovallab-gui ./usr/share/man/man1/ovallab-gui.1.gz ./usr/share/applications/ovallab-gui.desktop
         ./usr/share/icons/hicolor/scalable/apps/ovallab.svg)
fi
if [ "$python" = "ON" ]; then
  need+=(./usr/lib/python3/dist-packages/ovallab/__init__.py)
  grep -qE '^\./usr/lib/python3/dist-packages/ovallab/_ovallab\.cpython-[0-9]+-x86_64-linux-gnu\.so$' <<< "$files" ||
    fail "the Python module is not in /usr/lib/python3/dist-packages/ovallab"
fi
for f in "${need[@]}"; do grep -qxF "$f" <<< "$files" || fail "$f is not in the package"; done
if grep -v '^\./usr/' <<< "$files" | grep -qv '^\./$'; then fail "files outside /usr: $(grep -v '^\./usr/' <<< "$files")"; fi
echo "files: ${#need[@]} checked of $(wc -l <<< "$files")"

# its control fields
info=$(dpkg-deb -I "$deb")
field() { sed -n "s/^ $1: //p" <<< "$info"; }
[ "$(field Package)" = ovallab ] || fail "Package: $(field Package)"
[ "$(field Version)" = "$version" ] || fail "Version: $(field Version), ovallab --version says $version"
[ "$(field Architecture)" = amd64 ] || fail "Architecture: $(field Architecture)"
depends=$(field Depends)
echo "Depends: $depends"
wanted=(libc6 libstdc++6 libhwy1 zlib1g)
# the renderer's (a build with -DOVALLAB_RENDER=OFF has none)
if grep -q "renderer OSMesa" <<< "$version_line"; then wanted+=(libosmesa6 libcairo2 libxml2); fi
[ "$gui" = "ON" ] && wanted+=(libglfw3)
[ "$python" = "ON" ] && wanted+=(python3 python3-numpy)
named=$(tr ',' '\n' <<< "$depends" | awk '{print $1}')
for p in "${wanted[@]}"; do
  grep -qxF "$p" <<< "$named" || fail "Depends does not name $p: $depends"
done

# apt resolves them here (a simulation: nothing is installed)
if command -v apt-get > /dev/null; then
  sim=$(apt-get install --simulate --no-install-recommends "$deb" 2>&1) || { echo "$sim"; fail "apt cannot install it"; }
  grep -q '^Inst ovallab ' <<< "$sim" || { echo "$sim"; fail "apt would not install ovallab"; }
  echo "apt-get install --simulate: $(grep -c '^Inst ' <<< "$sim") package(s) to install"
fi

# unpacked into a throwaway root and used from there
root="$t/root"
dpkg -x "$deb" "$root"
cd /
export PATH="$root/usr/bin:/usr/bin:/bin"
[ "$(command -v ovallab)" = "$root/usr/bin/ovallab" ] || fail "ovallab is not found in the unpacked /usr/bin"
# (outputs caught whole: grep -q would close a pipe early, a failure under pipefail)
help=$(ovallab --help) && grep -q "Subcommands:" <<< "$help" || fail "ovallab --help"
info=$(ovallab info "$root/usr/share/ovallab/scenes/quick.toml") && grep -q critical <<< "$info" ||
  fail "ovallab info of the packaged quick scene"
man=$(zcat "$root/usr/share/man/man1/ovallab.1.gz")
grep -q '^\.TH OVALLAB "1"' <<< "$man" || fail "ovallab.1 has no .TH header"
grep -q '^\.SS figure' <<< "$man" || fail "ovallab.1 has no section on the figure command"
if [ "$gui" = "ON" ]; then
  help=$(ovallab-gui --help) && grep -q -- "--open" <<< "$help" && grep -q -- "--replay" <<< "$help" || fail "ovallab-gui --help"
  man=$(zcat "$root/usr/share/man/man1/ovallab-gui.1.gz")
  grep -q -- 'window\\-share' <<< "$man" || fail "ovallab-gui.1 lacks its options"
  desktop="$root/usr/share/applications/ovallab-gui.desktop"
  grep -qx 'Exec=ovallab-gui %f' "$desktop" && grep -qx 'Icon=ovallab' "$desktop" || fail "the desktop entry's Exec or Icon"
  if command -v desktop-file-validate > /dev/null; then desktop-file-validate "$desktop" || fail "desktop-file-validate"; fi
fi
if [ "$python" = "ON" ]; then
  PYTHONPATH="$root/usr/lib/python3/dist-packages" /usr/bin/python3 -c "
import os, ovallab
assert os.path.realpath(ovallab.__file__).startswith(os.path.realpath('$root')), ovallab.__file__
run = ovallab.Run(ovallab.Scene('$root/usr/share/ovallab/scenes/quick.toml'))
run.step(100)
assert run.step_count == 100
print('import ovallab from the package, 100 steps of its quick scene')"
fi
echo "the package unpacked into $root and used from there"
