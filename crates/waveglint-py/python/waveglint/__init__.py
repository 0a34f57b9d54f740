"""waveglint: the wave-optics BRDF of a heightfield, from Python.

The method of Yan, Hašan, Walter, Marschner and Ramamoorthi, "Rendering
Specular Microgeometry with Wave Optics" (SIGGRAPH 2018), by the Rust library
of the same name. Lengths are in µm, directions are unit vectors (x, y, z)
with z > 0 along the surface normal or their projections (x, y) on the
surface plane, ω_i points towards the light and ω_o towards the viewer, and
f_r is in 1/sr (the repository's docs/physics.md).

>>> import waveglint as wg
>>> hf = wg.Heightfield.generate("isotropic", size=256, seed=7)
>>> brdf = wg.WaveBrdf(hf)                       # R-OHS, σ_c = 10 µm
>>> lobe = brdf.lobe((0.2, 0.1), resolution=64)  # (64, 64) at 0.5 µm
>>> f = brdf.eval((128.0, 128.0), (0.2, 0.1), (-0.2, -0.1), [0.45, 0.55])
>>> f.shape
(2,)

Bad input raises ``ValueError`` (``OSError`` for files) with the sentence the
``waveglint`` command line prints. ``waveglint.mitsuba.register()`` adds the
BSDF ``wave`` to Mitsuba 3.
"""

from __future__ import annotations

import os
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

from . import _waveglint as _native

__version__ = _native.__version__
__all__ = [
    "Heightfield",
    "WaveBrdf",
    "GeometricBrdf",
    "spectrum_to_rgb",
    "spectral_wavelengths",
    "conductor_ior",
    "GENERATORS",
    "generator_parameters",
]

#: The heightfield generators' names.
GENERATORS: Tuple[str, ...] = tuple(_native.GENERATORS)

ArrayLike = Any
PathLike = Union[str, "os.PathLike[str]"]


def generator_parameters(kind: str) -> Tuple[str, ...]:
    """The parameters of the generator ``kind`` besides size, texel and seed."""
    return tuple(_native.generator_parameters(kind))


class Heightfield:
    """A periodic grid of heights H[row, col] in µm with square texels of
    ``texel`` µm; x runs along columns, y along rows, and the grid tiles the
    plane.

    ``Heightfield(heights, texel=1.0)`` copies a 2-D array of heights (any
    real dtype; stored as float32). ``Heightfield.generate`` and
    ``Heightfield.load`` make one from a generator or a file.
    """

    __slots__ = ("_native",)

    def __init__(self, heights: ArrayLike, texel: float = 1.0) -> None:
        a = np.asarray(heights)
        if a.dtype.kind not in "fiu":
            raise ValueError(f"heights must be real numbers, not an array of dtype {a.dtype}")
        if a.ndim != 2:
            raise ValueError(f"heights must be a 2-D array (rows, columns), not shape {a.shape}")
        self._native = _native.Heightfield(np.ascontiguousarray(a, dtype=np.float32), float(texel))

    @classmethod
    def _wrap(cls, native: Any) -> "Heightfield":
        obj = cls.__new__(cls)
        obj._native = native
        return obj

    @classmethod
    def generate(
        cls, kind: str, size: int = 1024, seed: int = 1, texel: float = 1.0, **params: float
    ) -> "Heightfield":
        """A generated square tile of ``size``² texels: ``kind`` is one of
        ``GENERATORS`` (isotropic, brushed, scratched, flat) and ``params``
        its parameters in µm (``generator_parameters(kind)``; e.g.
        ``rms_height=0.25, correlation=10`` for isotropic), with the command
        line's defaults. The same seed gives the same surface."""
        values = [(name, float(v)) for name, v in params.items()]
        return cls._wrap(
            _native.Heightfield.generate(kind, _count(size, "size"), float(texel), _count(seed, "seed"), values)
        )

    @classmethod
    def load(cls, path: PathLike, texel: Optional[float] = None, vertical_scale: float = 1.0) -> "Heightfield":
        """Reads an EXR, 8- or 16-bit PNG, .npy, X3P or GSF heightfield;
        ``texel`` (µm) overrides the file's, ``vertical_scale`` is µm per
        unit of a PNG's sample values (0–65535, or 0–255)."""
        return cls._wrap(
            _native.Heightfield.load(os.fspath(path), None if texel is None else float(texel), float(vertical_scale))
        )

    def save(self, path: PathLike, vertical_scale: Optional[float] = None) -> None:
        """Writes the heights (format by extension: .exr, .npy, .x3p, .gsf),
        atomically; a 16-bit grey ``.png`` needs ``vertical_scale``, µm per
        unit (``Heightfield.load(path, vertical_scale=...)`` reads it back)."""
        self._native.save(os.fspath(path), None if vertical_scale is None else float(vertical_scale))

    @property
    def heights(self) -> np.ndarray:
        """The heights in µm, a read-only float32 view (height, width) of this object's memory."""
        return self._native.heights

    @property
    def width(self) -> int:
        return self._native.width

    @property
    def height(self) -> int:
        return self._native.height

    @property
    def texel(self) -> float:
        """µm per texel."""
        return self._native.texel

    @property
    def shape(self) -> Tuple[int, int]:
        """(height, width), as numpy's."""
        return (self.height, self.width)

    def info(self) -> dict:
        """The statistics of ``waveglint heightfield info``: size, min, max,
        mean, rms_height, rms_slope (x, y), rms_gradient, max_slope."""
        return self._native.info()

    def __str__(self) -> str:
        return self._native.describe()

    def __repr__(self) -> str:
        return f"Heightfield({self.width}x{self.height} texels of {self.texel} µm)"


