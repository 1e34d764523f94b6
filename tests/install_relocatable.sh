#!/usr/bin/env bash
# The toolkit installed into a scratch prefix, then moved elsewhere, still runs
# an experiment, draws its figures and loads it from Python, finding its data beside itself (not in
# the source or build tree).   tests/install_relocatable.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1 work=$2
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > /dev/null
mv "$work/prefix" "$work/moved"  # relocated after installation
alm="$work/moved/bin/alm"
version=$("$alm" --version)
echo "$version"
[[ "$version" == *"(installed; data: $work/moved/share/alm)"* ]] || { echo "FAIL: the installed alm does not find its data beside itself"; exit 1; }
cd "$work"
"$alm" run moved/share/alm/configs/particle.toml --set max_trials=1 --out run > /dev/null
"$alm" run moved/share/alm/configs/arm2.toml --set max_trials=1 --out arm > /dev/null  # the MJCF model from share/alm/models
figures=$("$alm" plot run)  # whole, not piped into grep -q: that closes the pipe early and alm plot dies of SIGPIPE
[[ "$figures" == *"run/figures/nmse_over_time.png"* ]] || { echo "FAIL: alm plot drew no figures"; exit 1; }
PYTHONPATH="$work/moved/lib/python3/dist-packages" /usr/bin/python3 -c "
import alm, sys
assert alm.__file__.startswith('$work/moved/'), alm.__file__
assert alm.load_run('run')['complete']
print('python module:', alm.__file__)"
echo "install_relocatable: ok"
