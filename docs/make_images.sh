#!/usr/bin/env bash
# Re-renders every picture in the README, headless (the commands are the documentation).
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/images
nauscat render projects/demo/earth.xml -o $out/earth-demo.png --size 320x320
for port in unity nau gpugems unity-perpixel; do
    for view in globe close; do
        nauscat render projects/earth-from-space/$port.xml --pipeline $view --size 200x200 \
            -o $out/earth-from-space-$port-$view.png
    done
done
for port in unity gpugems unity-perpixel; do
    for stage in below rising high; do
        nauscat render projects/sunrise/$port.xml --pipeline $stage --size 240x180 \
            -o $out/sunrise-$port-$stage.png
    done
done
