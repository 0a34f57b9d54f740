"""Renders a scene file that uses waveglint's `wave` BSDF with Mitsuba 3.

    python3 crates/waveglint-py/examples/render_in_mitsuba.py scenes/mitsuba_plugin.xml out.exr [variant]

variant: scalar_rgb (default), scalar_spectral, or llvm_ad_rgb (needs LLVM
17 or later; set DRJIT_LIBLLVM_PATH, e.g. /usr/lib/x86_64-linux-gnu/libLLVM.so.19.1).
"""

import sys
import time

import mitsuba as mi

import waveglint.mitsuba

scene_path, out = sys.argv[1], sys.argv[2]
mi.set_variant(sys.argv[3] if len(sys.argv) > 3 else "scalar_rgb")
waveglint.mitsuba.register()
scene = mi.load_file(scene_path)
start = time.perf_counter()
image = mi.render(scene)
print(f"{mi.variant()}: {time.perf_counter() - start:.1f} s")
mi.Bitmap(image).write(out)
print(f"wrote {out}")
