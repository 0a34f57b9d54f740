"""A frame rendered in tiles on a Dask cluster: ``waveglint.distributed.render``.

>>> from dask.distributed import Client, LocalCluster
>>> import waveglint.distributed
>>> client = Client(LocalCluster(n_workers=2, threads_per_worker=1))
>>> waveglint.distributed.render("scenes/patch_isotropic.xml", client, tiles=8,
...     out="patch.exr", defines={"width": "640", "height": "360"}, spp=4)

Each tile is one Dask task: a worker loads the scene once (it keeps it for
its later tiles), renders its band of rows with the settings of
``waveglint render`` (``wavelength``, ``samples``, ``spacing``, ``optics``,
``spp``, ``spp_indirect``, ``seed``, ``passes``), and returns the pixels with
the part's header (docs/distributed.md). The client gathers the parts as
they finish, shows their progress, assembles them (refusing any that do not
fit: another scene or settings, a gap, an overlap) and writes the frame
atomically. The frame is the one ``waveglint render`` writes, bit for bit.
If a worker dies, Dask runs its tasks on another.
"""

from __future__ import annotations

import os
import sys
from collections import OrderedDict
from typing import Any, Callable, Dict, Mapping, Optional, Tuple

import numpy as np

from . import _waveglint as _native

#: The scenes this process loaded last, by (path, defines), most recent
#: last: a worker loads a frame's scene once for all its tiles, and keeps
#: only a few (a scene with its prepared heightfields can take gigabytes).
_SCENES: "OrderedDict[Tuple[str, Tuple[Tuple[str, str], ...]], Any]" = OrderedDict()
_KEEP = 2
#: How many scenes this process has loaded (for tests of the cache).
_LOADS = 0


def _scene(path: str, defines: Tuple[Tuple[str, str], ...]):
    global _LOADS
    key = (path, defines)
    if key in _SCENES:
        _SCENES.move_to_end(key)
    else:
        _SCENES[key] = _native.Scene(path, list(defines))
        _LOADS += 1
        while len(_SCENES) > _KEEP:
            _SCENES.popitem(last=False)
    return _SCENES[key]


def _render_tile(path: str, defines: Tuple[Tuple[str, str], ...], tiles: int, tile: int, settings: Dict[str, Any]):
    """A Dask task: tile ``tile`` of ``tiles`` as (attributes, rgb, layers),
    and (pid, scene loads so far) of the process that rendered it."""
    attributes, rgb, layers = _scene(path, defines).render_tile(tiles, tile, settings)
    return attributes, rgb, layers, (os.getpid(), _LOADS)


def render(
    scene: "os.PathLike[str] | str",
    client: Any,
    tiles: int = 8,
    out: "os.PathLike[str] | str" = "frame.exr",
    defines: Optional[Mapping[str, str]] = None,
    png: "os.PathLike[str] | str | bool | None" = None,
    exposure: float = 1.0,
    frames: Optional[int] = None,
    vary: Optional[str] = None,
    progress: bool = True,
    on_part: Optional[Callable[[int, int], None]] = None,
    **settings: Any,
) -> Dict[str, Any]:
    """Renders ``scene`` in ``tiles`` bands of rows as tasks on the Dask
    ``client``'s cluster and writes the frame to ``out`` (EXR) and ``png``.

    ``defines`` override the scene's ``<default>``s (``-D``); ``settings``
    are the render command's flags (``wavelength``, ``samples``,
    ``spacing``, ``optics``, ``spp``, ``spp_indirect``, ``seed``,
    ``passes``). For an animation, ``frames=F`` and ``vary="NAME=FROM:TO"``
    (``waveglint animate``'s ``--frames`` and ``--vary``): ``out`` is then a
    folder that gets ``frame_KKKK.exr`` (and ``frame_KKKK.png`` with
    ``png=True``), the frames ``waveglint animate`` writes, all F × tiles
    tasks in flight at once. ``on_part(done, total)`` is called as each part
    arrives. Returns what ran where: ``{"parts": N, "workers": {pid: tiles
    rendered}, "loads": {pid: scenes loaded}}``. A mistake in the scene, the
    defines, the settings or the output raises the library's
    ``ValueError``/``OSError`` before any task is sent."""
    from dask.distributed import as_completed

    path = os.path.abspath(os.fspath(scene))
    base = {str(k): str(v) for k, v in (defines or {}).items()}
    if frames is None or vary is None:
        if frames is not None or vary is not None:
            raise ValueError("an animation takes both frames= and vary=")
        if isinstance(png, bool):
            raise ValueError("png= names the PNG file of a frame (True or False is for an animation's frames)")
        frame_defines = [base]
        folder = None
        targets = [(os.fspath(out), None if png is None else os.fspath(png))]
    else:
        name, values = _native.animation_defines(vary, frames)
        if name in base:
            raise ValueError(f"defines and vary both set \"{name}\"; give it once")
        folder = os.fspath(out)
        frame_defines = [{**base, name: v} for v in values]
        targets = [
            (os.path.join(folder, f"frame_{k:04}.exr"), os.path.join(folder, f"frame_{k:04}.png") if png else None)
            for k in range(frames)
        ]
    keys = [tuple(sorted(d.items())) for d in frame_defines]
    # The settings, the scene and the defines (of the first and last
    # frames) and the outputs, checked here first: a mistake fails once,
    # before anything is sent or made.
    _native.check_settings(settings)
    for k in {0, len(keys) - 1}:
        _scene(path, keys[k]).check_tiles(tiles)
    if folder is not None:
        os.makedirs(folder, exist_ok=True)
    for exr, pic in targets:
        _native.check_outputs(exr, pic)
    futures = {}
    for k, key in enumerate(keys):
        for i in range(tiles):
            futures[client.submit(_render_tile, path, key, tiles, i, dict(settings), pure=False)] = k
    total = len(futures)
    parts: Dict[int, list] = {k: [] for k in range(len(keys))}
    workers: Dict[int, int] = {}
    loads: Dict[int, int] = {}
    for done, future in enumerate(as_completed(list(futures)), start=1):
        attributes, rgb, layers, (pid, n_loads) = future.result()
        k = futures[future]

        # Dask's deserialised arrays may be unaligned views; the assembly
        # reads aligned rows.
        def c(a):
            return np.require(a, np.float32, ["C", "A"])

        parts[k].append((f"tile {attributes['waveglint.tile']}", attributes, c(rgb), [(n, c(a)) for n, a in layers]))
        workers[pid] = workers.get(pid, 0) + 1
        loads[pid] = max(loads.get(pid, 0), n_loads)
        if len(parts[k]) == tiles:
            exr, pic = targets[k]
            _native.assemble(parts.pop(k), exr, pic, float(exposure))
        if progress:
            bar = "#" * (30 * done // total)
            print(f"\rrender [{bar:<30}] {done}/{total} tiles", end="", file=sys.stderr, flush=True)
        if on_part is not None:
            on_part(done, total)
    if progress:
        print(file=sys.stderr)
    return {"parts": total, "workers": workers, "loads": loads}
