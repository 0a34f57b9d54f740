"""The BSDF ``wave`` in Mitsuba 3: ``waveglint.mitsuba.register()``.

After ``mi.set_variant(...)`` and ``register()``, a scene (XML or dict) may use

.. code-block:: xml

    <bsdf type="wave">
        <string name="heightfield" value="isotropic"/>   <!-- or: filename -->
        <integer name="size" value="1024"/>
        <float name="rms_height" value="0.25"/>
        <float name="uv_scale" value="50000"/>
        <string name="material" value="Al"/>
    </bsdf>

with the parameters of waveglint's own renderer (docs/python.md):
``heightfield`` (a generator: isotropic, brushed, scratched, flat) with
``size``, ``texel``, ``seed`` and the generator's parameters, or
``filename`` (``texel``, ``vertical_scale``); ``uv_scale`` (µm per unit of
uv, 10000); ``model`` (rohs); ``coherence`` (σ_c, 10 µm); ``subdivide``
(1, or the string ``auto`` with ``accuracy`` in per cent, 1 by default,
planned for the 8 bins in RGB variants and from 360 nm up in spectral
ones); ``kernel`` (linear); ``material`` (Al, Ag, Au, Cu, Fe or none);
``specular_reflectance`` (a float factor, 1). An unknown parameter is an
error.

- ``eval`` is the full wave BRDF ``f_r(λ) F(λ, θ_d) cos θ`` at x_c = uv ·
  uv_scale (one pruned Gabor query per lane, all wavelengths in one
  traversal); in RGB variants at the 8 wavelength bins of waveglint's renderer (equal
  in 1/λ), converted to linear sRGB as that renderer does; in spectral variants at the
  path's wavelengths.
- ``sample`` draws from the Gaussian lobe of the Gabor kernels (paper §5,
  "Importance sampling") with weight F, the paper's sampling weight 1 times
  Fresnel, and ``pdf`` is that lobe's density. Mitsuba gives 3 random
  numbers and the kernel sampler takes 4: the 1-D one is split into two.
- F is Mitsuba's ``fresnel_conductor`` at θ_d (between ω_i and the half
  vector), with the η + ik of waveglint's tables for ``material``.

Variants tested: scalar_rgb, scalar_spectral, llvm_ad_rgb (where LLVM is
found). Each call crosses from Mitsuba to Python to Rust once per call (a
wavefront of lanes in the llvm variants, one lane in the scalar ones).
"""

from __future__ import annotations

import math

import numpy as np

import waveglint as _wg

#: The shortest wavelength (µm) Mitsuba's spectral variants sample, which
#: ``subdivide = "auto"`` plans for there.
SPECTRAL_SHORTEST = 0.36

#: Below this cosine either direction reflects nothing (waveglint's renderer's MIN_COSINE).
MIN_COSINE = 1e-4

_WAVE_PARAMETERS = (
    "heightfield",
    "filename",
    "size",
    "texel",
    "seed",
    "vertical_scale",
    "uv_scale",
    "model",
    "coherence",
    "subdivide",
    "accuracy",
    "kernel",
    "material",
    "specular_reflectance",
)


def register() -> None:
    """Registers the BSDF plugin ``wave`` for the current Mitsuba variant
    (call it after ``mi.set_variant``). In the JIT variants (llvm_*, cuda_*)
    it also turns Dr.Jit's symbolic loops and calls off, because the plugin
    evaluates each wavefront's lanes in numpy and Rust, which a symbolic
    (recorded) loop cannot run."""
    import drjit as dr
    import mitsuba as mi

    variant = mi.variant()
    if variant is None:
        raise RuntimeError("set a Mitsuba variant (mi.set_variant) before waveglint.mitsuba.register()")
    if not variant.startswith("scalar"):
        dr.set_flag(dr.JitFlag.SymbolicLoops, False)
        dr.set_flag(dr.JitFlag.SymbolicCalls, False)
    mi.register_bsdf("wave", lambda props: _make_bsdf(mi, props))