class WaveBrdf:
    """The wave-optics BRDF of one coherence area of a heightfield (paper
    eqs. 1–17): ``model`` one of ohs, ghs, rohs, rghs, kirchhoff;
    ``coherence`` σ_c in µm; ``subdivide`` n×n Gabor kernels per texel
    (paper Fig. 7), or ``"auto"``: the fewest whose predicted error from
    the FFT ground truth is within ``accuracy`` per cent (1 by default, 0.5
    to 50) at wavelengths down to ``shortest_wavelength`` µm (by default the
    shortest of the renderer's 8 bins), with a wider position cut where the
    paper's 3σ_c is not enough (``plan`` says what it chose); ``kernel``
    linear (the paper's) or curvature. The BRDF shares the heightfield's
    memory."""

    __slots__ = ("_native", "_hf")

    def __init__(
        self,
        hf: Heightfield,
        model: str = "rohs",
        coherence: float = 10.0,
        subdivide: Union[int, str] = 1,
        kernel: str = "linear",
        accuracy: Optional[float] = None,
        shortest_wavelength: Optional[float] = None,
    ) -> None:
        if not isinstance(hf, Heightfield):
            raise TypeError(f"expected a waveglint.Heightfield, not {type(hf).__name__}")
        if isinstance(subdivide, str):
            if subdivide != "auto":
                raise ValueError(f'subdivide must be a whole number or "auto", not {subdivide!r}')
            count = None
        else:
            count = _count(subdivide, "subdivide")
        if count is not None and shortest_wavelength is not None:
            raise ValueError('shortest_wavelength applies to subdivide = "auto" only')
        if shortest_wavelength is None:
            shortest_wavelength = float(np.min(spectral_wavelengths(8, "wavenumber")))
        self._hf = hf
        self._native = _native.WaveBrdf(
            hf._native,
            model,
            float(coherence),
            count,
            kernel,
            None if accuracy is None else float(accuracy),
            float(shortest_wavelength),
        )

    @property
    def heightfield(self) -> Heightfield:
        return self._hf

    @property
    def model(self) -> str:
        return self._native.model

    @property
    def coherence(self) -> float:
        return self._native.coherence

    @property
    def subdivide(self) -> int:
        """n: the n×n kernels a texel it evaluates (chosen, for ``"auto"``)."""
        return self._native.subdivide

    @property
    def position_cut(self) -> float:
        """The position cut in σ_c (3, the paper's, unless ``"auto"`` widened it)."""
        return self._native.position_cut

    @property
    def plan(self) -> Optional[dict]:
        """For ``subdivide="auto"``: subdivide, position_cut,
        shortest_wavelength (µm) and the predicted relative L2 error from the
        FFT ground truth (``predicted``; its parts ``predicted_kernels`` and
        ``predicted_cut``), as fractions. None for a fixed count."""
        return self._native.plan

    @property
    def kernel(self) -> str:
        return self._native.kernel

    def eval(
        self,
        center: ArrayLike,
        incident: ArrayLike,
        outgoing: ArrayLike,
        wavelengths: ArrayLike = 0.5,
        optics: str = "wave",
    ) -> np.ndarray:
        """f_r(ω_i, ω_o; λ) in 1/sr at coherence-area centres x_c (µm).

        ``center`` (..., 2), ``incident`` and ``outgoing`` (..., 2) or
        (..., 3) broadcast against each other to a batch shape B; the result
        is B + (K,) for K ``wavelengths`` (µm), or B for one scalar
        wavelength. ``optics``: wave (pruned Gabor kernels, the fast path),
        brute (its oracle), grid, fft (the ground truth). The batch runs in
        parallel with the GIL released (``WaveBrdf::eval_batch``)."""
        c, wi, wo, shape = _batch(center, incident, outgoing)
        lam = np.asarray(wavelengths, dtype=np.float64)
        if lam.ndim > 1:
            raise ValueError(f"wavelengths must be a number or a 1-D array, not shape {lam.shape}")
        f = self._native.eval(c, wi, wo, np.ascontiguousarray(lam.reshape(-1)), optics)
        return f.reshape(shape + lam.shape)

    def lobe(
        self,
        incident: Sequence[float],
        center: Optional[Sequence[float]] = None,
        resolution: int = 128,
        wavelength: float = 0.5,
        spectral: Union[bool, int] = False,
        window: Optional[Tuple[float, float, float]] = None,
        optics: Optional[str] = None,
    ) -> np.ndarray:
        """The lobe image f_r(ω_o) over the projected hemisphere, as
        ``waveglint lobe`` computes it: ``incident`` ω_i as (x, y); x_c
        ``center`` (default: the middle of the heightfield); ``resolution``
        N pixels on a side; ``window`` (x, y, half_width) of ω_o.xy (default:
        the whole disc). Returns (N, N) at ``wavelength`` µm, or with
        ``spectral`` (True: 8 bins; an int: that many; equal in 1/λ, those of
        ``spectral_wavelengths()``) the
        linear sRGB (N, N, 3). Row r is ω_o.y, column c ω_o.x, both
        ascending. ``optics`` defaults to grid where the model allows it,
        else wave."""
        bins = None
        if spectral is True:
            bins = 8
        elif spectral is not False:
            bins = _count(spectral, "spectral")
        return self._native.lobe(
            _pair(incident, "incident"),
            None if center is None else _pair(center, "center"),
            _count(resolution, "resolution"),
            float(wavelength),
            bins,
            None if window is None else _triple(window),
            optics,
        )

    def kernel_lobe(
        self, center: ArrayLike, incident: ArrayLike, outgoing: ArrayLike, wavelength: float = 0.5
    ) -> np.ndarray:
        """The Gaussian lobe of the Gabor kernels (paper §5, "Importance
        sampling"), in 1/sr, batch-shaped: what ``sample_kernels`` draws from,
        with density ``kernel_lobe(...) * incident.z`` per solid angle of ω_i."""
        c, wi, wo, shape = _batch(center, incident, outgoing)
        return self._native.kernel_lobe(c, wi, wo, float(wavelength)).reshape(shape)

    def sample_kernels(
        self, center: ArrayLike, outgoing: ArrayLike, u: ArrayLike, wavelength: float = 0.5
    ) -> np.ndarray:
        """ω_i (..., 3) drawn from the kernels' Gaussian lobe for ω_o and four
        uniform numbers ``u`` (..., 4) in [0, 1) a draw (a kernel by its
        weight, then its Gaussian); zeros where no direction above the
        surface is drawn."""
        (c, wo, uu), shape = _broadcast(
            [_array(center, 2, "center"), _directions(outgoing, "outgoing"), _array(u, 4, "u")],
            ["center", "outgoing", "u"],
        )
        return self._native.sample_kernels(c, wo, uu, float(wavelength)).reshape(shape + (3,))

    def __repr__(self) -> str:
        return f"WaveBrdf({self._hf!r}, model={self.model!r}, coherence={self.coherence}, subdivide={self.subdivide}, kernel={self.kernel!r})"


