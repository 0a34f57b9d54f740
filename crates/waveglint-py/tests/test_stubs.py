"""The type stubs of the native module name what it has, and no more."""

import ast
import pathlib

import waveglint
from waveglint import _waveglint as native

STUBS = pathlib.Path(waveglint.__file__).with_name("_waveglint.pyi")


def test_stubs_match_the_native_module():
    tree = ast.parse(STUBS.read_text())
    stubbed = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            stubbed[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)} - {"__init__"}
        elif isinstance(node, ast.FunctionDef):
            stubbed[node.name] = None
        elif isinstance(node, ast.AnnAssign):
            stubbed[node.target.id] = None
    public = {n for n in dir(native) if not n.startswith("_") or n == "__version__"}
    assert set(stubbed) == public
    for name, methods in stubbed.items():
        if methods is not None:
            cls = getattr(native, name)
            have = {n for n in vars(cls) if not n.startswith("_")}
            assert methods == have, name
