#!/bin/sh
# Installs the Debian 12 packages nms needs when run as root; otherwise
# prints the exact apt-get line. Checks with dpkg first, so it is quiet and
# needs no network when everything is present.
PKGS="build-essential pkg-config libode-dev liblua5.4-dev libcjson-dev libedit-dev \
libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri libpng-dev libfreetype-dev \
fonts-dejavu-core gnuplot-nox"
missing=""
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" -eq 0 ]; then
  echo "deps: installing$missing"
  if [ -z "$NMS_APT_UPDATED" ]; then apt-get update -qq || exit 1; fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing || exit 1
else
  echo "deps: missing Debian packages. Run:"
  echo "  sudo apt-get install -y$missing"
  exit 1
fi