def _make_bsdf(mi, props):
    return _bsdf_class(mi)(props)


#: The plugin's class for each variant it was registered in.
_CLASSES: dict = {}


def _bsdf_class(mi):
    """The BSDF class for the current variant (Mitsuba's types differ by variant)."""
    variant = mi.variant()
    if variant in _CLASSES:
        return _CLASSES[variant]
    import drjit as dr

    spectral = mi.is_spectral
    scalar = variant.startswith("scalar")

    class WaveBSDF(mi.BSDF):
        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            p = _Params(props)
            self.hf = _heightfield(mi, p)
            subdivide = p.subdivide()
            self.brdf = _wg.WaveBrdf(
                self.hf,
                model=p.string("model", "rohs"),
                coherence=p.float("coherence", 10.0),
                subdivide=subdivide,
                kernel=p.string("kernel", "linear"),
                accuracy=p.float("accuracy", 1.0) if p.has("accuracy") else None,
                # Spectral variants trace wavelengths down to Mitsuba's 360 nm;
                # RGB variants evaluate the renderer's 8 bins (the default).
                shortest_wavelength=SPECTRAL_SHORTEST if spectral and subdivide == "auto" else None,
            )
            self.uv_scale = p.float("uv_scale", 10000.0)
            if not self.uv_scale > 0.0:
                raise ValueError(f"wave: uv_scale = {self.uv_scale} is not a positive number")
            self.material = p.string("material", "Al")
            self.factor = p.float("specular_reflectance", 1.0)
            if not self.factor >= 0.0:
                raise ValueError(f"wave: specular_reflectance = {self.factor} is not a non-negative number")
            p.check_known(_WAVE_PARAMETERS)
            self.extent = np.array([self.hf.width * self.hf.texel, self.hf.height * self.hf.texel])
            # RGB variants: waveglint's renderer's 8 bins (equal in 1/λ), their
            # colour weights and η + ik.
            self.bins = _wg.spectral_wavelengths(8, "wavenumber")
            self.rgb_weights = _wg.spectrum_to_rgb(np.eye(8), self.bins)  # (K, 3)
            self.bin_ior = self._ior(self.bins)
            # The kernel lobe's wavelength, as waveglint's renderer's (Wavelengths::REFERENCE).
            self.lobe_wavelength = 0.5
            self.m_flags = mi.BSDFFlags.GlossyReflection | mi.BSDFFlags.FrontSide
            self.m_components = [self.m_flags]

        def _ior(self, wavelengths):
            if self.material == "none":
                return None
            return _wg.conductor_ior(self.material, wavelengths)

        # Lanes as numpy rows -------------------------------------------------
        def _lanes(self, ctx, si, active, *more):
            """The lanes as numpy rows: which to evaluate, x_c, ω_o (towards
            the viewer: Mitsuba's si.wi) and the arrays `more`, broadcast to
            as many rows."""
            arrays = [_vec(si.wi), np.stack([_arr(si.uv.x), _arr(si.uv.y)], axis=-1), *more]
            n = max(len(a) for a in arrays)
            w_o, uv, *rest = (np.broadcast_to(a, (n,) + a.shape[1:]) for a in arrays)
            ok = np.broadcast_to(_arr(active).astype(bool), (n,)) & (w_o[:, 2] > MIN_COSINE)
            ok &= np.isfinite(uv).all(axis=1) & _wants_glossy(mi, ctx)
            return ok, np.mod(uv * self.uv_scale, self.extent), w_o, rest

        def _rows(self, ctx, si, wo, active):
            """`_lanes` with ω_i (towards the light: Mitsuba's wo)."""
            ok, center, w_o, (w_i,) = self._lanes(ctx, si, active, _vec(wo))
            return ok & (w_i[:, 2] > MIN_COSINE), center, w_i, w_o

        def _fresnel(self, w_i, w_o, ior):
            """F(θ_d) (n, K) times specular_reflectance, by Mitsuba's
            fresnel_conductor at each wavelength's η + ik (1 for material
            none); θ_d between ω_i and the half vector."""
            h = w_i + w_o
            cos_d = np.clip((w_i * h).sum(axis=1) / np.linalg.norm(h, axis=1), 0.0, 1.0)
            if ior is None:
                return np.full((len(cos_d), 1), self.factor)
            out = []
            for eta in ior:
                e = mi.Complex2f(float(eta.real), float(eta.imag))
                if scalar:
                    out.append([mi.fresnel_conductor(float(x), e) for x in cos_d])
                else:
                    out.append(np.asarray(mi.fresnel_conductor(mi.Float(cos_d), e)))
            return np.asarray(out, dtype=np.float64).T * self.factor

        def _spectrum(self, values):
            """(n, K) values at the bins (RGB) or the path's wavelengths → Spectrum."""
            if spectral:
                cols = [values[:, j] for j in range(values.shape[1])]
            else:
                rgb = values @ self.rgb_weights
                cols = [rgb[:, j] for j in range(3)]
            if scalar:
                return mi.Spectrum([float(c[0]) for c in cols])
            return mi.Spectrum(*[mi.Float(c) for c in cols])

        def _wavelengths(self, si):
            if spectral:
                lam = _arr(si.wavelengths) if scalar else np.asarray(si.wavelengths)
                lam = np.asarray(lam, dtype=np.float64).reshape(-1) / 1000.0
                return lam, self._ior(lam)
            return self.bins, self.bin_ior

        def eval(self, ctx, si, wo, active=True):
            ok, center, w_i, w_o = self._rows(ctx, si, wo, active)
            lam, ior = self._wavelengths(si)
            out = np.zeros((len(ok), len(lam)))
            if ok.any():
                f = self.brdf.eval(center[ok], w_i[ok], w_o[ok], lam)  # (m, K)
                out[ok] = f * self._fresnel(w_i[ok], w_o[ok], ior) * w_i[ok, 2:3]
            return self._spectrum(out)

        def pdf(self, ctx, si, wo, active=True):
            ok, center, w_i, w_o = self._rows(ctx, si, wo, active)
            p = np.zeros(len(ok))
            if ok.any():
                p[ok] = self.brdf.kernel_lobe(center[ok], w_i[ok], w_o[ok], self.lobe_wavelength) * w_i[ok, 2]
            return float(p[0]) if scalar else mi.Float(p)

        def eval_pdf(self, ctx, si, wo, active=True):
            return self.eval(ctx, si, wo, active), self.pdf(ctx, si, wo, active)

        def sample(self, ctx, si, sample1, sample2, active=True):
            s2 = np.stack([_arr(sample2.x), _arr(sample2.y)], axis=-1)
            ok, center, w_o, (s1, s2) = self._lanes(ctx, si, active, _arr(sample1), s2)
            n = len(ok)
            # Split the 1-D number into two for the kernel sampler's four.
            scaled = s1 * 4096.0
            u = np.stack([s1, scaled - np.floor(scaled), s2[:, 0], s2[:, 1]], axis=-1)
            u = np.clip(u, 0.0, np.nextafter(1.0, 0.0))
            w_i = np.zeros((n, 3))
            if ok.any():
                w_i[ok] = self.brdf.sample_kernels(center[ok], w_o[ok], u[ok], self.lobe_wavelength)
            ok &= w_i[:, 2] > MIN_COSINE
            pdf = np.zeros(n)
            lam, ior = self._wavelengths(si)
            weight = np.zeros((n, len(lam)))
            if ok.any():
                pdf[ok] = self.brdf.kernel_lobe(center[ok], w_i[ok], w_o[ok], self.lobe_wavelength) * w_i[ok, 2]
                ok &= pdf > 0.0
            if ok.any():
                weight[ok] = self._fresnel(w_i[ok], w_o[ok], ior)
            bs = dr.zeros(mi.BSDFSample3f)
            if scalar:
                bs.wo = mi.Vector3f(*w_i[0])
                bs.pdf = float(pdf[0])
                bs.eta = 1.0
                bs.sampled_type = int(mi.BSDFFlags.GlossyReflection) if ok[0] else 0
                bs.sampled_component = 0
            else:
                bs.wo = mi.Vector3f(mi.Float(w_i[:, 0]), mi.Float(w_i[:, 1]), mi.Float(w_i[:, 2]))
                bs.pdf = mi.Float(pdf)
                bs.eta = mi.Float(np.ones(n))
                bs.sampled_type = mi.UInt32(np.where(ok, int(mi.BSDFFlags.GlossyReflection), 0).astype(np.uint32))
                bs.sampled_component = mi.UInt32(np.zeros(n, dtype=np.uint32))
            return bs, self._spectrum(weight)

        def traverse(self, callback):
            pass

        def parameters_changed(self, keys):
            pass

        def to_string(self):
            return f"WaveBSDF[{self.brdf!r}, uv_scale={self.uv_scale}, material={self.material!r}]"

    _CLASSES[variant] = WaveBSDF
    return WaveBSDF