class GeometricBrdf:
    """The geometric-optics BRDF of the same heightfield (Yan et al. 2016;
    the paper's comparison): its footprint and blur match a wave BRDF of
    coherence σ_c at ``wavelength`` µm, or blur ``roughness`` σ_r in
    projected-normal units. It does not depend on the wavelength."""

    __slots__ = ("_native", "_hf")

    def __init__(
        self, hf: Heightfield, coherence: float = 10.0, wavelength: float = 0.5, roughness: Optional[float] = None
    ) -> None:
        if not isinstance(hf, Heightfield):
            raise TypeError(f"expected a waveglint.Heightfield, not {type(hf).__name__}")
        self._hf = hf
        self._native = _native.GeometricBrdf(
            hf._native, float(coherence), float(wavelength), None if roughness is None else float(roughness)
        )

    @property
    def heightfield(self) -> Heightfield:
        return self._hf

    def eval(self, center: ArrayLike, incident: ArrayLike, outgoing: ArrayLike) -> np.ndarray:
        """f_r(ω_i, ω_o) in 1/sr, batch-shaped as ``WaveBrdf.eval``'s."""
        c, wi, wo, shape = _batch(center, incident, outgoing)
        return self._native.eval(c, wi, wo).reshape(shape)

    def lobe(
        self,
        incident: Sequence[float],
        center: Optional[Sequence[float]] = None,
        resolution: int = 128,
        window: Optional[Tuple[float, float, float]] = None,
    ) -> np.ndarray:
        """The lobe image (N, N), laid out as ``WaveBrdf.lobe``'s."""
        return self._native.lobe(
            _pair(incident, "incident"),
            None if center is None else _pair(center, "center"),
            _count(resolution, "resolution"),
            None if window is None else _triple(window),
        )

    def __repr__(self) -> str:
        return f"GeometricBrdf({self._hf!r})"


