# Type stubs of the native module (crates/waveglint-py/src). The Python
# layer (waveglint/__init__.py) checks, broadcasts and converts arrays before
# calling these: every array here is C-contiguous float64 unless noted.
from typing import Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

GENERATORS: List[str]
__version__: str

class Heightfield:
    def __init__(self, heights: npt.NDArray[np.float32], texel: float) -> None: ...
    @staticmethod
    def generate(kind: str, size: int, texel: float, seed: int, params: List[Tuple[str, float]]) -> Heightfield: ...
    @staticmethod
    def load(path: str, texel: Optional[float] = None, vertical_scale: float = 1.0) -> Heightfield: ...
    def save(self, path: str) -> None: ...
    @property
    def heights(self) -> npt.NDArray[np.float32]: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def texel(self) -> float: ...
    def info(self) -> dict: ...
    def describe(self) -> str: ...

class WaveBrdf:
    def __init__(self, hf: Heightfield, model: str, coherence: float, subdivide: int, kernel: str) -> None: ...
    @property
    def heightfield(self) -> Heightfield: ...
    @property
    def model(self) -> str: ...
    @property
    def coherence(self) -> float: ...
    @property
    def kernel(self) -> str: ...
    @property
    def subdivide(self) -> int: ...
    def eval(
        self,
        centers: npt.NDArray[np.float64],
        incident: npt.NDArray[np.float64],
        outgoing: npt.NDArray[np.float64],
        wavelengths: npt.NDArray[np.float64],
        optics: str,
    ) -> npt.NDArray[np.float64]: ...
    def lobe(
        self,
        incident: Tuple[float, float],
        center: Optional[Tuple[float, float]],
        resolution: int,
        wavelength: float,
        bins: Optional[int],
        window: Optional[Tuple[float, float, float]],
        optics: Optional[str],
    ) -> npt.NDArray[np.float64]: ...
    def kernel_lobe(
        self,
        centers: npt.NDArray[np.float64],
        incident: npt.NDArray[np.float64],
        outgoing: npt.NDArray[np.float64],
        wavelength: float,
    ) -> npt.NDArray[np.float64]: ...
    def sample_kernels(
        self,
        centers: npt.NDArray[np.float64],
        outgoing: npt.NDArray[np.float64],
        u: npt.NDArray[np.float64],
        wavelength: float,
    ) -> npt.NDArray[np.float64]: ...

class GeometricBrdf:
    def __init__(self, hf: Heightfield, coherence: float, wavelength: float, roughness: Optional[float]) -> None: ...
    @property
    def heightfield(self) -> Heightfield: ...
    def eval(
        self,
        centers: npt.NDArray[np.float64],
        incident: npt.NDArray[np.float64],
        outgoing: npt.NDArray[np.float64],
    ) -> npt.NDArray[np.float64]: ...
    def lobe(
        self,
        incident: Tuple[float, float],
        center: Optional[Tuple[float, float]],
        resolution: int,
        window: Optional[Tuple[float, float, float]],
    ) -> npt.NDArray[np.float64]: ...

class Scene:
    def __init__(self, path: str, defines: List[Tuple[str, str]]) -> None: ...
    @property
    def frame(self) -> Tuple[int, int]: ...
    @property
    def key(self) -> str: ...
    def render_tile(
        self,
        tiles: int,
        tile: int,
        wavelength: Optional[float] = None,
        samples: int = 8,
        spacing: str = "wavenumber",
        optics: str = "wave",
        spp: Optional[int] = None,
        spp_indirect: Optional[int] = None,
        seed: int = 0,
        passes: str = "all",
    ) -> Tuple[Dict[str, str], npt.NDArray[np.float32], List[Tuple[str, npt.NDArray[np.float32]]]]: ...

def assemble(
    parts: List[Tuple[str, Dict[str, str], npt.NDArray[np.float32], List[Tuple[str, npt.NDArray[np.float32]]]]],
    out: str,
    png: Optional[str] = None,
    exposure: float = 1.0,
) -> None: ...
def check_writable(path: str) -> None: ...
def generator_parameters(kind: str) -> List[str]: ...
def spectral_wavelengths(bins: int = 8, spacing: str = "wavelength") -> List[float]: ...
def spectrum_to_rgb(spectra: npt.NDArray[np.float64], wavelengths: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
def conductor_ior(material: str, wavelengths: npt.NDArray[np.float64]) -> npt.NDArray[np.complex128]: ...
