#!/usr/bin/env bash
# Counts what scripts/setup_debian.sh installs on a bare Debian 12: the packages and the size of
# their downloads, simulated by apt-get against a base system's package list (this machine's
# required, important and essential packages and what they depend on), without installing
# anything. With an argument (say libopencv-dev), the same for the set-up with that package
# added, for a before / after comparison.
#
#   bash scripts/count_setup_packages.sh [EXTRA_PACKAGE...]
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$work/status" <<'EOF'
import re, sys
entries = [e for e in open('/var/lib/dpkg/status').read().split('\n\n') if e.strip()]
installed = {}
for e in entries:
    m = re.search(r'^Package: (\S+)', e, re.M)
    if m and 'Status: install ok installed' in e:
        installed[m.group(1)] = e
provided = {}
for name, e in installed.items():
    m = re.search(r'^Provides: (.*)$', e, re.M)
    for p in (m.group(1).split(',') if m else []):
        provided.setdefault(p.strip().split(' ')[0], name)
def depends(e):
    for field in ('Depends', 'Pre-Depends'):
        m = re.search(r'^%s: (.*)$' % field, e, re.M)
        for alternatives in (m.group(1).split(',') if m else []):
            for a in alternatives.split('|'):
                name = a.strip().split(' ')[0].split(':')[0]
                if name in installed or name in provided:
                    yield installed.get(name) and name or provided[name]
                    break
base = {n for n, e in installed.items()
        if re.search(r'^(Priority: (required|important)|Essential: yes)$', e, re.M)}
todo = list(base)
while todo:
    for d in depends(installed[todo.pop()]):
        if d not in base:
            base.add(d)
            todo.append(d)
open(sys.argv[1], 'w').write('\n\n'.join(installed[n] for n in sorted(base)) + '\n\n')
print(f'base system: {len(base)} packages', file=sys.stderr)
EOF
# The set-up's package list, read from the script itself.
mapfile -t packages < <(sed -n '/^packages=(/,/)/p' scripts/setup_debian.sh | tr -d '()' |
  sed 's/packages=//' | tr ' ' '\n' | grep -v '^$')
packages+=("$@")
apt_bare=(apt-get -o Dir::State::status="$work/status" install -y --no-install-recommends)
count=$("${apt_bare[@]}" -s "${packages[@]}" | grep -c '^Inst ')
bytes=$("${apt_bare[@]}" --print-uris "${packages[@]}" | awk "/^'/ { s += \$3 } END { print s }")
echo "set-up${*:+ with $*}: $count packages, $((bytes / 1000000)) MB to download"
