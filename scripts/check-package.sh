#!/usr/bin/env bash
# Builds the .deb, checks its desktop entry, AppStream metainfo and manual pages, and (as root)
# installs it, runs the installed programs, and removes it again.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
rm -f "$build"/markerlabel_*.deb
(cd "$build" && cpack -G DEB >/dev/null)
deb=$(ls "$build"/markerlabel_*.deb)
echo "package: $deb"
dpkg-deb -I "$deb" | grep -E '^ (Depends|Recommends):'

# cmake --install puts the same files under any prefix.
prefix=$(mktemp -d)
cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/markerlabel bin/markerlabel-cli share/applications/io.github.markerlabel.MarkerLabel.desktop \
         share/metainfo/io.github.markerlabel.MarkerLabel.metainfo.xml share/man/man1/markerlabel-cli.1.gz \
         share/icons/hicolor/scalable/apps/io.github.markerlabel.MarkerLabel.svg share/doc/markerlabel/docs/user-guide.md share/markerlabel/report.schema.json; do
  test -e "$prefix/$f" || { echo "cmake --install did not install $f" >&2; exit 1; }
done
rm -rf "$prefix"

root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
dpkg-deb -x "$deb" "$root"
appstreamcli validate --no-net "$root"/usr/share/metainfo/io.github.markerlabel.MarkerLabel.metainfo.xml
desktop-file-validate "$root"/usr/share/applications/io.github.markerlabel.MarkerLabel.desktop
test -f "$root"/usr/share/icons/hicolor/scalable/apps/io.github.markerlabel.MarkerLabel.svg
# The binaries carry PFFFT: its licence asks for its notice beside ours.
grep -q "Julien Pommier" "$root"/usr/share/doc/markerlabel/copyright
grep -q "MIT License" "$root"/usr/share/doc/markerlabel/copyright
for page in "$root"/usr/share/man/man1/*.1.gz; do
  warnings=$(zcat "$page" | groff -man -Tutf8 -ww -z 2>&1 || true)
  if [ -n "$warnings" ]; then echo "$page: $warnings" >&2; exit 1; fi
done
# Every option of every command is in the manual page.
for cmd in annotate report summary merge export import-yolo sweep demo; do
  for opt in $("$build"/app/cli/markerlabel-cli "$cmd" --help | grep -oE '^  (-[a-z], )?--[a-z-]+' | grep -oE -- '--[a-z-]+'); do
    zcat "$root"/usr/share/man/man1/markerlabel-cli.1.gz | grep -q -- "$(echo "$opt" | sed 's/-/\\\\-/g')" \
      || { echo "man page lacks $cmd $opt" >&2; exit 1; }
  done
done
echo "desktop entry, metainfo, icon and manual pages are valid"

if [ "$(id -u)" -ne 0 ]; then
  echo "not root: the package was checked but not installed"
  exit 0
fi
export DEBIAN_FRONTEND=noninteractive
apt-get install -y -qq "$(realpath "$deb")" >/dev/null
trap 'dpkg -r markerlabel >/dev/null; rm -rf "$root"' EXIT
/usr/bin/markerlabel-cli --version
QT_QPA_PLATFORM=offscreen /usr/bin/markerlabel --version
# The installed CLI does real work (SQLite driver, OpenCV): a few demo frames through annotate.
work=$(mktemp -d)
/usr/bin/markerlabel-cli demo "$work/demo" >/dev/null
/usr/bin/markerlabel-cli annotate "$work/demo/stills" --project "$work/p.mlproj" >/dev/null
/usr/bin/markerlabel-cli summary --project "$work/p.mlproj" | grep -E '^labels: +[1-9]'
rm -rf "$work"
echo "installed package works; removing it again"