def spectral_wavelengths(bins: int = 8, spacing: str = "wavenumber") -> np.ndarray:
    """The K sample wavelengths (µm) of ``bins`` bins over 0.36–0.83 µm, equal
    in 1/λ ("wavenumber", the default, as ``render`` and ``lobe(spectral=…)``
    take them) or in λ ("wavelength", the paper's)."""
    return np.array(_native.spectral_wavelengths(_count(bins, "bins"), spacing))


def spectrum_to_rgb(values: ArrayLike, wavelengths: ArrayLike) -> np.ndarray:
    """Linear sRGB (..., 3) of spectra (..., K) sampled at the K
    ``wavelengths`` of ``spectral_wavelengths(K, …)``, each value constant
    over its bin, white-balanced so that a constant spectrum v is (v, v, v)."""
    v = np.asarray(values, dtype=np.float64)
    lam = np.ascontiguousarray(np.asarray(wavelengths, dtype=np.float64).reshape(-1))
    if v.shape[-1:] != lam.shape:
        raise ValueError(f"values must have shape (..., {lam.size}) for {lam.size} wavelengths, not {v.shape}")
    rgb = _native.spectrum_to_rgb(np.ascontiguousarray(v.reshape(-1, lam.size)), lam)
    return rgb.reshape(v.shape[:-1] + (3,))


