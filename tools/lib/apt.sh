# shellcheck shell=bash
# One way for the project's scripts (tools/sil, tools/test, tools/test-targets) to get Debian
# packages: source this file, then
#   sdre_missing_packages PKG...   prints the packages that are not installed, one a line
#   sdre_ppc_libc_ok               true when powerpc-linux-gnu-gcc is there with its C library's
#                                  start files (libc6-dev-powerpc-cross, only recommended by
#                                  gcc-powerpc-linux-gnu, so --no-install-recommends leaves it out)
#   sdre_apt_install PKG...        installs those of PKG that are missing (apt-get update once),
#                                  as root or through password-less sudo; returns 1 when it
#                                  cannot (not root, no sudo, no apt-get, or apt-get failed)
# Nothing is installed when everything is there, so the scripts also run on machines without
# root where the packages are already present.

sdre_apt_updated=0

sdre_missing_packages() {
  local p
  command -v dpkg-query >/dev/null 2>&1 || return 0
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}

sdre_ppc_libc_ok() {
  command -v powerpc-linux-gnu-gcc >/dev/null 2>&1 &&
    [ -f "$(powerpc-linux-gnu-gcc -print-file-name=crt1.o)" ]
}

sdre_apt_install() {
  local missing as_root=()
  mapfile -t missing < <(sdre_missing_packages "$@")
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
      as_root=(sudo -n)
    else
      echo "apt: cannot install ${missing[*]}: not root and no password-less sudo" >&2
      return 1
    fi
  fi
  command -v apt-get >/dev/null 2>&1 || { echo "apt: no apt-get for ${missing[*]}" >&2; return 1; }
  echo "apt: installing ${missing[*]}"
  if [ "$sdre_apt_updated" -eq 0 ]; then
    "${as_root[@]}" apt-get update -qq || return 1
    sdre_apt_updated=1
  fi
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
}
