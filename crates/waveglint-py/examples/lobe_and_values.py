"""The wave-optics BRDF of a generated surface from Python: a lobe image,
point values at several wavelengths, and the lobe's colour as a PNG-ready
array (linear sRGB). python3 crates/waveglint-py/examples/lobe_and_values.py"""

import numpy as np

import waveglint as wg

hf = wg.Heightfield.generate("isotropic", size=512, seed=7, rms_height=0.25, correlation=10)
print(hf)
brdf = wg.WaveBrdf(hf, model="rohs", coherence=10.0)

lobe = brdf.lobe((0.2, 0.1), resolution=128, window=(-0.2, -0.1, 0.3))  # (128, 128) in 1/sr
print("lobe", lobe.shape, "peak", lobe.max())

# 100 coherence areas along a line, at the 8 default wavelengths (bins equal
# in 1/λ; spacing="wavelength" for the paper's): (100, 8).
lam = wg.spectral_wavelengths(8)
centers = np.stack([np.linspace(0, 500, 100), np.full(100, 256.0)], axis=-1)
f = brdf.eval(centers, (0.2, 0.1), (-0.2, -0.1), lam)
rgb = wg.spectrum_to_rgb(f, lam)  # (100, 3): the glints' colours along the line
print("f", f.shape, "colour of the brightest", rgb[np.argmax(rgb.sum(axis=1))])

np.save("lobe.npy", lobe)
print("wrote lobe.npy")
