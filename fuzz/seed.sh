#!/bin/sh
# Fills fuzz/corpus/<target>/ with the shipped files as seeds: problems, models, --set lines.
set -eu
cd "$(dirname "$0")"
mkdir -p corpus/problem corpus/mjcf corpus/urdf corpus/set
cp ../problems/*.toml ../tests/problems/*.toml corpus/problem/
cp ../robots/*.xml corpus/mjcf/
find ../tests -name '*.xml' -exec cp {} corpus/mjcf/ \;
find ../tests -name '*.urdf' -exec cp {} corpus/urdf/ \;
cp seeds/set/* corpus/set/
