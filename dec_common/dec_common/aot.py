"""Numba kernels compiled ahead of time into a plain extension module (no rclpy, no numba at run time).

A process that JIT-compiles (or loads from numba's cache) even one small kernel holds numba and LLVM:
about 150 MB of resident memory. ``numba.pycc`` compiles the same Python functions once into an
extension module that needs only numpy, so a node can use them at a cost of about 2 MB.

A ``KernelSet`` names the functions and their numba signatures. ``build`` compiles it (this process
imports numba); ``load`` imports a built module, or returns None when there is none for this exact
source, signature, numba, Python and CPU (the file name carries a hash of all of them), so a caller
falls back to numba's JIT. The workspace's set-up builds every registered set:
``python -m dec_common.aot build [DIR]``. The modules are compiled for this machine's CPU (as the JIT
does); the cache directory is ``$DEC_AOT_DIR``, else ``$XDG_CACHE_HOME/pepper-tour/aot`` (default
``~/.cache/pepper-tour/aot``).
"""
from __future__ import annotations

import argparse
import hashlib
import importlib
import importlib.machinery
import importlib.util
import inspect
import os
import platform
import sys
import sysconfig
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Callable, Optional

#: ``module:attribute`` of every KernelSet the set-up builds
REGISTERED = ("overt_attention.bms_kernels:KERNELS",)


@dataclass(frozen=True)
class KernelSet:
    """Functions to compile together: export name -> (pure-Python function in numba's subset, signature)."""
    name: str
    functions: dict[str, tuple[Callable, str]]
    fastmath: bool = False

    def key(self) -> str:
        """A hash of everything the compiled code depends on."""
        digest = hashlib.sha256()
        for export, (function, signature) in sorted(self.functions.items()):
            digest.update(f"{export}|{signature}|".encode())
            digest.update(inspect.getsource(function).encode())
        digest.update(f"{self.fastmath}|{_numba_version()}|{sys.implementation.cache_tag}|"
                      f"{platform.machine()}|{_cpu_model()}".encode())
        return digest.hexdigest()[:12]

    def module_name(self) -> str:
        return f"{self.name}_{self.key()}"

    def path(self, directory: Optional[Path] = None) -> Path:
        suffix = sysconfig.get_config_var("EXT_SUFFIX") or ".so"
        return Path(directory or cache_dir()) / (self.module_name() + suffix)


def cache_dir() -> Path:
    if os.environ.get("DEC_AOT_DIR"):
        return Path(os.environ["DEC_AOT_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "pepper-tour" / "aot"


def load(kernels: KernelSet, directory: Optional[Path] = None) -> Optional[ModuleType]:
    """The compiled module of ``kernels``, or None where it has not been built (or does not load)."""
    path = kernels.path(directory)
    if not path.is_file():
        return None
    name = kernels.module_name()
    if name in sys.modules:
        return sys.modules[name]
    try:
        loader = importlib.machinery.ExtensionFileLoader(name, str(path))
        spec = importlib.util.spec_from_file_location(name, str(path), loader=loader)
        module = importlib.util.module_from_spec(spec)
        loader.exec_module(module)
    except (ImportError, OSError):
        return None
    if not all(hasattr(module, export) for export in kernels.functions):
        return None
    sys.modules[name] = module
    return module


def build(kernels: KernelSet, directory: Optional[Path] = None) -> Path:
    """Compile ``kernels`` for this machine's CPU into ``directory`` (imports numba; a few seconds)."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")         # pycc's pending-deprecation notice
        import numba.pycc.compiler as pycc_compiler
        from numba.core.compiler import Flags
        from numba.core.cpu import FastMathOptions
        from numba.pycc import CC

        target = Path(directory or cache_dir())
        target.mkdir(parents=True, exist_ok=True)
        cc = CC(kernels.module_name())
        cc.output_dir = str(target)
        cc.target_cpu = "host"
        cc.verbose = False
        for export, (function, signature) in kernels.functions.items():
            cc.export(export, signature)(function)
        plain_flags = pycc_compiler.Flags
        if kernels.fastmath:
            class FastMathFlags(Flags):   # pycc has no option for it; the JIT's fastmath=True
                def __init__(self, *args, **kwargs):
                    super().__init__(*args, **kwargs)
                    self.fastmath = FastMathOptions(True)
            pycc_compiler.Flags = FastMathFlags
        try:
            cc.compile()
        finally:
            pycc_compiler.Flags = plain_flags
    return kernels.path(target)


def registered() -> list[KernelSet]:
    out = []
    for entry in REGISTERED:
        module, attribute = entry.split(":")
        out.append(getattr(importlib.import_module(module), attribute))
    return out


def _numba_version() -> str:
    try:
        from importlib.metadata import version
        return version("numba")
    except Exception:
        return "none"


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith(("model name", "flags")):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def main(argv: Optional[list[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m dec_common.aot", description=__doc__.splitlines()[0])
    parser.add_argument("verb", choices=("build", "list"))
    parser.add_argument("directory", nargs="?", default="", help="output directory (default: the cache)")
    args = parser.parse_args(argv)
    directory = Path(args.directory) if args.directory else None
    for kernels in registered():
        path = kernels.path(directory)
        if args.verb == "list":
            print(f"{kernels.name}: {path} ({'built' if path.is_file() else 'not built'})")
            continue
        if path.is_file():
            print(f"[aot] {kernels.name}: up to date ({path})")
            continue
        try:
            build(kernels, directory)
        except Exception as exc:   # the JIT still works: say so and go on
            print(f"[aot] {kernels.name}: not compiled ({type(exc).__name__}: {exc}); numba's JIT is used instead")
            continue
        print(f"[aot] {kernels.name}: compiled {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