def conductor_ior(material: str, wavelengths: ArrayLike) -> np.ndarray:
    """The complex index of refraction η + ik of ``material`` (Al, Ag, Au,
    Cu, Fe) at ``wavelengths`` (µm), shaped as ``wavelengths``."""
    lam = np.asarray(wavelengths, dtype=np.float64)
    return _native.conductor_ior(material, np.ascontiguousarray(lam.reshape(-1))).reshape(lam.shape)


def _count(value: Any, what: str) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < 0:
        raise ValueError(f"{what} must be a whole number ≥ 0, not {value!r}")
    return int(value)


def _pair(value: Any, what: str) -> Tuple[float, float]:
    a = np.asarray(value, dtype=np.float64)
    if a.shape != (2,):
        raise ValueError(f"{what} must be a pair (x, y), not shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{what} must be finite, not {tuple(a)}")
    return (float(a[0]), float(a[1]))


def _triple(window: Any) -> Tuple[float, float, float]:
    a = np.asarray(window, dtype=np.float64)
    if a.shape != (3,):
        raise ValueError(f"window must be (x, y, half_width), not shape {a.shape}")
    return (float(a[0]), float(a[1]), float(a[2]))


def _array(value: Any, width: int, what: str) -> np.ndarray:
    a = np.asarray(value, dtype=np.float64)
    if a.shape[-1:] != (width,):
        raise ValueError(f"{what} must have shape (..., {width}), not {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{what} must be finite")
    return a


def _directions(value: Any, what: str) -> np.ndarray:
    """Directions (..., 2) (projections) or (..., 3) (vectors); the native
    module checks and normalises them."""
    a = np.asarray(value, dtype=np.float64)
    if a.shape[-1:] not in ((2,), (3,)):
        raise ValueError(f"{what} must have shape (..., 2) or (..., 3), not {a.shape}")
    return a


#: The most queries a broadcast may make out of smaller arrays: past it, the
#: copies alone would take gigabytes (an outer product by mistake, say).
MAX_BROADCAST = 1 << 26


def _broadcast(arrays: Sequence[np.ndarray], names: Sequence[str]):
    """The arrays' batch shapes broadcast to one, each array as C-contiguous
    rows (N, its last axis), and that shape."""
    given = ", ".join(f"{n} {a.shape[:-1]}" for n, a in zip(names, arrays))
    try:
        shape = np.broadcast_shapes(*(a.shape[:-1] for a in arrays))
    except ValueError:
        raise ValueError(f"the batch shapes of {given} do not broadcast") from None
    n = int(np.prod(shape, dtype=np.float64))
    if n > MAX_BROADCAST and all(a.size // max(a.shape[-1], 1) < n for a in arrays):
        raise ValueError(
            f"the batch shapes of {given} broadcast to {shape}, {n} queries, more than "
            f"the {MAX_BROADCAST} a broadcast may make; pass arrays of that size, or split the batch"
        )
    rows = [np.ascontiguousarray(np.broadcast_to(a, shape + a.shape[-1:]).reshape(-1, a.shape[-1])) for a in arrays]
    return rows, shape


def _batch(center: Any, incident: Any, outgoing: Any):
    """x_c (N, 2), ω_i and ω_o (N, 2 or 3) broadcast to one batch shape, and that shape."""
    (c, wi, wo), shape = _broadcast(
        [_array(center, 2, "center"), _directions(incident, "incident"), _directions(outgoing, "outgoing")],
        ["center", "incident", "outgoing"],
    )
    return c, wi, wo, shape