def _wants_glossy(mi, ctx) -> bool:
    return bool(mi.has_flag(ctx.type_mask, mi.BSDFFlags.GlossyReflection))


class _Params:
    """The plugin's properties, read with the types the scene format gives."""

    def __init__(self, props):
        self.props = props
        self.used = set()

    def has(self, name):
        return name in self.props

    def get(self, name, default):
        self.used.add(name)
        return self.props[name] if name in self.props else default

    def string(self, name, default):
        v = self.get(name, default)
        if not isinstance(v, str):
            raise ValueError(f"wave: \"{name}\" must be a string, not {v!r}")
        return v

    def float(self, name, default):
        v = self.get(name, default)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"wave: \"{name}\" must be a finite number, not {v!r}")
        return float(v)

    def int(self, name, default):
        v = self.get(name, default)
        if isinstance(v, bool) or not isinstance(v, int):
            raise ValueError(f"wave: \"{name}\" must be an integer, not {v!r}")
        return v

    def subdivide(self):
        """``subdivide``: an integer, or the string "auto"."""
        v = self.get("subdivide", 1)
        if isinstance(v, bool) or not (isinstance(v, int) or v == "auto"):
            raise ValueError(f'wave: "subdivide" must be an integer or "auto", not {v!r}')
        return v

    def check_known(self, known):
        for name in self.props.keys():
            if name not in known and name not in self.used:
                raise ValueError(f"wave: unknown parameter \"{name}\"; expected one of: {', '.join(known)}")


def _heightfield(mi, p: _Params):
    """The surface: a generator by name with its parameters, or a file."""
    has_kind, has_file = p.has("heightfield"), p.has("filename")
    if has_kind == has_file:
        raise ValueError("wave: takes one heightfield: a \"heightfield\" generator or a \"filename\"")
    if has_file:
        resolver = mi.file_resolver() if hasattr(mi, "file_resolver") else mi.Thread.thread().file_resolver()
        path = str(resolver.resolve(p.string("filename", "")))
        texel = p.get("texel", None)
        return _wg.Heightfield.load(
            path, None if texel is None else float(texel), p.float("vertical_scale", 1.0)
        )
    kind = p.string("heightfield", "")
    params = {}
    for name in _wg.generator_parameters(kind):
        if p.has(name):
            params[name] = p.float(name, 0.0)
    return _wg.Heightfield.generate(
        kind, size=p.int("size", 1024), seed=p.int("seed", 1), texel=p.float("texel", 1.0), **params
    )


def _arr(v) -> np.ndarray:
    """A Mitsuba scalar or Dr.Jit array as a 1-D float64 numpy array."""
    return np.atleast_1d(np.asarray(v, dtype=np.float64)).reshape(-1)


def _vec(v) -> np.ndarray:
    """A Mitsuba 3-vector (scalar or wide) as rows (n, 3)."""
    return np.stack([_arr(v.x), _arr(v.y), _arr(v.z)], axis=-1)
